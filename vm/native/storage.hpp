#pragma once
/// Typed contract storage with Solidity's storage layout (Solidity docs, "Layout of State Variables in
/// Storage"), so that eth_getStorageAt, the state root and a Solidity reimplementation of the same contract
/// all see the same slots:
///
///   Value<T>            a value type at (slot, byte offset); small types pack like solc packs them (lower-order
///                       aligned, read-modify-write of the shared slot)
///   Mapping<K, V>       entry for key k at keccak256(h(k) ‖ pad32(slot)); h pads value types to 32 bytes like
///                       the ABI does and leaves string/bytes keys unpadded
///   Array<T>            length at slot, element i at keccak256(pad32(slot)) + i·stride; elements smaller than
///                       17 bytes pack 32/size to a slot, as in solc
///   StorageString       string/bytes: fewer than 32 bytes inline (data high-aligned, 2·len in the lowest
///   StorageBytes        byte), else 2·len+1 in the slot and the data from keccak256(pad32(slot))
///   structs             any class with `static constexpr uint64_t kSlots` and a constructor
///                       (StorageBackend&, const uint256& base) that places its members at base, base+1, ...
///                       (StorageLayout computes Solidity's member positions)
///
/// Handles are cheap values that borrow the backend (a CallContext during a call, MapStorage for genesis);
/// they must not outlive it. All methods are noexcept; a CallContext that has failed (out of gas, static
/// violation) turns every read into 0 and every write into a no-op, so handler code needs no error checks
/// on storage access.

#include <cstdint>
#include <map>
#include <string>
#include <type_traits>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/crypto/keccak.hpp"
#include "vm/native/abi_types.hpp"

namespace swarm::vm::native {

/// Where storage handles read and write. Not thread-safe.
class StorageBackend {
  public:
    virtual ~StorageBackend() = default;
    /// The slot's value, 0 when unset.
    virtual uint256 load(const uint256& slot) noexcept = 0;
    virtual void store(const uint256& slot, const uint256& value) noexcept = 0;
    /// Charges the KECCAK256 price for hashing `size` bytes to derive a slot; gas-free backends ignore it.
    virtual void charge_hash(size_t size) noexcept { (void)size; }
    /// False once the backend has stopped serving (a call frame that failed): loops over storage stop then.
    virtual bool ok() const noexcept { return true; }
};

/// A gas-free backend over an ordered map: genesis allocation and tests. Zero values are not kept, so
/// slots() is exactly what a state trie would hold.
class MapStorage final : public StorageBackend {
  public:
    uint256 load(const uint256& slot) noexcept override {
        const auto it = slots_.find(slot);
        return it == slots_.end() ? uint256{} : it->second;
    }
    void store(const uint256& slot, const uint256& value) noexcept override {
        if (value)
            slots_[slot] = value;
        else
            slots_.erase(slot);
    }
    /// The non-zero slots, in slot order.
    const std::map<uint256, uint256>& slots() const noexcept { return slots_; }

