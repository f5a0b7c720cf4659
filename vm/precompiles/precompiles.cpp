#include "vm/precompiles/precompiles.hpp"

#include <secp256k1.h>
#include <secp256k1_recovery.h>

#include <algorithm>
#include <cstring>

#include "vm/crypto/hashes.hpp"
#include "vm/crypto/keccak.hpp"
#include "vm/precompiles/blake2f.hpp"
#include "vm/precompiles/bn254.hpp"
#include "vm/precompiles/kzg.hpp"
#include "vm/precompiles/modexp.hpp"

namespace swarm::vm {

namespace {

using u128 = unsigned __int128;

// The highest precompile address of Cancun: 0x0a, the KZG point evaluation (EIP-4844).
constexpr uint8_t kLastPrecompile = 0x0a;

// The address's last byte when it is 0x01..0x0a, otherwise 0.
uint8_t precompile_id(const Address& addr) noexcept {
    for (size_t i = 0; i + 1 < Address::size(); ++i)
        if (addr.bytes[i] != 0) return 0;
    const uint8_t id = addr.bytes[Address::size() - 1];
    return id >= 1 && id <= kLastPrecompile ? id : 0;
}

// base + per_word * ceil(size / 32): the Yellow Paper's linear precompile prices.
int64_t linear_cost(size_t size, int64_t base, int64_t per_word) noexcept {
    const u128 words = (u128{size} + 31) / 32;
    const u128 cost = u128(base) + u128(per_word) * words;
    return cost > u128(INT64_MAX) ? INT64_MAX : static_cast<int64_t>(cost);
}

// Copies `input` into a zeroed buffer of N bytes (right-padding or truncating, as the precompiles read it).
template <size_t N>
std::array<uint8_t, N> padded(bytes_view input) noexcept {
    std::array<uint8_t, N> buf{};
    if (!input.empty()) std::memcpy(buf.data(), input.data(), std::min(input.size(), N));
    return buf;
}

const secp256k1_context* secp_context() noexcept {
    // Created once, then only read: libsecp256k1 allows concurrent use of a context for verification.
    static const secp256k1_context* const ctx = secp256k1_context_create(SECP256K1_CONTEXT_VERIFY);
    return ctx;
}

// Precompile 0x01. Input: hash || v || r || s (32 bytes each, zero-padded). Output: the signer's address
// left-padded to 32 bytes, or empty when v is not 27 or 28, r or s is not in [1, n), or nothing recovers.
bytes ecrecover(bytes_view input) noexcept {
    const auto in = padded<128>(input);
    for (size_t i = 32; i < 63; ++i)
        if (in[i] != 0) return {};
    const uint8_t v = in[63];
    if (v != 27 && v != 28) return {};
    static constexpr uint8_t kZero[32]{};
    if (std::memcmp(in.data() + 64, kZero, 32) == 0 || std::memcmp(in.data() + 96, kZero, 32) == 0) return {};

    const secp256k1_context* ctx = secp_context();
    if (ctx == nullptr) return {};
    secp256k1_ecdsa_recoverable_signature sig;
    // parse_compact rejects r or s >= n (the group order).
    if (!secp256k1_ecdsa_recoverable_signature_parse_compact(ctx, &sig, in.data() + 64, v - 27)) return {};
    secp256k1_pubkey pubkey;
    if (!secp256k1_ecdsa_recover(ctx, &pubkey, &sig, in.data())) return {};
    uint8_t serialized[65];
    size_t len = sizeof serialized;
    secp256k1_ec_pubkey_serialize(ctx, serialized, &len, &pubkey, SECP256K1_EC_UNCOMPRESSED);
    const Hash h = keccak256(bytes_view(serialized + 1, 64));
    bytes out(32, 0);
    std::memcpy(out.data() + 12, h.data() + 12, 20);
    return out;
}

ExecResult make_result(StatusCode status, int64_t gas_left, bytes output = {}) noexcept {
    ExecResult r;
    r.status = status;
    r.gas_left = gas_left;
    r.output = std::move(output);
    return r;
}

}  // namespace

bool is_precompile(const Address& addr) noexcept {
    return precompile_id(addr) != 0;
}

int64_t precompile_gas_cost(const Address& addr, bytes_view input) noexcept {
    switch (precompile_id(addr)) {
        case 1:
            return 3000;
        case 2:
            return linear_cost(input.size(), 60, 12);
        case 3:
            return linear_cost(input.size(), 600, 120);
        case 4:
            return linear_cost(input.size(), 15, 3);
        case 5: {
            const uint64_t g = modexp_gas(input);
            return g > uint64_t{INT64_MAX} ? INT64_MAX : static_cast<int64_t>(g);
        }
        case 6:
            return 150;  // EIP-1108
        case 7:
            return 6000;  // EIP-1108
        case 8: {         // EIP-1108: 45000 + 34000 per pair
            const u128 cost = u128{45000} + u128{34000} * (input.size() / 192);
            return cost > u128(INT64_MAX) ? INT64_MAX : static_cast<int64_t>(cost);
        }
        case 9:  // EIP-152: one gas per round; a malformed length costs nothing and then fails
            return input.size() == kBlake2fInputSize ? blake2f_rounds(input) : 0;
        case 10:  // EIP-4844: a flat price, whatever the input
            return kzg::kPointEvaluationGas;
        default:
            return 0;
    }
}

ExecResult run_precompile(const Address& addr, bytes_view input, int64_t gas) noexcept {
    const uint8_t id = precompile_id(addr);
    if (id == 0) return make_result(StatusCode::internal_error, 0);
    const int64_t cost = precompile_gas_cost(addr, input);
    // A saturated cost stands for a price beyond int64, which no gas budget pays.
    if (cost > gas || cost == INT64_MAX) return make_result(StatusCode::out_of_gas, 0);
    const int64_t gas_left = gas - cost;

    const auto failure = [] { return make_result(StatusCode::precompile_failure, 0); };
    switch (id) {
        case 1:
            return make_result(StatusCode::success, gas_left, ecrecover(input));
        case 2: {
            const Hash h = sha256(input);
            return make_result(StatusCode::success, gas_left, bytes(h.view()));
        }
        case 3: {
            // The 20-byte digest, left-padded to a 32-byte word.
            const auto d = ripemd160(input);
            bytes out(32, 0);
            std::memcpy(out.data() + 12, d.data(), d.size());
            return make_result(StatusCode::success, gas_left, std::move(out));
        }
        case 4:
            return make_result(StatusCode::success, gas_left, bytes(input));
        case 5: {
            auto r = modexp(input);
            // kTooLarge needs more gas than any int64 budget pays in practice (see modexp.hpp); it is priced
            // as running out of gas rather than as a failure of the input.
            if (!r)
                return make_result(
                    r.error() == ModexpError::kTooLarge ? StatusCode::out_of_gas : StatusCode::internal_error, 0);
            return make_result(StatusCode::success, gas_left, std::move(*r));
        }
        case 6:
        case 7: {
            auto r = id == 6 ? bn254::ecadd(input) : bn254::ecmul(input);
            if (!r) return failure();
            return make_result(StatusCode::success, gas_left, bytes(r->data(), r->size()));
        }
        case 8: {
            auto r = bn254::ecpairing(input);
            if (!r) return failure();
            bytes out(32, 0);
            out[31] = *r ? 1 : 0;
            return make_result(StatusCode::success, gas_left, std::move(out));
        }
        case 9: {
            auto r = blake2f(input);
            if (!r) return failure();
            return make_result(StatusCode::success, gas_left, bytes(r->data(), r->size()));
        }
        case 10: {
            auto r = kzg::point_evaluation(input);
            if (!r) return failure();
            return make_result(StatusCode::success, gas_left, bytes(r->data(), r->size()));
        }
        default:
            return make_result(StatusCode::internal_error, 0);
    }
}

}  // namespace swarm::vm
