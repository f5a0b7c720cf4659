#include "chain/types/log.hpp"

#include "vm/crypto/keccak.hpp"
#include "vm/rlp/rlp.hpp"

namespace swarm::chain {

namespace {

/// Yellow Paper 4.3.1: the bit indexes are the low 11 bits of the first three byte pairs of keccak256(item).
template <class F>
void for_each_bloom_bit(bytes_view item, F&& f) noexcept {
    const Hash h = keccak256(item);
    for (size_t i = 0; i < 6; i += 2) {
        const unsigned bit = ((static_cast<unsigned>(h.bytes[i]) << 8) | h.bytes[i + 1]) & 2047u;
        // Bit 0 is the least significant bit of the last byte.
        f(255 - bit / 8, static_cast<uint8_t>(1u << (bit % 8)));
    }
}

void add_log(rlp::Encoder& e, const Log& log) {
    e.begin_list().add_string(log.address.view()).begin_list();
    for (const Hash& t : log.topics) e.add_string(t.view());
    e.end_list().add_string(log.data).end_list();
}

}  // namespace

void Bloom::add(bytes_view item) noexcept {
    for_each_bloom_bit(item, [this](size_t byte, uint8_t mask) { bytes[byte] |= mask; });
}

bool Bloom::may_contain(bytes_view item) const noexcept {
    bool all = true;
    for_each_bloom_bit(item, [&](size_t byte, uint8_t mask) { all = all && (bytes[byte] & mask) != 0; });
    return all;
}

Bloom& Bloom::operator|=(const Bloom& other) noexcept {
    for (size_t i = 0; i < bytes.size(); ++i) bytes[i] |= other.bytes[i];
    return *this;
}

Bloom logs_bloom(std::span<const Log> logs) noexcept {
    Bloom bloom;
    for (const Log& log : logs) {
        bloom.add(log.address.view());
        for (const Hash& t : log.topics) bloom.add(t.view());
    }
    return bloom;
}

bytes encode_log(const Log& log) {
    rlp::Encoder e;
    add_log(e, log);
    return std::move(e).finish();
}

bytes encode_logs(std::span<const Log> logs) {
    rlp::Encoder e;
    e.begin_list();
    for (const Log& log : logs) add_log(e, log);
    e.end_list();
    return std::move(e).finish();
}

Hash logs_hash(std::span<const Log> logs) {
    return keccak256(encode_logs(logs));
}

}  // namespace swarm::chain