  private:
    std::map<uint256, uint256> slots_;
};

/// keccak256 of the 32-byte big-endian encoding of `v` (an array's data slot).
uint256 keccak_word(const uint256& v) noexcept;
/// keccak256(a ‖ b) of two words (a mapping entry for a value-type key).
uint256 keccak_words(const uint256& a, const uint256& b) noexcept;
/// keccak256(data ‖ pad32(slot)) (a mapping entry for a string or bytes key).
uint256 keccak_bytes_slot(bytes_view data, const uint256& slot) noexcept;

/// How a value type sits in storage: its size in bytes and its lower-order-aligned representation.
/// Only the specialisations below exist, so StorageValueType<T> is false for anything else.
template <class T, class Enable = void>
struct StorageCodec;

template <>
struct StorageCodec<uint256> {
    static constexpr unsigned kSize = 32;
    static uint256 to_word(const uint256& v) noexcept { return v; }
    static uint256 from_word(const uint256& w) noexcept { return w; }
};
template <>
struct StorageCodec<Int256> {
    static constexpr unsigned kSize = 32;
    static uint256 to_word(const Int256& v) noexcept { return v.bits; }
    static Int256 from_word(const uint256& w) noexcept { return {w}; }
};
template <>
struct StorageCodec<bool> {
    static constexpr unsigned kSize = 1;
    static uint256 to_word(bool v) noexcept { return uint256{v ? 1u : 0u}; }
    static bool from_word(const uint256& w) noexcept { return static_cast<bool>(w); }
};
template <class T>
struct StorageCodec<T, std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool> && (sizeof(T) <= 8)>> {
    static constexpr unsigned kSize = sizeof(T);
    static uint256 to_word(T v) noexcept {
        // Two's complement within kSize bytes: solc stores int8(-1) in a packed slot as 0xff.
        return uint256{static_cast<uint64_t>(static_cast<std::make_unsigned_t<T>>(v))};
    }
    static T from_word(const uint256& w) noexcept {
        return static_cast<T>(static_cast<std::make_unsigned_t<T>>(w.w[0]));
    }
};
template <>
struct StorageCodec<Address> {
    static constexpr unsigned kSize = 20;
    static uint256 to_word(const Address& a) noexcept { return load_be(a.view()); }
    static Address from_word(const uint256& w) noexcept {
        uint8_t buf[32];
        store_be(buf, w);
        return Address::from_view(bytes_view(buf + 12, 20));
    }
};
template <size_t N>
struct FixedBytesCodec {
    static constexpr unsigned kSize = N;
    template <class B>
    static uint256 to_word(const B& b) noexcept {
        return load_be(b.view());
    }
    static FixedBytes<N> from_word(const uint256& w) noexcept {
        uint8_t buf[32];
        store_be(buf, w);
        return FixedBytes<N>::from_view(bytes_view(buf + 32 - N, N));
    }
};
template <>
struct StorageCodec<Hash> : FixedBytesCodec<32> {
    static Hash from_word(const uint256& w) noexcept { return Hash{FixedBytesCodec<32>::from_word(w)}; }
};
template <size_t N>
struct StorageCodec<FixedBytes<N>> : FixedBytesCodec<N> {};

/// True for the types Value<T> can hold.
template <class T>
concept StorageValueType = requires(const T& v, const uint256& w) {
    {StorageCodec<T>::kSize};
    { StorageCodec<T>::to_word(v) } -> std::same_as<uint256>;
};

/// True for storage containers and structs placed by their first slot (Mapping, Array, strings, structs).
template <class T>
concept StorageRefType = requires {
    T::kSlots;
}
&&std::is_constructible_v<T, StorageBackend&, const uint256&>;

/// A value type at (slot, offset); offset counts bytes from the low-order end of the slot.
template <StorageValueType T>
class Value {
  public:
    static constexpr uint64_t kSlots = 1;
    static constexpr unsigned kSize = StorageCodec<T>::kSize;

    Value(StorageBackend& s, const uint256& slot, unsigned offset = 0) noexcept
        : s_(&s), slot_(slot), offset_(offset) {}

    /// Reads the value (one SLOAD).
    T get() const noexcept {
        const uint256 w = s_->load(slot_);
        if constexpr (kSize == 32)
            return StorageCodec<T>::from_word(w);
        else
            return StorageCodec<T>::from_word((w >> (8 * offset_)) & mask());
    }
    /// Writes the value: one SSTORE for a full slot, SLOAD + SSTORE for a packed one (as solc does).
    void set(const T& v) noexcept {
        if constexpr (kSize == 32) {
            s_->store(slot_, StorageCodec<T>::to_word(v));
        } else {
            const uint256 old = s_->load(slot_);
            const uint256 shifted_mask = mask() << (8 * offset_);
            s_->store(slot_, (old & ~shifted_mask) | ((StorageCodec<T>::to_word(v) & mask()) << (8 * offset_)));
        }
    }
    /// Solidity's `delete`: sets the value to zero.
    void clear() noexcept { set(T{}); }

