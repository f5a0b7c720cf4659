#include "vm/crypto/keccak.hpp"

#include <bit>
#include <cstring>

namespace swarm {

namespace {

/// FIPS-202 3.2.5: the iota round constants.
constexpr uint64_t kRoundConstants[24] = {
    0x0000000000000001ULL, 0x0000000000008082ULL, 0x800000000000808aULL, 0x8000000080008000ULL, 0x000000000000808bULL,
    0x0000000080000001ULL, 0x8000000080008081ULL, 0x8000000000008009ULL, 0x000000000000008aULL, 0x0000000000000088ULL,
    0x0000000080008009ULL, 0x000000008000000aULL, 0x000000008000808bULL, 0x800000000000008bULL, 0x8000000000008089ULL,
    0x8000000000008003ULL, 0x8000000000008002ULL, 0x8000000000000080ULL, 0x000000000000800aULL, 0x800000008000000aULL,
    0x8000000080008081ULL, 0x8000000000008080ULL, 0x0000000080000001ULL, 0x8000000080008008ULL,
};

constexpr uint64_t rotl(uint64_t v, int n) noexcept {
    return std::rotl(v, n);
}

/// Lanes are little-endian (FIPS-202 B.1).
inline uint64_t load_le64(const uint8_t* p) noexcept {
    if constexpr (std::endian::native == std::endian::little) {
        uint64_t v;
        std::memcpy(&v, p, 8);
        return v;
    } else {
        uint64_t v = 0;
        for (int i = 7; i >= 0; --i) v = (v << 8) | p[i];
        return v;
    }
}

inline void store_le64(uint8_t* p, uint64_t v) noexcept {
    if constexpr (std::endian::native == std::endian::little) {
        std::memcpy(p, &v, 8);
    } else {
        for (int i = 0; i < 8; ++i) p[i] = static_cast<uint8_t>(v >> (8 * i));
    }
}

/// XORs one 136-byte block into the first 17 lanes.
inline void absorb_block(uint64_t state[25], const uint8_t* block) noexcept {
    for (size_t i = 0; i < Keccak256::kRate / 8; ++i) state[i] ^= load_le64(block + 8 * i);
}

}  // namespace

void keccak_f1600(uint64_t s[25]) noexcept {
    // The state lives in 25 locals so the compiler keeps it in registers; each round is written out
    // in full: theta (c, d), rho and pi fused into b (b[y + 5((2x + 3y) mod 5)] = rot(a[x + 5y], r[x, y])),
    // then chi and iota.
    uint64_t a0 = s[0];
    uint64_t a1 = s[1];
    uint64_t a2 = s[2];
    uint64_t a3 = s[3];
    uint64_t a4 = s[4];
    uint64_t a5 = s[5];
    uint64_t a6 = s[6];
    uint64_t a7 = s[7];
    uint64_t a8 = s[8];
    uint64_t a9 = s[9];
    uint64_t a10 = s[10];
    uint64_t a11 = s[11];
    uint64_t a12 = s[12];
    uint64_t a13 = s[13];
    uint64_t a14 = s[14];
    uint64_t a15 = s[15];
    uint64_t a16 = s[16];
    uint64_t a17 = s[17];
    uint64_t a18 = s[18];
    uint64_t a19 = s[19];
    uint64_t a20 = s[20];
    uint64_t a21 = s[21];
    uint64_t a22 = s[22];
    uint64_t a23 = s[23];
    uint64_t a24 = s[24];
    for (const uint64_t rc : kRoundConstants) {
        const uint64_t c0 = a0 ^ a5 ^ a10 ^ a15 ^ a20;
        const uint64_t c1 = a1 ^ a6 ^ a11 ^ a16 ^ a21;
        const uint64_t c2 = a2 ^ a7 ^ a12 ^ a17 ^ a22;
        const uint64_t c3 = a3 ^ a8 ^ a13 ^ a18 ^ a23;
        const uint64_t c4 = a4 ^ a9 ^ a14 ^ a19 ^ a24;
        const uint64_t d0 = c4 ^ rotl(c1, 1);
        const uint64_t d1 = c0 ^ rotl(c2, 1);
        const uint64_t d2 = c1 ^ rotl(c3, 1);
        const uint64_t d3 = c2 ^ rotl(c4, 1);
        const uint64_t d4 = c3 ^ rotl(c0, 1);
        const uint64_t b0 = a0 ^ d0;
        const uint64_t b1 = rotl(a6 ^ d1, 44);
        const uint64_t b2 = rotl(a12 ^ d2, 43);
        const uint64_t b3 = rotl(a18 ^ d3, 21);
        const uint64_t b4 = rotl(a24 ^ d4, 14);
        const uint64_t b5 = rotl(a3 ^ d3, 28);
        const uint64_t b6 = rotl(a9 ^ d4, 20);
        const uint64_t b7 = rotl(a10 ^ d0, 3);
        const uint64_t b8 = rotl(a16 ^ d1, 45);
        const uint64_t b9 = rotl(a22 ^ d2, 61);
        const uint64_t b10 = rotl(a1 ^ d1, 1);
        const uint64_t b11 = rotl(a7 ^ d2, 6);
        const uint64_t b12 = rotl(a13 ^ d3, 25);
        const uint64_t b13 = rotl(a19 ^ d4, 8);
        const uint64_t b14 = rotl(a20 ^ d0, 18);
        const uint64_t b15 = rotl(a4 ^ d4, 27);
        const uint64_t b16 = rotl(a5 ^ d0, 36);
        const uint64_t b17 = rotl(a11 ^ d1, 10);
        const uint64_t b18 = rotl(a17 ^ d2, 15);
        const uint64_t b19 = rotl(a23 ^ d3, 56);
        const uint64_t b20 = rotl(a2 ^ d2, 62);
        const uint64_t b21 = rotl(a8 ^ d3, 55);
        const uint64_t b22 = rotl(a14 ^ d4, 39);
        const uint64_t b23 = rotl(a15 ^ d0, 41);
        const uint64_t b24 = rotl(a21 ^ d1, 2);
        a0 = b0 ^ (~b1 & b2);
        a1 = b1 ^ (~b2 & b3);
        a2 = b2 ^ (~b3 & b4);
        a3 = b3 ^ (~b4 & b0);
        a4 = b4 ^ (~b0 & b1);
        a5 = b5 ^ (~b6 & b7);
        a6 = b6 ^ (~b7 & b8);
        a7 = b7 ^ (~b8 & b9);
        a8 = b8 ^ (~b9 & b5);
        a9 = b9 ^ (~b5 & b6);
        a10 = b10 ^ (~b11 & b12);
        a11 = b11 ^ (~b12 & b13);
        a12 = b12 ^ (~b13 & b14);
        a13 = b13 ^ (~b14 & b10);
        a14 = b14 ^ (~b10 & b11);
        a15 = b15 ^ (~b16 & b17);
        a16 = b16 ^ (~b17 & b18);
        a17 = b17 ^ (~b18 & b19);
        a18 = b18 ^ (~b19 & b15);
        a19 = b19 ^ (~b15 & b16);
        a20 = b20 ^ (~b21 & b22);
        a21 = b21 ^ (~b22 & b23);
        a22 = b22 ^ (~b23 & b24);
        a23 = b23 ^ (~b24 & b20);
        a24 = b24 ^ (~b20 & b21);
        a0 ^= rc;
    }
    s[0] = a0;
    s[1] = a1;
    s[2] = a2;
    s[3] = a3;
    s[4] = a4;
    s[5] = a5;
    s[6] = a6;
    s[7] = a7;
    s[8] = a8;
    s[9] = a9;
    s[10] = a10;
    s[11] = a11;
    s[12] = a12;
    s[13] = a13;
    s[14] = a14;
    s[15] = a15;
    s[16] = a16;
    s[17] = a17;
    s[18] = a18;
    s[19] = a19;
    s[20] = a20;
    s[21] = a21;
    s[22] = a22;
    s[23] = a23;
    s[24] = a24;
}

Keccak256& Keccak256::update(bytes_view data) noexcept {
    const uint8_t* p = data.data();
    size_t n = data.size();
    if (n == 0) return *this;  // an empty view may carry a null pointer, which memcpy must not see
    if (buffered_ != 0) {
        const size_t take = n < kRate - buffered_ ? n : kRate - buffered_;
        std::memcpy(buffer_ + buffered_, p, take);
        buffered_ += take;
        p += take;
        n -= take;
        if (buffered_ < kRate) return *this;
        absorb_block(state_, buffer_);
        keccak_f1600(state_);
        buffered_ = 0;
    }
    while (n >= kRate) {
        absorb_block(state_, p);
        keccak_f1600(state_);
        p += kRate;
        n -= kRate;
    }
    if (n != 0) {
        std::memcpy(buffer_, p, n);
        buffered_ = n;
    }
    return *this;
}

Hash Keccak256::finalize() noexcept {
    // Original Keccak multi-rate padding pad10*1 with domain bits 0x01 (not SHA-3's 0x06). When only one
    // byte is free both bits land in it: 0x81.
    std::memset(buffer_ + buffered_, 0, kRate - buffered_);
    buffer_[buffered_] ^= 0x01;
    buffer_[kRate - 1] ^= 0x80;
    absorb_block(state_, buffer_);
    keccak_f1600(state_);
    Hash out;
    for (int i = 0; i < 4; ++i) store_le64(out.bytes.data() + 8 * i, state_[i]);
    buffered_ = 0;
    return out;
}

void Keccak256::reset() noexcept {
    std::memset(state_, 0, sizeof(state_));
    buffered_ = 0;
}

Hash keccak256(bytes_view data) noexcept {
    uint64_t state[25]{};
    const uint8_t* p = data.data();
    size_t n = data.size();
    while (n >= Keccak256::kRate) {
        absorb_block(state, p);
        keccak_f1600(state);
        p += Keccak256::kRate;
        n -= Keccak256::kRate;
    }
    uint8_t last[Keccak256::kRate]{};
    if (n != 0) std::memcpy(last, p, n);
    last[n] ^= 0x01;
    last[Keccak256::kRate - 1] ^= 0x80;
    absorb_block(state, last);
    keccak_f1600(state);
    Hash out;
    for (int i = 0; i < 4; ++i) store_le64(out.bytes.data() + 8 * i, state[i]);
    return out;
}

}  // namespace swarm
