#include "chain/launcher/genesis_writer.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "chain/block/genesis.hpp"
#include "chain/natives/natives.hpp"
#include "chain/state/state_root.hpp"
#include "simulator/scenario/scenario.hpp"

namespace swarm::chain::launcher {

namespace {

using nlohmann::json;
namespace fs = std::filesystem;

/// The small arena's robot count (scenarios/README.md: 10 low-drift + 5 high-drift).
constexpr uint32_t kDefaultRobots = 15;
constexpr uint64_t kDefaultPeriodS = 2;

Result<void> write_file(const std::string& path, const std::string& text, bool secret) {
    if (secret) {
        // Created 0600 (and narrowed if it existed) before a byte is written: never readable by others.
        const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC | O_NOFOLLOW, 0600);
        if (fd < 0) return fail_msg("cannot write " + path);
        bool ok = ::fchmod(fd, 0600) == 0;
        for (size_t off = 0; ok && off < text.size();) {
            const ssize_t n = ::write(fd, text.data() + off, text.size() - off);
            if (n < 0 && errno == EINTR) continue;
            ok = n > 0;
            if (ok) off += static_cast<size_t>(n);
        }
        ok = ::close(fd) == 0 && ok;
        if (!ok) return fail_msg("cannot write " + path);
        return {};
    }
    std::ofstream out(path, std::ios::trunc);
    if (!out) return fail_msg("cannot write " + path);
    out << text;
    out.close();
    if (!out) return fail_msg("cannot write " + path);
    return {};
}

}  // namespace

PrivateKey robot_key(uint64_t seed, uint32_t index) {
    return PrivateKey::from_seed("swarmchain/robot/" + std::to_string(seed) + "/" + std::to_string(index));
}

std::vector<RobotKey> robot_keys(uint64_t seed, uint32_t count) {
    std::vector<RobotKey> keys;
    for (uint32_t i = 0; i < count; ++i) {
        RobotKey k{i, robot_key(seed, i), {}};
        k.address = k.key.address();
        keys.push_back(std::move(k));
    }
    return keys;
}

std::string key_file_path(const std::string& dir, uint32_t index) {
    return (fs::path(dir) / "keys" / ("robot-" + std::to_string(index) + ".json")).string();
}

std::string robot_addresses_path(const std::string& dir) {
    return (fs::path(dir) / "robot-addresses.json").string();
}

Result<GenesisPlan> make_genesis(const GenesisOptions& o) {
    GenesisPlan plan;
    std::optional<sim::Scenario> scenario;
    if (!o.scenario_path.empty()) {
        auto s = sim::load_scenario(o.scenario_path);
        if (!s) return fail_msg("scenario: " + s.error().message);
        scenario = std::move(*s);
    }
    uint32_t robots = o.robots;
    if (robots == 0) robots = scenario ? scenario->robot_count() : kDefaultRobots;
    if (robots == 0) return fail_msg("--robots: at least one robot is needed");
    if (scenario && o.robots != 0 && o.robots != scenario->robot_count())
        return fail_msg("--robots " + std::to_string(o.robots) + " differs from the scenario's " +
                        std::to_string(scenario->robot_count()) + " robots");
    uint64_t period = o.period_s;
    if (period == 0 && scenario) {
        const uint32_t ms = scenario->time.block_period_ms;
        if (ms % 1000 != 0)
            return fail_msg("scenario time.block_period_ms: the chain's Clique period is whole seconds (got " +
                            std::to_string(ms) + " ms)");
        period = ms / 1000;
    }
    if (period == 0) period = kDefaultPeriodS;
    std::string mode = o.mode;
    if (mode.empty()) mode = scenario ? scenario->chain.contract : "H";
    if (mode != "H" && mode != "M") return fail_msg("--mode: must be H or M (got \"" + mode + "\")");
    plan.chain_id = o.chain_id;
    plan.period_s = period;
    plan.mode = mode;

    const uint64_t seed = o.seed ? *o.seed : (scenario ? scenario->seed : 1);
    plan.robots = robot_keys(seed, robots);

    json g;
    g["config"] = {{"chainId", o.chain_id}, {"clique", {{"period", period}, {"epoch", 30000}}}, {"baseFeePerGas", 0}};
    g["timestamp"] = 0;
    g["gasLimit"] = o.gas_limit;
    std::vector<Address> signers;
    for (const auto& r : plan.robots) signers.push_back(r.address);
    std::sort(signers.begin(), signers.end());
    json signer_list = json::array();
    for (const auto& a : signers) signer_list.push_back(a.hex());
    g["signers"] = signer_list;
    json alloc = json::object();
    for (const auto& r : plan.robots) alloc[r.address.hex()] = {{"balance", to_hex_quantity(o.wei_per_robot)}};
    g["alloc"] = alloc;

    const bool task_tree = natives::is_known_kind(natives::kTaskTreeKind);
    plan.has_task_tree = task_tree;
    json balances = json::object();
    for (const auto& r : plan.robots) balances[r.address.hex()] = to_string(o.tokens_per_robot);
    json token_params = {{"name", "Swarm Token"}, {"symbol", "SWARM"}, {"decimals", 18}, {"balances", balances}};
    // BRIEF item 13: the task tree at 0x...5002 is the token's minter (it mints rewards and burns penalties).
    token_params["minter"] = natives::task_tree_address().hex();
    json native = json::array();
    native.push_back({{"kind", natives::kTokenKind}, {"address", natives::token_address().hex()}, {"params", token_params}});
    if (task_tree) {
        json tt = {{"mode", mode},
                   {"token", natives::token_address().hex()},
                   {"swarm_size", robots},
                   {"per_robot_balance", to_string(o.tokens_per_robot)}};
        if (scenario) {
            // scenarios/README.md: chain.link_tolerance_m is the contract's end-point link tolerance.
            const auto tolerance_um = static_cast<int64_t>(std::llround(scenario->chain.link_tolerance_m * 1e6));
            tt["root_tolerance_um"] = tolerance_um;
            tt["landmark_tolerance_um"] = tolerance_um;
            tt["distance_scale_um"] = std::max<int64_t>(1, std::llround(scenario->chain.distance_scale_m * 1e6));
            tt["free_length_scale_um"] = std::llround(scenario->chain.free_length_scale_m * 1e6);
            if (scenario->chain.distance_penalty) tt["distance_penalty"] = true;
            // Paper V-B: in the small arena a confirmed landmark leaves the consensus set soon after confirmation.
            const uint64_t removal = scenario->chain.consensus_removal_blocks.value_or(
                scenario->landmarks.relocate_on_confirm ? 1 : 0);
            if (removal > 0) tt["removal_delay_blocks"] = removal;
        }
        native.push_back({{"kind", natives::kTaskTreeKind}, {"address", natives::task_tree_address().hex()},
                          {"params", tt}});
    }
    g["native"] = native;
    plan.genesis = std::move(g);
    if (auto h = genesis_hash(plan.genesis); !h) return fail_msg("genesis: " + h.error().message);
    return plan;
}

