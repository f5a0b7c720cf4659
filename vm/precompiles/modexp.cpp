#include "vm/precompiles/modexp.hpp"

#include <openssl/bn.h>

#include <algorithm>
#include <bit>
#include <memory>

namespace swarm::vm {

std::string_view to_string(ModexpError e) noexcept {
    switch (e) {
        case ModexpError::kTooLarge:
            return "modexp modulus too large";
        case ModexpError::kOutOfMemory:
            return "modexp out of memory";
    }
    return "unknown modexp error";
}

namespace {

using u128 = unsigned __int128;
constexpr uint64_t kHuge = UINT64_MAX;

// A 32-byte big-endian length word at `offset`, missing bytes zero; kHuge when it does not fit in 64 bits.
uint64_t read_length(bytes_view input, size_t offset) noexcept {
    uint64_t v = 0;
    for (size_t i = 0; i < 32; ++i) {
        const size_t pos = offset + i;
        const uint8_t b = pos < input.size() ? input[pos] : 0;
        if (i < 24) {
            if (b != 0) return kHuge;
        } else {
            v = (v << 8) | b;
        }
    }
    return v;
}

// The part of [offset, offset + len) that lies inside the input (the rest is implicit zeros).
bytes_view present(bytes_view input, u128 offset, uint64_t len) noexcept {
    if (offset >= input.size()) return {};
    const size_t start = static_cast<size_t>(offset);
    const size_t n = static_cast<size_t>(std::min<u128>(len, input.size() - start));
    return input.substr(start, n);
}

struct Lengths {
    uint64_t base, exp, mod;
};

Lengths read_lengths(bytes_view input) noexcept {
    return {read_length(input, 0), read_length(input, 32), read_length(input, 64)};
}

// Bit length of the first min(exp_len, 32) bytes of the exponent, read as a big-endian number.
unsigned exponent_head_bits(bytes_view input, const Lengths& len) noexcept {
    const uint64_t head_len = std::min<uint64_t>(len.exp, 32);
    const bytes_view head = present(input, u128{96} + len.base, head_len);
    // Bytes past the input are zeros at the low end of the head: they shift the value left.
    for (size_t i = 0; i < head.size(); ++i)
        if (head[i] != 0) return static_cast<unsigned>(8 * (head_len - i) - std::countl_zero(head[i]));
    return 0;
}

struct BnFree {
    void operator()(BIGNUM* b) const noexcept { BN_free(b); }
    void operator()(BN_CTX* c) const noexcept { BN_CTX_free(c); }
};
using Bn = std::unique_ptr<BIGNUM, BnFree>;
using BnCtx = std::unique_ptr<BN_CTX, BnFree>;

Bn from_bytes(bytes_view b) noexcept {
    return Bn(BN_bin2bn(b.data(), static_cast<int>(b.size()), nullptr));
}

}  // namespace

uint64_t modexp_gas(bytes_view input) noexcept {
    // EIP-2565.
    const Lengths len = read_lengths(input);
    const uint64_t max_len = std::max(len.base, len.mod);
    u128 complexity = 0;
    if (max_len != 0) {
        if (max_len > (uint64_t{1} << 40)) return kHuge;  // words^2 / 3 alone exceeds 2^64
        const u128 words = (u128{max_len} + 7) / 8;
        complexity = words * words;
    }
    if (complexity == 0) return 200;

    const unsigned head_bits = exponent_head_bits(input, len);
    u128 iterations = head_bits == 0 ? 0 : head_bits - 1;
    if (len.exp > 32) {
        if (len.exp == kHuge) return kHuge;  // complexity >= 1 and 8 * (exp_len - 32) >= 2^64 * 8 / 3
        iterations += u128{8} * (len.exp - 32);
    }
    iterations = std::max<u128>(iterations, 1);

    // complexity < 2^75 and iterations < 2^68; saturate the product instead of overflowing.
    if (iterations > (~u128{0}) / complexity) return kHuge;
    const u128 gas = complexity * iterations / 3;
    if (gas > kHuge) return kHuge;
    return std::max<uint64_t>(static_cast<uint64_t>(gas), 200);
}

Result<bytes, ModexpError> modexp(bytes_view input) noexcept {
    const Lengths len = read_lengths(input);
    if (len.mod == 0) return bytes{};
    if (len.mod > kMaxModexpModulusLength) return fail(ModexpError::kTooLarge);
    // OpenSSL takes int lengths; an EVM input this long could never have been paid for.
    if (input.size() > static_cast<size_t>(INT32_MAX)) return fail(ModexpError::kTooLarge);

    // EIP-198 layout after the three length words: base, exponent, modulus, right-padded with zeros where the
    // input ends. The modulus comes last, so if the base or the exponent runs past the input the modulus is all
    // zeros; only the modulus itself can be cut short, and then it is (present bytes) * 256^missing.
    const u128 exp_off = u128{96} + len.base;
    const u128 mod_off = exp_off + len.exp;
    const bytes_view mod_in = present(input, mod_off, len.mod);

    bytes out(static_cast<size_t>(len.mod), 0);
    BnCtx ctx(BN_CTX_new());
    Bn mod = from_bytes(mod_in);
    if (!ctx || !mod) return fail(ModexpError::kOutOfMemory);
    if (BN_is_zero(mod.get())) return out;  // x mod 0 is defined as 0
    if (mod_in.size() < len.mod && !BN_lshift(mod.get(), mod.get(), static_cast<int>(8 * (len.mod - mod_in.size()))))
        return fail(ModexpError::kOutOfMemory);

    // A non-zero modulus means the base and the exponent lie entirely inside the input.
    Bn base = from_bytes(present(input, 96, len.base));
    Bn exp = from_bytes(present(input, exp_off, len.exp));
    Bn result(BN_new());
    if (!base || !exp || !result) return fail(ModexpError::kOutOfMemory);
    if (!BN_nnmod(base.get(), base.get(), mod.get(), ctx.get())) return fail(ModexpError::kOutOfMemory);
    // BN_mod_exp gives 1 mod m for a zero exponent, including 0^0, as EIP-198 does.
    if (!BN_mod_exp(result.get(), base.get(), exp.get(), mod.get(), ctx.get())) return fail(ModexpError::kOutOfMemory);
    if (BN_bn2binpad(result.get(), out.data(), static_cast<int>(out.size())) < 0)
        return fail(ModexpError::kOutOfMemory);
    return out;
}

}  // namespace swarm::vm
