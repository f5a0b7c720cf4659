#include "vm/native/storage.hpp"

namespace swarm::vm::native {

uint256 keccak_word(const uint256& v) noexcept {
    uint8_t buf[32];
    store_be(buf, v);
    return load_be32(keccak256(bytes_view(buf, 32)).data());
}

uint256 keccak_words(const uint256& a, const uint256& b) noexcept {
    uint8_t buf[64];
    store_be(buf, a);
    store_be(buf + 32, b);
    return load_be32(keccak256(bytes_view(buf, 64)).data());
}

uint256 keccak_bytes_slot(bytes_view data, const uint256& slot) noexcept {
    uint8_t buf[32];
    store_be(buf, slot);
    Keccak256 h;
    h.update(data).update(bytes_view(buf, 32));
    return load_be32(h.finalize().data());
}

namespace {

/// Solidity docs: a slot holding 2·len+1 (odd) is a long array whose data starts at keccak(slot); an even
/// value is a short array of len = lowest byte / 2 with the data in the high-order bytes.
bool is_long(const uint256& w) noexcept {
    return (w.w[0] & 1) != 0;
}

uint64_t long_length(const uint256& w) noexcept {
    // Lengths beyond 2^63 cannot have been written; saturate rather than wrap for a corrupt slot.
    const uint256 n = w >> 1;
    return n.fits64() ? n.w[0] : UINT64_MAX;
}

}  // namespace

uint64_t StorageByteArray::size() const noexcept {
    const uint256 w = s_->load(slot_);
    if (is_long(w)) return long_length(w);
    return (w.w[0] & 0xff) / 2;
}

bytes StorageByteArray::get_bytes() const {
    const uint256 w = s_->load(slot_);
    uint8_t buf[32];
    if (!is_long(w)) {
        const size_t len = static_cast<size_t>((w.w[0] & 0xff) / 2);
        store_be(buf, w);
        return bytes(buf, len > 31 ? 31 : len);
    }
    const uint64_t len = long_length(w);
    // A length that no contract could have paid to write means the slot is not a byte array; reading it
    // would try to allocate the impossible, so return nothing.
    if (len > (uint64_t{1} << 32)) return {};
    s_->charge_hash(32);
    const uint256 data = keccak_word(slot_);
    bytes out;
    out.reserve(static_cast<size_t>(len < (uint64_t{1} << 20) ? len : (uint64_t{1} << 20)));
    for (uint64_t i = 0; out.size() < len; ++i) {
        store_be(buf, s_->load(data + uint256{i}));
        // Out of gas part-way: the frame has failed, its result is discarded, stop reading.
        if (!s_->ok()) return {};
        const size_t take = static_cast<size_t>(len - out.size() < 32 ? len - out.size() : 32);
        out.append(buf, take);
    }
    return out;
}

void StorageByteArray::set_bytes(bytes_view v) noexcept {
    const uint256 old = s_->load(slot_);
    // A length no contract could have paid to write means the slot never held a long array: nothing to clear.
    const uint64_t old_len = is_long(old) ? long_length(old) : 0;
    const uint64_t old_slots = old_len > (uint64_t{1} << 32) ? 0 : (old_len + 31) / 32;
    uint64_t new_slots = 0;
    uint8_t buf[32]{};
    if (v.size() < 32) {
        std::copy(v.begin(), v.end(), buf);
        buf[31] = static_cast<uint8_t>(v.size() * 2);
        s_->store(slot_, load_be32(buf));
    } else {
        s_->store(slot_, uint256{v.size()} * 2 + 1);
        new_slots = (v.size() + 31) / 32;
        s_->charge_hash(32);
        const uint256 data = keccak_word(slot_);
        for (uint64_t i = 0; i < new_slots; ++i) {
            uint8_t chunk[32]{};
            const size_t off = static_cast<size_t>(i * 32);
            const size_t n = v.size() - off < 32 ? v.size() - off : 32;
            std::copy(v.begin() + off, v.begin() + off + n, chunk);
            s_->store(data + uint256{i}, load_be32(chunk));
        }
    }
    if (old_slots > new_slots) {
        // Each cleared slot costs gas, so a frame cannot loop here for long: it stops when it fails.
        s_->charge_hash(32);
        const uint256 data = keccak_word(slot_);
        for (uint64_t i = new_slots; i < old_slots && s_->ok(); ++i) s_->store(data + uint256{i}, 0);
    }
}

}  // namespace swarm::vm::native