    const uint256& slot() const noexcept { return slot_; }
    unsigned offset() const noexcept { return offset_; }

  private:
    static uint256 mask() noexcept { return (uint256{1} << (8 * kSize)) - 1; }
    StorageBackend* s_;
    uint256 slot_;
    unsigned offset_;
};

namespace storage_detail {

/// What an element or entry at `slot` is: a Value for value types, the container/struct itself otherwise.
template <class V>
struct Ref;
template <StorageValueType V>
struct Ref<V> {
    using type = Value<V>;
    static type make(StorageBackend& s, const uint256& slot, unsigned offset = 0) noexcept { return {s, slot, offset}; }
};
template <StorageRefType V>
struct Ref<V> {
    using type = V;
    static type make(StorageBackend& s, const uint256& slot, unsigned = 0) noexcept { return V(s, slot); }
};

template <class K>
concept ByteKey = std::is_same_v<K, std::string> || std::is_same_v<K, bytes>;

}  // namespace storage_detail

/// mapping(K => V). K is a value type, std::string or bytes; V a value type, a container or a struct.
template <class K, class V>
class Mapping {
  public:
    static constexpr uint64_t kSlots = 1;

    Mapping(StorageBackend& s, const uint256& slot) noexcept : s_(&s), slot_(slot) {}

    /// The entry for `key` (no storage access; charges the slot hash: 42 gas for a value-type key).
    typename storage_detail::Ref<V>::type operator[](const K& key) const noexcept {
        return storage_detail::Ref<V>::make(*s_, entry_slot(key));
    }
    /// The slot where the entry for `key` starts.
    uint256 entry_slot(const K& key) const noexcept {
        if constexpr (storage_detail::ByteKey<K>) {
            bytes_view data;
            if constexpr (std::is_same_v<K, bytes>)
                data = key;
            else
                data = as_bytes(key);
            s_->charge_hash(data.size() + 32);
            return keccak_bytes_slot(data, slot_);
        } else {
            bytes word;
            AbiTraits<K>::encode(word, key);  // h(k): the 32-byte ABI form of the key
            s_->charge_hash(64);
            return keccak_words(load_be32(word.data()), slot_);
        }
    }
    const uint256& slot() const noexcept { return slot_; }

  private:
    StorageBackend* s_;
    uint256 slot_;
};

/// A dynamic storage array T[]. Index checks are the caller's: at() past length() addresses a slot that
/// Solidity would refuse with Panic(0x32) (use CallContext::panic).
template <class T>
class Array {
  public:
    static constexpr uint64_t kSlots = 1;

    Array(StorageBackend& s, const uint256& slot) noexcept : s_(&s), slot_(slot) {}

    /// The length (one SLOAD).
    uint256 length() const noexcept { return s_->load(slot_); }

    /// Element i (no storage access; charges the data-slot hash).
    typename storage_detail::Ref<T>::type at(const uint256& i) const noexcept {
        const uint256 base = data_slot();
        if constexpr (StorageValueType<T>) {
            constexpr unsigned size = StorageCodec<T>::kSize;
            if constexpr (size <= 16) {
                constexpr unsigned per_slot = 32 / size;
                const DivResult d = udivrem(i, uint256{per_slot});
                return Value<T>(*s_, base + d.quot, static_cast<unsigned>(d.rem.w[0]) * size);
            } else {
                return Value<T>(*s_, base + i);
            }
        } else {
            return T(*s_, base + i * uint256{T::kSlots});
        }
    }

