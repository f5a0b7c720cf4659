// swarm-statetest PATH... : runs ethereum/tests state fixtures (see chain/statetest/statetest.hpp).
#include <CLI/CLI.hpp>
#include <cstdio>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "chain/statetest/statetest.hpp"

namespace st = swarm::chain::statetest;

namespace {

nlohmann::json to_json(const st::CaseReport& r) {
    nlohmann::json j;
    j["file"] = r.file;
    j["test"] = r.test;
    j["indexes"] = {{"data", r.data_index}, {"gas", r.gas_index}, {"value", r.value_index}};
    j["passed"] = r.outcome.passed;
    if (!r.outcome.passed) j["reason"] = r.outcome.detail;
    j["stateRoot"] = r.outcome.state_root.hex();
    j["logsHash"] = r.outcome.logs_hash.hex();
    if (!r.outcome.exception.empty()) j["exception"] = r.outcome.exception;
    j["expectedStateRoot"] = r.outcome.expected_state_root.hex();
    j["expectedLogsHash"] = r.outcome.expected_logs_hash.hex();
    if (!r.outcome.expected_exception.empty()) j["expectedException"] = r.outcome.expected_exception;
    return j;
}

std::string line(const st::CaseReport& r) {
    return r.file + " " + r.test + " d=" + std::to_string(r.data_index) + " g=" + std::to_string(r.gas_index) +
           " v=" + std::to_string(r.value_index);
}

}  // namespace

int main(int argc, char** argv) {
    CLI::App app{"Runs ethereum/tests GeneralStateTests fixtures and reports the failing cases."};
    std::vector<std::string> paths;
    st::RunOptions options;
    bool json_output = false;
    bool verbose = false;
    app.add_option("PATH", paths, "Fixture files or folders (searched recursively for *.json)")->required();
    app.add_option("--fork", options.fork, "Fork whose post states are checked")->capture_default_str();
    app.add_option("--filter", options.filter, "Only tests whose file path or name contains this substring");
    app.add_option("-j,--jobs", options.jobs, "Run files on this many threads")->capture_default_str();
    app.add_flag("--json", json_output, "Print one JSON document instead of text");
    app.add_flag("-v,--verbose", verbose, "Also report passing cases");
    CLI11_PARSE(app, argc, argv);

    nlohmann::json cases = nlohmann::json::array();
    options.on_case = [&](const st::CaseReport& r) {
        if (r.outcome.passed && !verbose) return;
        if (json_output) {
            cases.push_back(to_json(r));
        } else {
            std::cout << (r.outcome.passed ? "PASS " : "FAIL ") << line(r);
            if (!r.outcome.passed) std::cout << ": " << r.outcome.detail;
            std::cout << '\n';
        }
    };
    std::vector<std::filesystem::path> fs_paths(paths.begin(), paths.end());
    const st::RunSummary summary = st::run_paths(fs_paths, options);

    if (json_output) {
        nlohmann::json doc;
        doc["fork"] = options.fork;
        doc["passed"] = summary.passed;
        doc["failed"] = summary.failed;
        doc["cases"] = std::move(cases);
        doc["loadErrors"] = summary.load_errors;
        std::cout << doc.dump(2) << '\n';
    } else {
        for (const auto& e : summary.load_errors) std::cout << "ERROR " << e << '\n';
        std::cout << summary.passed << " passed, " << summary.failed << " failed" << std::endl;
    }
    return summary.failed == 0 ? 0 : 1;
}
