#pragma once
/// Functions, events and custom errors of a contract interface: their canonical signatures, 4-byte selectors
/// and event topics (ABI spec, "Function Selector", "Events"), a parser for signatures (canonical
/// "submitReport(int256,int256,uint8)" and human-readable "function transfer(address to, uint256 amount)
/// external returns (bool)"), and call/return encoding by function.
///
/// ContractAbi collects a whole interface; vm/abi/json reads and writes it as solc's JSON ABI.

#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "vm/abi/abi_type.hpp"
#include "vm/abi/abi_value.hpp"
#include "vm/abi/codec.hpp"
#include "vm/abi/error.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"

namespace swarm::vm {

/// The first 4 bytes of keccak256 of a canonical signature.
using Selector = std::array<uint8_t, 4>;

/// keccak256(signature)[0..4). The text is hashed as given: it must already be canonical (no spaces, no
/// names, uint256 not uint); AbiFunction::selector() canonicalises a parsed signature. Never fails.
Selector selector(std::string_view canonical_signature) noexcept;

/// keccak256(signature): topic 0 of a non-anonymous event. Hashed as given, like selector().
Hash event_topic(std::string_view canonical_signature) noexcept;

/// The selector as a big-endian integer (0xa9059cbb for transfer(address,uint256)), for switch dispatch.
constexpr uint32_t selector_word(const Selector& s) noexcept {
    return (uint32_t{s[0]} << 24) | (uint32_t{s[1]} << 16) | (uint32_t{s[2]} << 8) | uint32_t{s[3]};
}

/// The first 4 bytes of call data. Returns bad_selector when there are fewer than 4.
Result<Selector, AbiError> call_selector(bytes_view calldata);

/// Solidity state mutability, as in the JSON ABI.
enum class StateMutability : uint8_t { pure, view, nonpayable, payable };

/// "pure", "view", "nonpayable", "payable".
std::string_view to_string(StateMutability m) noexcept;
/// The inverse of to_string; nullopt for any other text.
std::optional<StateMutability> parse_state_mutability(std::string_view text) noexcept;

/// A function of a contract interface.
struct AbiFunction {
    std::string name;
    std::vector<AbiParam> inputs;
    std::vector<AbiParam> outputs;
    StateMutability state_mutability = StateMutability::nonpayable;

    /// "name(T1,...,Tn)".
    std::string canonical() const;
    /// selector(canonical()).
    Selector selector() const;

    friend bool operator==(const AbiFunction&, const AbiFunction&) = default;
};

/// An event.
struct AbiEvent {
    std::string name;
    std::vector<AbiParam> inputs;  ///< AbiParam::indexed marks topics
    bool anonymous = false;

    std::string canonical() const;
    /// event_topic(canonical()); not emitted when anonymous.
    Hash topic0() const;

    friend bool operator==(const AbiEvent&, const AbiEvent&) = default;
};

/// A custom error (Solidity `error Name(...)`), encoded in revert data like a call.
struct AbiCustomError {
    std::string name;
    std::vector<AbiParam> inputs;

    std::string canonical() const;
    Selector selector() const;

    friend bool operator==(const AbiCustomError&, const AbiCustomError&) = default;
};

/// A constructor.
struct AbiConstructor {
    std::vector<AbiParam> inputs;
    StateMutability state_mutability = StateMutability::nonpayable;

    friend bool operator==(const AbiConstructor&, const AbiConstructor&) = default;
};

/// A whole contract interface, as in solc's JSON ABI.
struct ContractAbi {
    std::optional<AbiConstructor> constructor;
    std::vector<AbiFunction> functions;
    std::vector<AbiEvent> events;
    std::vector<AbiCustomError> errors;
    /// The fallback function's mutability (nonpayable or payable), when the contract has one.
    std::optional<StateMutability> fallback;
    /// True when the contract has a receive() function (always payable).
    bool receive = false;

    /// The function with this selector, or nullptr.
    const AbiFunction* find_function(const Selector& s) const noexcept;
    /// The first function with this name, or nullptr.
    const AbiFunction* find_function(std::string_view name) const noexcept;
    /// The event with this topic 0 (non-anonymous events only), or nullptr.
    const AbiEvent* find_event(const Hash& topic0) const noexcept;

    friend bool operator==(const ContractAbi&, const ContractAbi&) = default;
};

/// Parses a function signature: "name(T1,...)" or human-readable "function name(T1 a, T2 b) external view
/// returns (T3)"; parameter names, data locations (memory, calldata, storage) and visibility words are
/// accepted. Returns bad_signature (or the type's error) otherwise.
Result<AbiFunction, AbiError> parse_function_signature(std::string_view text);

/// Parses an event signature: "Reward(uint256 indexed reportId,address indexed robot,int256 amount)",
/// optionally prefixed by "event" and followed by "anonymous". Returns too_many_indexed past 3 indexed
/// parameters (4 when anonymous), bad_signature otherwise.
Result<AbiEvent, AbiError> parse_event_signature(std::string_view text);

/// Parses an error signature: "Unauthorized(address caller)", optionally prefixed by "error".
Result<AbiCustomError, AbiError> parse_error_signature(std::string_view text);

/// selector ++ abi_encode(f.inputs, args). Errors as abi_encode.
Result<bytes, AbiError> encode_call(const AbiFunction& f, std::span<const AbiValue> args);

/// The arguments of a call to f. Returns bad_selector when the call data does not start with f's selector,
/// otherwise errors as abi_decode.
Result<std::vector<AbiValue>, AbiError> decode_call(const AbiFunction& f, bytes_view calldata,
                                                    const AbiDecodeOptions& options = {});

/// abi_encode(f.outputs, values): the return data of f.
Result<bytes, AbiError> encode_return(const AbiFunction& f, std::span<const AbiValue> values);

/// The values in the return data of f.
Result<std::vector<AbiValue>, AbiError> decode_return(const AbiFunction& f, bytes_view data,
                                                      const AbiDecodeOptions& options = {});

}  // namespace swarm::vm
