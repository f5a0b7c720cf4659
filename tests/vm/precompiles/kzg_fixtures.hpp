#pragma once
// Readers of ../shared/fixtures/kzg (c-kzg-4844's trusted setup and the consensus-spec verify_kzg_proof
// vectors), shared by the KZG tests and the precompile benchmark. The fixtures are read at run time from
// SWARM_FIXTURES_DIR, never copied into the repository.

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"

namespace swarm::vm::test {

inline const std::filesystem::path kKzgFixtures = std::filesystem::path(SWARM_FIXTURES_DIR) / "kzg";

/// One tests/verify_kzg_proof/kzg-mainnet/<case>/data.yaml: input commitment, z, y, proof and output true,
/// false or null (the inputs are invalid).
struct KzgCase {
    std::string name;
    std::map<std::string, bytes> input;
    std::optional<bool> output;  ///< nullopt: null
};

/// The case folders, sorted by name; empty when the folder cannot be read.
inline std::vector<std::filesystem::path> kzg_case_dirs() {
    const auto root = kKzgFixtures / "tests" / "verify_kzg_proof" / "kzg-mainnet";
    std::vector<std::filesystem::path> dirs;
    std::error_code ec;
    for (const auto& e : std::filesystem::directory_iterator(root, ec))
        if (e.is_directory()) dirs.push_back(e.path());
    std::sort(dirs.begin(), dirs.end());
    return dirs;
}

/// Reads a case. The files have one fixed shape: "input:", four "  key: '0x...'" lines and "output: v";
/// any other line, a missing field or bad hex is an error naming the file.
inline Result<KzgCase> read_kzg_case(const std::filesystem::path& dir) {
    KzgCase c;
    c.name = dir.filename().string();
    const auto file = dir / "data.yaml";
    std::ifstream in(file);
    if (!in.good()) return fail_msg("cannot open " + file.string());
    bool have_output = false;
    std::string line;
    while (std::getline(in, line)) {
        if (line.empty() || line == "input:") continue;
        const size_t colon = line.find(": ");
        if (colon == std::string::npos) return fail_msg(file.string() + ": unexpected line " + line);
        const std::string key = line.substr(0, colon);
        const std::string value = line.substr(colon + 2);
        if (key == "output") {
            have_output = true;
            if (value == "true" || value == "false") {
                c.output = value == "true";
            } else if (value != "null") {
                return fail_msg(file.string() + ": output " + value);
            }
            continue;
        }
        if (key.rfind("  ", 0) != 0 || value.size() < 4 || value.front() != '\'' || value.back() != '\'')
            return fail_msg(file.string() + ": unexpected line " + line);
        auto b = from_hex(value.substr(1, value.size() - 2));
        if (!b) return fail_msg(file.string() + ": bad hex in " + line);
        c.input[key.substr(2)] = std::move(*b);
    }
    for (const char* key : {"commitment", "z", "y", "proof"})
        if (!c.input.contains(key)) return fail_msg(file.string() + ": no " + key);
    if (!have_output) return fail_msg(file.string() + ": no output");
    return c;
}

/// trusted_setup.txt: the counts of G1 and G2 points, then 4096 G1 points (Lagrange form), 65 G2 points and
/// 4096 G1 points (monomial form), one hex line each.
struct TrustedSetup {
    std::vector<std::string> g1_lagrange, g2_monomial, g1_monomial;
};

/// Reads the setup; an error names what is missing.
inline Result<TrustedSetup> read_trusted_setup() {
    const auto file = kKzgFixtures / "trusted_setup.txt";
    std::ifstream in(file);
    size_t n1 = 0, n2 = 0;
    if (!(in >> n1 >> n2)) return fail_msg("cannot read the point counts of " + file.string());
    TrustedSetup s;
    std::string line;
    for (size_t i = 0; i < n1 && in >> line; ++i) s.g1_lagrange.push_back(line);
    for (size_t i = 0; i < n2 && in >> line; ++i) s.g2_monomial.push_back(line);
    while (in >> line) s.g1_monomial.push_back(line);
    if (s.g1_lagrange.size() != n1 || s.g2_monomial.size() != n2 || s.g1_monomial.size() != n1)
        return fail_msg(file.string() + ": truncated");
    return s;
}

}  // namespace swarm::vm::test
