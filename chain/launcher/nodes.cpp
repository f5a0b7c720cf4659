#include "chain/launcher/nodes.hpp"

#include <algorithm>

#include <unistd.h>

#include <charconv>
#include <filesystem>
#include <fstream>
#include <thread>

#include "chain/natives/natives.hpp"
#include "vm/abi/json/abi_json.hpp"

namespace swarm::chain::launcher {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

bool executable(const std::string& path);

}  // namespace

uint16_t port_line(const std::string& line, std::string_view prefix) {
    std::string_view l(line);
    while (!l.empty() && (l.back() == '\r' || l.back() == ' ')) l.remove_suffix(1);
    const auto at = l.rfind(prefix);
    if (at == std::string_view::npos) return 0;
    const std::string_view addr = l.substr(at + prefix.size());
    const auto colon = addr.rfind(':');
    if (colon == std::string_view::npos || colon == 0) return 0;
    for (char c : addr.substr(0, colon))
        if (!(c == '.' || (c >= '0' && c <= '9'))) return 0;
    unsigned port = 0;
    const char* b = addr.data() + colon + 1;
    const char* e = addr.data() + addr.size();
    const auto [end, ec] = std::from_chars(b, e, port);
    if (ec != std::errc{} || end != e || port == 0 || port > 65535) return 0;
    return static_cast<uint16_t>(port);
}

namespace {

bool executable(const std::string& path) {
    return !path.empty() && ::access(path.c_str(), X_OK) == 0 && fs::is_regular_file(path);
}

}  // namespace

std::string death_notice(Process& process, const ExitStatus& status, size_t tail) {
    std::string s = process.name() + " (" + status.describe() + "), log " + process.log_path();
    const auto lines = tail_lines(process.log_path(), tail);
    if (!lines.empty()) {
        s += ", last lines:";
        for (const auto& l : lines) s += "\n    " + l;
    }
    return s;
}

std::vector<size_t> dial_targets(size_t index) {
    std::vector<size_t> out;
    for (size_t step = 1; step <= index; step *= 2) out.push_back(index - step);
    std::reverse(out.begin(), out.end());
    return out;
}