Result<Hash> genesis_hash(const json& genesis) {
    auto parsed = parse_genesis(genesis.dump());
    if (!parsed) return fail(parsed.error());
    auto state = natives::genesis_state_with_natives(*parsed);
    if (!state) return fail(state.error());
    return genesis_block(*parsed, *state).hash();
}

Result<void> write_robot_keys(const std::vector<RobotKey>& keys, const std::string& dir) {
    std::error_code ec;
    fs::create_directories(fs::path(dir) / "keys", ec);
    if (ec) return fail_msg("cannot create " + (fs::path(dir) / "keys").string() + ": " + ec.message());
    json addresses = json::array();
    for (const auto& r : keys) {
        const json k = {{"privateKey", to_hex_0x(bytes_view{r.key.secret().data(), r.key.secret().size()})},
                        {"address", r.address.hex()}};
        if (auto w = write_file(key_file_path(dir, r.index), k.dump(2) + "\n", true); !w) return w;
        addresses.push_back(r.address.hex());
    }
    return write_file(robot_addresses_path(dir), addresses.dump(2) + "\n", false);
}

Result<void> write_genesis(const GenesisPlan& plan, const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) return fail_msg("cannot create " + dir + ": " + ec.message());
    if (auto r = write_file((fs::path(dir) / "genesis.json").string(), plan.genesis.dump(2) + "\n", false); !r)
        return r;
    return write_robot_keys(plan.robots, dir);
}

std::string describe(const GenesisPlan& plan, const std::string& dir) {
    std::ostringstream out;
    auto hash = genesis_hash(plan.genesis);
    out << "genesis " << (fs::path(dir) / "genesis.json").string() << "\n";
    out << "  chain id      " << plan.chain_id << "\n";
    out << "  block period  " << plan.period_s << " s\n";
    out << "  genesis hash  " << (hash ? to_hex_0x(hash->view()) : "?") << "\n";
    out << "  token         " << natives::token_address().hex() << " (swarm:token)\n";
    if (plan.has_task_tree)
        out << "  task tree     " << natives::task_tree_address().hex() << " (swarm:task_tree, mode " << plan.mode
            << ")\n";
    else
        out << "  task tree     not in this build (swarm:task_tree missing)\n";
    out << "  signers       " << plan.robots.size() << "\n";
    for (const auto& r : plan.robots)
        out << "    robot " << r.index << "  " << r.address.hex() << "  " << key_file_path(dir, r.index) << "\n";
    return out.str();
}

}  // namespace swarm::chain::launcher
