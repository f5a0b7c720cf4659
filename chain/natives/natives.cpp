#include "chain/natives/natives.hpp"

#include <algorithm>
#include <mutex>
#include <optional>
#include <set>

#include "chain/natives/params.hpp"
#include "contracts/token/token.hpp"
#if SWARM_NATIVES_TASK_TREE
#include "contracts/task_tree/task_tree.hpp"
#endif
#include "vm/native/registry.hpp"

namespace swarm::chain::natives {

namespace {

using nlohmann::json;

Address low_address(uint16_t low) noexcept {
    Address a;
    a.bytes[18] = static_cast<uint8_t>(low >> 8);
    a.bytes[19] = static_cast<uint8_t>(low & 0xff);
    return a;
}

/// The highest precompile address of Cancun (0x0a, KZG point evaluation, EIP-4844).
constexpr uint8_t kLastPrecompile = 0x0a;

bool is_precompile(const Address& a) noexcept {
    for (size_t i = 0; i + 1 < a.bytes.size(); ++i)
        if (a.bytes[i] != 0) return false;
    return a.bytes[19] >= 1 && a.bytes[19] <= kLastPrecompile;
}

Result<std::map<uint256, uint256>> token_storage(const json& params, const std::string& where) {
    contracts::token::TokenGenesis g;
    ParamsReader r(params, where);
    r.string("name", g.name);
    r.string("symbol", g.symbol);
    uint64_t decimals = g.decimals;
    if (r.uint64_range("decimals", decimals, 0, 255)) g.decimals = static_cast<uint8_t>(decimals);
    r.address("minter", g.minter);
    if (const json* balances = r.object("balances")) {
        // nlohmann's object is a std::map: the holders come in key order, whatever the file's order.
        for (const auto& [key, value] : balances->items()) {
            const std::string field = r.path("balances") + "[" + key + "]";
            auto holder = Address::from_hex(key);
            if (!holder) return fail_msg(r.path("balances") + ": not an address (0x + 40 hex digits): \"" + key + "\"");
            if (holder->is_zero()) return fail_msg(field + ": the zero address cannot hold tokens");
            auto amount = parse_uint256_value(value, field);
            if (!amount) return fail(amount.error());
            g.holders.emplace_back(*holder, *amount);
        }
    }
    if (auto done = r.finish(); !done) return fail(done.error());
    auto storage = contracts::token::genesis_storage(g);
    if (!storage) {
        if (storage.error() == contracts::token::TokenError::supply_overflow)
            return fail_msg(where + ".balances: the balances add up to 2^256 or more");
        return fail_msg(where + ": " + contracts::token::to_string(storage.error()));
    }
    return std::move(*storage);
}

#if SWARM_NATIVES_TASK_TREE
namespace tt = contracts::task_tree;

/// The params field(s) a TaskTreeError is about, for the message.
const char* task_tree_error_field(tt::TaskTreeError e) noexcept {
    switch (e) {
        case tt::TaskTreeError::invalid_quota: return "q_r_num";
        case tt::TaskTreeError::invalid_swarm_size: return "swarm_size";
        case tt::TaskTreeError::invalid_length_scale: return "root_length_scale_um";
        case tt::TaskTreeError::invalid_noise: return "grf_noise_shift";
        case tt::TaskTreeError::invalid_tolerance: return "root_tolerance_um";
        case tt::TaskTreeError::invalid_steps: return "max_descent_steps";
        case tt::TaskTreeError::invalid_distance: return "distance_scale_um";
        case tt::TaskTreeError::invalid_exploration: return "exploration_factor_den";
        case tt::TaskTreeError::zero_token: return "token";
        case tt::TaskTreeError::supply_overflow: return "per_robot_balance";
    }
    return "?";
}

Result<std::map<uint256, uint256>> task_tree_storage(const json& params, const std::string& where) {
    tt::TaskTreeParams p;
    ParamsReader r(params, where);
    std::string mode;
    if (r.string("mode", mode)) {
        if (mode == "H")
            p.mode = tt::Mode::h;
        else if (mode == "M")
            p.mode = tt::Mode::m;
        else
            r.error("mode", "must be \"H\" or \"M\" (got \"" + mode + "\")");
    }
    r.address("token", p.token);
    constexpr uint64_t kU64Max = ~uint64_t{0};
    constexpr uint64_t kTwo32 = uint64_t{1} << 32;
    constexpr int64_t kI64Max = ~uint64_t{0} >> 1;
    r.uint64_range("swarm_size", p.swarm_size, 1, kU64Max);
    r.uint256_field("per_robot_balance", p.per_robot_balance);
    r.uint256_field("initial_supply", p.initial_supply);
    r.uint64_range("q_r_num", p.q_r_num, 1, kTwo32);
    r.uint64_range("q_r_den", p.q_r_den, 1, kTwo32);
    r.uint256_field("landmark_inflation", p.landmark_inflation);
    r.uint64_range("exploration_factor_num", p.exploration_factor_num, 0, kU64Max);
    r.uint64_range("exploration_factor_den", p.exploration_factor_den, 1, kU64Max);
    constexpr int64_t kMaxScale = int64_t{1} << 30;
    r.int64_range("root_length_scale_um", p.root_length_scale_um, 1, kMaxScale);
    r.int64_range("landmark_length_scale_um", p.landmark_length_scale_um, 1, kMaxScale);
    r.int64_range("free_length_scale_um", p.free_length_scale_um, 1, kMaxScale);
    uint64_t shift = p.grf_noise_shift;
    if (r.uint64_range("grf_noise_shift", shift, 0, 30)) p.grf_noise_shift = static_cast<uint32_t>(shift);
    r.int64_range("root_tolerance_um", p.root_tolerance_um, 0, kI64Max);
    r.int64_range("landmark_tolerance_um", p.landmark_tolerance_um, 0, kI64Max);
    uint64_t steps = p.max_descent_steps;
    if (r.uint64_range("max_descent_steps", steps, 1, 256)) p.max_descent_steps = static_cast<uint32_t>(steps);
    uint64_t cap = p.neighbour_cap;
    if (r.uint64_range("neighbour_cap", cap, 1, 256)) p.neighbour_cap = static_cast<uint32_t>(cap);
    r.int64_range("distance_scale_um", p.distance_scale_um, 1, kI64Max);
    r.uint64_range("removal_delay_blocks", p.removal_delay_blocks, 0, kU64Max);
    r.boolean("distance_penalty", p.distance_penalty);
    if (auto done = r.finish(); !done) return fail(done.error());
    if (p.q_r_num > p.q_r_den)
        return fail_msg(r.path("q_r_num") + ": q_r = q_r_num / q_r_den must be at most 1 (" +
                        std::to_string(p.q_r_num) + " > " + std::to_string(p.q_r_den) + ")");
    auto storage = tt::genesis_storage(p);
    if (!storage) return fail_msg(r.path(task_tree_error_field(storage.error())) + ": " + tt::to_string(storage.error()));
    return std::move(*storage);
}
#endif

}  // namespace

Address token_address() noexcept {
    return low_address(0x5001);
}

Address task_tree_address() noexcept {
    return low_address(0x5002);
}

std::vector<std::string> known_kinds() {
    std::vector<std::string> kinds{std::string(kTokenKind)};
#if SWARM_NATIVES_TASK_TREE
    kinds.emplace_back(kTaskTreeKind);
#endif
    std::sort(kinds.begin(), kinds.end());
    return kinds;
}

bool is_known_kind(std::string_view kind) noexcept {
#if SWARM_NATIVES_TASK_TREE
    if (kind == kTaskTreeKind) return true;
#endif
    return kind == kTokenKind;
}

Result<void> register_natives(vm::native::NativeRegistry& registry) {
    if (registry.find(kTokenKind) == nullptr) {
        auto r = contracts::token::register_token(registry);
        if (!r) return fail_msg(std::string("native registry: swarm:token refused: ") + vm::native::to_string(r.error()));
    }
#if SWARM_NATIVES_TASK_TREE
    if (registry.find(kTaskTreeKind) == nullptr) {
        auto r = tt::register_task_tree(registry);
        if (!r)
            return fail_msg(std::string("native registry: swarm:task_tree refused: ") + vm::native::to_string(r.error()));
    }
#endif
    return {};
}

Result<const vm::native::NativeRegistry*> default_natives() {
    static std::once_flag once;
    static std::optional<Error> failure;
    std::call_once(once, [] {
        if (auto r = register_natives(vm::native::default_registry()); !r) failure = r.error();
    });
    if (failure) return fail(*failure);
    return &vm::native::default_registry();
}

Result<std::map<uint256, uint256>> genesis_storage(const NativeSpec& spec, const std::string& where) {
    auto params = parse_params_object(spec.params_json, where + ".params");
    if (!params) return fail(params.error());
    if (spec.kind == kTokenKind) return token_storage(*params, where + ".params");
#if SWARM_NATIVES_TASK_TREE
    if (spec.kind == kTaskTreeKind) return task_tree_storage(*params, where + ".params");
#endif
    std::string known;
    for (const auto& k : known_kinds()) known += (known.empty() ? "" : ", ") + k;
    return fail_msg(where + ".kind: unknown native kind \"" + spec.kind + "\" (known kinds: " + known + ")");
}

Result<void> install_natives(const Genesis& genesis, State& state) {
    std::set<Address> seen;
    for (size_t i = 0; i < genesis.native.size(); ++i) {
        const NativeSpec& spec = genesis.native[i];
        const std::string where = "native[" + std::to_string(i) + "]";
        if (spec.address.is_zero()) return fail_msg(where + ".address: the zero address cannot hold a contract");
        if (is_precompile(spec.address))
            return fail_msg(where + ".address: " + spec.address.hex() + " is a precompile address");
        if (!seen.insert(spec.address).second)
            return fail_msg(where + ".address: " + spec.address.hex() + " already holds another native entry");
        if (genesis.alloc.contains(spec.address))
            return fail_msg(where + ".address: " + spec.address.hex() + " is also an \"alloc\" account");
        auto storage = genesis_storage(spec, where);
        if (!storage) return fail(storage.error());
        // Nonce 1 as for any created contract (EIP-161), so the account is never "empty".
        state.put_account(spec.address, 1, uint256{}, vm::native::native_code(spec.kind), *storage);
    }
    return {};
}

Result<State> genesis_state_with_natives(const Genesis& genesis) {
    if (auto reg = default_natives(); !reg) return fail(reg.error());
    State state = genesis_state(genesis);
    if (auto r = install_natives(genesis, state); !r) return fail(r.error());
    return state;
}

}  // namespace swarm::chain::natives