Result<RunningNode> start_node(const NodeLaunch& l) {
    std::vector<std::string> argv{l.node_bin, "--datadir", l.datadir, "--genesis", l.genesis_path,
                                  "--p2p-port", "0", "--rpc-port", "0"};
    if (!l.key_path.empty()) {
        argv.push_back("--key");
        argv.push_back(l.key_path);
    }
    if (!l.peers.empty()) {
        std::string peers;
        for (const auto& p : l.peers) peers += (peers.empty() ? "" : ",") + p;
        argv.push_back("--peers");
        argv.push_back(peers);
    }
    argv.insert(argv.end(), l.extra_args.begin(), l.extra_args.end());
    const std::string name = "node " + std::to_string(l.index);
    // LevelDB creates the data directory itself but not its parents.
    std::error_code ec;
    fs::create_directories(fs::path(l.datadir).parent_path(), ec);
    if (ec) return fail_msg(name + ": cannot create " + fs::path(l.datadir).parent_path().string() + ": " + ec.message());
    auto p = Process::start(name, argv, l.log_path);
    if (!p) return fail(p.error());
    RunningNode node{std::move(*p), 0, 0};
    size_t offset = 0;
    const auto deadline = std::chrono::steady_clock::now() + l.ready_timeout;
    while (node.rpc_port == 0 || node.p2p_port == 0) {
        for (const auto& line : read_new_lines(l.log_path, offset)) {
            if (uint16_t port = port_line(line, "rpc "); port != 0) node.rpc_port = port;
            if (uint16_t port = port_line(line, "p2p "); port != 0) node.p2p_port = port;
        }
        if (node.rpc_port != 0 && node.p2p_port != 0) break;
        if (auto st = node.process.poll()) return fail_msg(death_notice(node.process, *st) + "\n  (exited before it was ready)");
        if (stop_requested()) {
            node.process.stop();
            return fail_msg("stopped by a signal while " + name + " was starting");
        }
        if (std::chrono::steady_clock::now() > deadline) {
            auto st = node.process.stop();
            return fail_msg(death_notice(node.process, st) + "\n  (no 'rpc'/'p2p' port lines within " +
                            std::to_string(l.ready_timeout.count()) + " ms; stopped)");
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
    return node;
}

Result<std::string> find_binary(const std::string& explicit_path, const std::string& name,
                                const std::vector<std::string>& candidates) {
    if (!explicit_path.empty()) {
        if (executable(explicit_path)) return fs::absolute(explicit_path).string();
        return fail_msg(name + ": " + explicit_path + " is not an executable file");
    }
    const std::string dir = executable_dir();
    std::string tried;
    for (const auto& c : candidates) {
        const fs::path p = fs::path(dir) / c;
        if (executable(p.string())) return fs::weakly_canonical(p).string();
        tried += (tried.empty() ? "" : ", ") + p.string();
    }
    return fail_msg("cannot find " + name + " (tried " + tried + "); pass its path with --" + name + "-bin");
}

Result<void> write_json_atomic(const std::string& path, const json& doc) {
    const std::string tmp = path + ".tmp";
    {
        std::ofstream out(tmp, std::ios::trunc);
        if (!out) return fail_msg("cannot write " + tmp);
        out << doc.dump(2) << "\n";
        if (!out) return fail_msg("cannot write " + tmp);
    }
    std::error_code ec;
    fs::rename(tmp, path, ec);
    if (ec) return fail_msg("cannot rename " + tmp + " to " + path + ": " + ec.message());
    return {};
}

Result<json> write_abi_files(const std::string& dir) {
    auto registry = natives::default_natives();
    if (!registry) return fail(registry.error());
    const fs::path abi_dir = fs::path(dir) / "abi";
    std::error_code ec;
    fs::create_directories(abi_dir, ec);
    if (ec) return fail_msg("cannot create " + abi_dir.string() + ": " + ec.message());
    auto write = [&](std::string_view kind, const std::string& file) -> Result<std::string> {
        const vm::native::NativeContract* c = (*registry)->find(kind);
        if (c == nullptr) return fail_msg(std::string(kind) + " is not registered");
        const std::string path = (abi_dir / file).string();
        std::ofstream out(path, std::ios::trunc);
        out << vm::to_json(c->abi()) << "\n";
        if (!out) return fail_msg("cannot write " + path);
        return path;
    };
    json paths = json::object();
    auto token = write(natives::kTokenKind, "Token.abi.json");
    if (!token) return fail(token.error());
    paths["token"] = *token;
    if (natives::is_known_kind(natives::kTaskTreeKind)) {
        // The build writes the task tree's ABI beside its library and the source tree keeps a copy; prefer those
        // (the file robots and scripts are told about), else print it from the registered contract.
        const fs::path exe = executable_dir();
        const std::vector<fs::path> prebuilt{exe / "../../contracts/task_tree/TaskTree.abi.json",
                                             fs::path(SWARM_SOURCE_DIR) / "contracts/task_tree/TaskTree.abi.json"};
        std::string found;
        for (const auto& p : prebuilt)
            if (fs::is_regular_file(p)) {
                found = fs::weakly_canonical(p).string();
                break;
            }
        if (found.empty()) {
            auto tt = write(natives::kTaskTreeKind, "TaskTree.abi.json");
            if (!tt) return fail(tt.error());
            found = *tt;
        }
        paths["taskTree"] = found;
    }
    return paths;
}

json contracts_json(const json& abi) {
    json c = json::object();
    c["token"] = {{"kind", natives::kTokenKind}, {"address", natives::token_address().hex()},
                  {"abi", abi.value("token", std::string())}};
    if (abi.contains("taskTree"))
        c["taskTree"] = {{"kind", natives::kTaskTreeKind}, {"address", natives::task_tree_address().hex()},
                         {"abi", abi.value("taskTree", std::string())}};
    return c;
}

}  // namespace swarm::chain::launcher