    /// Appends `v` (value types): writes the element, then the new length.
    void push(const T& v) noexcept requires StorageValueType<T> {
        const uint256 n = length();
        at(n).set(v);
        s_->store(slot_, n + 1);
    }
    /// Appends a zero element (containers and structs) and returns it, for the caller to fill.
    T push() noexcept requires StorageRefType<T> {
        const uint256 n = length();
        s_->store(slot_, n + 1);
        return at(n);
    }
    /// Removes the last element, zeroing it when it is a value type (structs must be cleared by the caller).
    /// Returns false (and changes nothing) when the array is empty; Solidity would Panic(0x31).
    bool pop() noexcept {
        const uint256 n = length();
        if (!n) return false;
        if constexpr (StorageValueType<T>) at(n - 1).clear();
        s_->store(slot_, n - 1);
        return true;
    }

    /// Where element 0 lives: keccak256(pad32(slot)).
    uint256 data_slot() const noexcept {
        s_->charge_hash(32);
        return keccak_word(slot_);
    }
    const uint256& slot() const noexcept { return slot_; }

  private:
    StorageBackend* s_;
    uint256 slot_;
};

/// Solidity's storage encoding of `bytes` and `string` (the two are laid out alike).
class StorageByteArray {
  public:
    static constexpr uint64_t kSlots = 1;

    StorageByteArray(StorageBackend& s, const uint256& slot) noexcept : s_(&s), slot_(slot) {}

    /// The length in bytes (one SLOAD).
    uint64_t size() const noexcept;
    /// The contents (1 + ceil(len/32) SLOADs for a long value).
    bytes get_bytes() const;
    /// Replaces the contents, zeroing data slots the old value used beyond the new one (as solc does).
    void set_bytes(bytes_view data) noexcept;

    const uint256& slot() const noexcept { return slot_; }

  protected:
    StorageBackend* s_;
    uint256 slot_;
};

/// A storage `bytes`.
class StorageBytes : public StorageByteArray {
  public:
    using StorageByteArray::StorageByteArray;
    bytes get() const { return get_bytes(); }
    void set(bytes_view v) noexcept { set_bytes(v); }
};

/// A storage `string`.
class StorageString : public StorageByteArray {
  public:
    using StorageByteArray::StorageByteArray;
    std::string get() const {
        const bytes b = get_bytes();
        return std::string(reinterpret_cast<const char*>(b.data()), b.size());
    }
    void set(std::string_view v) noexcept { set_bytes(as_bytes(v)); }
};

/// Assigns state variables (or struct members) to slots the way solc does: value types pack lower-order
/// aligned into the current slot while they fit; containers, strings and structs start a fresh slot and the
/// item after them starts another. Use it to write a layout once and to check hand-written slot numbers.
class StorageLayout {
  public:
    struct Position {
        uint256 slot;
        unsigned offset = 0;  ///< bytes from the low-order end
    };

    explicit StorageLayout(const uint256& base = {}) noexcept : base_(base) {}

    /// The position of the next value type of `size` bytes (1..32).
    Position next_value(unsigned size) noexcept {
        if (used_ + size > 32) new_slot();
        const Position p{base_ + uint256{slot_}, used_};
        used_ += size;
        return p;
    }
    template <StorageValueType T>
    Position next() noexcept {
        return next_value(StorageCodec<T>::kSize);
    }
    /// The first slot of an item that takes `slots` whole slots (a mapping, array, string: 1; a struct: its size).
    Position next_slots(uint64_t slots) noexcept {
        if (used_ > 0) new_slot();
        const Position p{base_ + uint256{slot_}, 0};
        slot_ += slots;
        return p;
    }
    template <StorageRefType T>
    Position next() noexcept {
        return next_slots(T::kSlots);
    }
    /// Slots used so far (what a struct laid out with this object takes: its kSlots).
    uint64_t slots_used() const noexcept { return slot_ + (used_ > 0 ? 1 : 0); }

  private:
    void new_slot() noexcept {
        ++slot_;
        used_ = 0;
    }
    uint256 base_;
    uint64_t slot_ = 0;
    unsigned used_ = 0;
};

}  // namespace swarm::vm::native
