#pragma once
/// Typed events and custom errors declared from Solidity text:
///   inline const Event<Address, Address, uint256> kTransfer{
///       "event Transfer(address indexed from, address indexed to, uint256 value)"};
///   ctx.emit(kTransfer, from, to, amount);
/// topic0 is keccak256 of the canonical signature (unless anonymous), indexed arguments become topics
/// (value types as their 32-byte word, everything else as keccak256 of its in-place encoding), the rest is
/// ABI-encoded as the log's data — exactly what solc emits. The text is parsed by vm/abi.

#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "vm/abi/signature.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/crypto/keccak.hpp"
#include "vm/native/abi_types.hpp"

namespace swarm::vm::native {

/// True for ABI value types (one word, encoded in place): what an indexed topic holds unhashed.
template <class T>
inline constexpr bool kIsAbiValueType =
    std::is_same_v<T, uint256> || std::is_same_v<T, Int256> || std::is_same_v<T, bool> || std::is_same_v<T, Address> ||
    std::is_same_v<T, Hash> || std::is_integral_v<T>;
template <size_t N>
inline constexpr bool kIsAbiValueType<FixedBytes<N>> = true;

/// The topic of one indexed event argument (Solidity ABI spec, "Events").
template <class T>
Hash indexed_topic(const T& v) {
    bytes enc;
    if constexpr (kIsAbiValueType<T>) {
        AbiTraits<T>::encode(enc, v);
        return Hash::from_view(enc);
    } else if constexpr (std::is_same_v<T, std::string>) {
        return keccak256(as_bytes(v));
    } else if constexpr (std::is_same_v<T, bytes>) {
        return keccak256(v);
    } else {
        AbiTraits<T>::encode_in_place(enc, v);
        return keccak256(enc);
    }
}

/// One member of a tuple being encoded at run time: its own encoding and whether it goes in the tail.
struct AbiPiece {
    bool dynamic = false;
    bytes encoding;
};

/// The tuple encoding of `pieces` (heads in order, then the tails of the dynamic ones).
bytes abi_encode_pieces(const std::vector<AbiPiece>& pieces);

/// True when `params` have exactly the canonical types `cpp_types`.
bool same_types(const std::vector<AbiParam>& params, const std::vector<std::string>& cpp_types);

/// The untyped part of an Event: the parsed declaration, checked against the C++ argument types.
class EventDeclaration {
  public:
    /// True when the text parsed and its parameter types are exactly the C++ types.
    bool valid() const noexcept { return error_.empty(); }
    /// Why the declaration is invalid (empty when valid).
    const std::string& error() const noexcept { return error_; }
    const AbiEvent& abi() const noexcept { return abi_; }

  protected:
    EventDeclaration(std::string_view text, const std::vector<std::string>& cpp_types);
    AbiEvent abi_;
    std::string error_;
};

/// An event with C++ argument types A... Immutable after construction; thread-safe to share.
template <class... A>
class Event : public EventDeclaration {
  public:
    explicit Event(std::string_view text) : EventDeclaration(text, abi_type_names<A...>()), topic0_(abi_.topic0()) {}

    /// keccak256 of the canonical signature (not emitted when the event is anonymous).
    const Hash& topic0() const noexcept { return topic0_; }

    /// Fills `topics` and `data` as a LOG would carry them.
    void encode(std::vector<Hash>& topics, bytes& data, const A&... args) const {
        topics.clear();
        if (!abi_.anonymous) topics.push_back(topic0_);
        std::vector<AbiPiece> pieces;
        size_t i = 0;
        auto one = [&](const auto& v) {
            using T = std::decay_t<decltype(v)>;
            const bool indexed = i < abi_.inputs.size() && abi_.inputs[i].indexed;
            ++i;
            if (indexed) {
                topics.push_back(indexed_topic(v));
            } else {
                AbiPiece p;
                p.dynamic = AbiTraits<T>::kDynamic;
                AbiTraits<T>::encode(p.encoding, v);
                pieces.push_back(std::move(p));
            }
        };
        (one(args), ...);
        (void)one;
        data = abi_encode_pieces(pieces);
    }

  private:
    Hash topic0_;
};

/// The untyped part of an ErrorDef.
class ErrorDeclaration {
  public:
    bool valid() const noexcept { return error_.empty(); }
    const std::string& error() const noexcept { return error_; }
    const AbiCustomError& abi() const noexcept { return abi_; }

  protected:
    ErrorDeclaration(std::string_view text, const std::vector<std::string>& cpp_types);
    AbiCustomError abi_;
    std::string error_;
};

/// A custom error (Solidity `error Name(...)`), raised with CallContext::revert_error.
template <class... A>
class ErrorDef : public ErrorDeclaration {
  public:
    explicit ErrorDef(std::string_view text) : ErrorDeclaration(text, abi_type_names<A...>()) {}

    /// selector ‖ abi_encode(args...): the revert data solc produces for `revert Name(args)`.
    bytes encode(const A&... args) const {
        const Selector sel = abi_.selector();
        bytes out(sel.begin(), sel.end());
        abi_encode_into(out, args...);
        return out;
    }
};

}  // namespace swarm::vm::native
