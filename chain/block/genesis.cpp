#include "chain/block/genesis.hpp"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "chain/state/state_root.hpp"

namespace swarm::chain {

namespace {

using nlohmann::json;

// This library builds without exceptions: every access below checks the JSON type first, so nlohmann's
// throwing paths (which would abort) are never reached.

Result<uint256> as_uint256(const json& v, const std::string& what) {
    if (v.is_number_unsigned()) return uint256{v.get<uint64_t>()};
    if (v.is_number_integer()) {
        const int64_t i = v.get<int64_t>();
        if (i < 0) return fail_msg(what + ": negative");
        return uint256{static_cast<uint64_t>(i)};
    }
    if (v.is_string()) {
        const auto& s = v.get_ref<const std::string&>();
        auto r = parse_uint256(s);
        if (!r) return fail_msg(what + ": not an integer: " + s);
        return *r;
    }
    return fail_msg(what + ": expected an integer");
}

Result<uint64_t> as_uint64(const json& v, const std::string& what) {
    auto r = as_uint256(v, what);
    if (!r) return fail(r.error());
    if (!r->fits64()) return fail_msg(what + ": above 2^64-1");
    return r->low64();
}

Result<bytes> as_hex(const json& v, const std::string& what) {
    if (!v.is_string()) return fail_msg(what + ": expected a hex string");
    auto b = from_hex(v.get_ref<const std::string&>());
    if (!b) return fail_msg(what + ": bad hex");
    return *b;
}

Result<Address> as_address(const json& v, const std::string& what) {
    if (!v.is_string()) return fail_msg(what + ": expected an address string");
    auto a = Address::from_hex(v.get_ref<const std::string&>());
    if (!a) return fail_msg(what + ": bad address");
    return *a;
}

Result<void> parse_config(const json& c, ChainConfig& config) {
    if (!c.is_object()) return fail_msg("config: expected an object");
    if (auto it = c.find("chainId"); it != c.end()) {
        auto v = as_uint64(*it, "config.chainId");
        if (!v) return fail(v.error());
        config.chain_id = *v;
    }
    if (auto it = c.find("baseFeePerGas"); it != c.end()) {
        auto v = as_uint256(*it, "config.baseFeePerGas");
        if (!v) return fail(v.error());
        config.base_fee_per_gas = *v;
    }
    if (auto it = c.find("clique"); it != c.end()) {
        if (!it->is_object()) return fail_msg("config.clique: expected an object");
        if (auto p = it->find("period"); p != it->end()) {
            auto v = as_uint64(*p, "config.clique.period");
            if (!v) return fail(v.error());
            config.clique.period = *v;
        }
        if (auto p = it->find("epoch"); p != it->end()) {
            auto v = as_uint64(*p, "config.clique.epoch");
            if (!v) return fail(v.error());
            if (*v == 0) return fail_msg("config.clique.epoch: must be positive");
            config.clique.epoch = *v;
        }
    }
    return {};
}

Result<GenesisAccount> parse_account(const json& a, const std::string& where) {
    if (!a.is_object()) return fail_msg(where + ": expected an object");
    GenesisAccount acc;
    if (auto it = a.find("balance"); it != a.end()) {
        auto v = as_uint256(*it, where + ".balance");
        if (!v) return fail(v.error());
        acc.balance = *v;
    }
    if (auto it = a.find("nonce"); it != a.end()) {
        auto v = as_uint64(*it, where + ".nonce");
        if (!v) return fail(v.error());
        acc.nonce = *v;
    }
    if (auto it = a.find("code"); it != a.end()) {
        auto v = as_hex(*it, where + ".code");
        if (!v) return fail(v.error());
        acc.code = std::move(*v);
    }
    if (auto it = a.find("storage"); it != a.end()) {
        if (!it->is_object()) return fail_msg(where + ".storage: expected an object");
        for (const auto& [key, value] : it->items()) {
            auto k = parse_uint256(key);
            if (!k) return fail_msg(where + ".storage: bad slot " + key);
            auto v = as_uint256(value, where + ".storage[" + key + "]");
            if (!v) return fail(v.error());
            if (*v) acc.storage[*k] = *v;
        }
    }
    return acc;
}

}  // namespace

bytes checkpoint_extra_data(const std::vector<Address>& sorted_signers) {
    bytes extra(32, 0);
    for (const Address& a : sorted_signers) extra.append(a.view());
    extra.append(65, 0);
    return extra;
}

Result<Genesis> parse_genesis(std::string_view text) noexcept {
    const json doc = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded()) return fail_msg("genesis: not valid JSON");
    if (!doc.is_object()) return fail_msg("genesis: expected an object");
    Genesis g;
    if (auto it = doc.find("config"); it != doc.end()) {
        if (auto r = parse_config(*it, g.config); !r) return fail(r.error());
    }
    if (auto it = doc.find("timestamp"); it != doc.end()) {
        auto v = as_uint64(*it, "timestamp");
        if (!v) return fail(v.error());
        g.timestamp = *v;
    }
    if (auto it = doc.find("gasLimit"); it != doc.end()) {
        auto v = as_uint64(*it, "gasLimit");
        if (!v) return fail(v.error());
        g.gas_limit = *v;
    }
    if (auto it = doc.find("signers"); it != doc.end()) {
        if (!it->is_array()) return fail_msg("signers: expected an array");
        for (size_t i = 0; i < it->size(); ++i) {
            auto a = as_address((*it)[i], "signers[" + std::to_string(i) + "]");
            if (!a) return fail(a.error());
            g.signers.push_back(*a);
        }
    } else if (auto ex = doc.find("extraData"); ex != doc.end()) {
        auto extra = as_hex(*ex, "extraData");
        if (!extra) return fail(extra.error());
        // EIP-225: vanity (32) || signers (20 each) || seal (65).
        if (extra->size() < 32 + 65 || (extra->size() - 97) % 20 != 0)
            return fail_msg("extraData: not 32 bytes vanity + 20*N signers + 65 bytes seal");
        for (size_t off = 32; off + 65 < extra->size(); off += 20)
            g.signers.push_back(Address::from_view(bytes_view{extra->data() + off, 20}));
    }
    std::sort(g.signers.begin(), g.signers.end());
    if (std::adjacent_find(g.signers.begin(), g.signers.end()) != g.signers.end())
        return fail_msg("signers: duplicate signer");
    if (g.signers.empty()) return fail_msg("genesis: no signers (give \"signers\" or \"extraData\")");
    if (auto it = doc.find("alloc"); it != doc.end()) {
        if (!it->is_object()) return fail_msg("alloc: expected an object");
        for (const auto& [key, value] : it->items()) {
            auto addr = Address::from_hex(key);
            if (!addr) return fail_msg("alloc: bad address " + key);
            auto acc = parse_account(value, "alloc[" + key + "]");
            if (!acc) return fail(acc.error());
            g.alloc[*addr] = std::move(*acc);
        }
    }
    if (auto it = doc.find("native"); it != doc.end()) {
        if (!it->is_array()) return fail_msg("native: expected an array");
        for (size_t i = 0; i < it->size(); ++i) {
            const json& n = (*it)[i];
            const std::string where = "native[" + std::to_string(i) + "]";
            if (!n.is_object()) return fail_msg(where + ": expected an object");
            NativeSpec spec;
            const auto kind = n.find("kind");
            if (kind == n.end() || !kind->is_string()) return fail_msg(where + ".kind: expected a string");
            spec.kind = kind->get<std::string>();
            const auto address = n.find("address");
            if (address == n.end()) return fail_msg(where + ".address: missing");
            auto a = as_address(*address, where + ".address");
            if (!a) return fail(a.error());
            spec.address = *a;
            spec.params_json = "{}";
            if (auto p = n.find("params"); p != n.end()) {
                if (!p->is_object()) return fail_msg(where + ".params: expected an object");
                spec.params_json = p->dump(-1, ' ', false, json::error_handler_t::replace);
            }
            g.native.push_back(std::move(spec));
        }
    }
    return g;
}

State genesis_state(const Genesis& genesis) {
    State state;
    for (const auto& [addr, acc] : genesis.alloc)
        state.put_account(addr, acc.nonce, acc.balance, acc.code, acc.storage);
    return state;
}

Block genesis_block(const Genesis& genesis, const State& state) {
    Block b;
    Header& h = b.header;
    h.difficulty = 1;
    h.number = 0;
    h.gas_limit = genesis.gas_limit;
    h.timestamp = genesis.timestamp;
    h.extra_data = checkpoint_extra_data(genesis.signers);
    h.base_fee_per_gas = genesis.config.base_fee_per_gas;
    h.state_root = state_root(state);
    return b;
}

}  // namespace swarm::chain
