#pragma once
/// AbiType: a Solidity ABI type (https://docs.soliditylang.org/en/latest/abi-spec.html, "Types"), parsed from
/// a type string ("uint256", "int24", "bytes32", "address[]", "(uint256,string)[3]") or built with the
/// factories, and AbiParam: a named, possibly indexed, parameter of a function, event or error.
///
/// Supported: uintN and intN (N = 8..256 in steps of 8; "uint"/"int" mean 256), address, bool, bytesN
/// (N = 1..32), bytes, string, T[k], T[] and tuples. Not supported: fixedMxN/ufixedMxN and function (no
/// contract of this project uses them); parsing them gives AbiError::bad_type.
///
/// Limits that keep a hostile type or input cheap: nesting at most kAbiMaxTypeDepth levels, a static size of
/// at most kAbiMaxStaticSize bytes, no zero-length fixed arrays and no empty tuples below the top level
/// (Solidity has neither), so every element of an array occupies at least 32 bytes of encoding.

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "vm/abi/error.hpp"
#include "vm/base/result.hpp"

namespace swarm::vm {

/// Deepest nesting of arrays and tuples accepted by the parser, the encoder and the decoder.
inline constexpr unsigned kAbiMaxTypeDepth = 32;
/// Largest static (head) size of a type, in bytes: far above any real calldata, small enough that sizes never
/// overflow.
inline constexpr uint64_t kAbiMaxStaticSize = uint64_t{1} << 32;

enum class AbiKind : uint8_t {
    unsigned_int,   ///< uintN
    signed_int,     ///< intN
    address,        ///< address (20 bytes, right-aligned)
    boolean,        ///< bool
    fixed_bytes,    ///< bytesN (left-aligned)
    bytes,          ///< bytes (dynamic)
    string,         ///< string (dynamic, UTF-8 by convention; not validated)
    fixed_array,    ///< T[k]
    dynamic_array,  ///< T[]
    tuple,          ///< (T1,...,Tn)
};

struct AbiParam;

/// An immutable ABI type. Copyable value type; thread-safe for concurrent reads.
class AbiType {
public:
    /// uint256.
    AbiType() = default;

    /// uintN / intN. Precondition: bits in 8..256 and a multiple of 8 (the encoder and decoder reject
    /// anything else with bad_type).
    static AbiType unsigned_int(unsigned bits = 256);
    static AbiType signed_int(unsigned bits = 256);
    /// address.
    static AbiType address();
    /// bool.
    static AbiType boolean();
    /// bytesN. Precondition: 1 <= n <= 32.
    static AbiType fixed_bytes(unsigned n);
    /// bytes (dynamic).
    static AbiType bytes();
    /// string (dynamic).
    static AbiType string();
    /// element[length]. Precondition: length >= 1.
    static AbiType array(AbiType element, uint64_t length);
    /// element[].
    static AbiType dynamic_array(AbiType element);
    /// A tuple of the given components (their names, indexed flags and internal types are kept for JSON).
    static AbiType tuple(std::vector<AbiParam> components);
    /// A tuple of unnamed components.
    static AbiType tuple_of(std::vector<AbiType> components);

    /// What kind of type this is.
    AbiKind kind() const noexcept { return kind_; }
    /// N of uintN/intN, N of bytesN; 0 for other kinds.
    unsigned size() const noexcept { return size_; }
    /// k of T[k]; 0 for other kinds.
    uint64_t length() const noexcept { return length_; }
    /// The element type of an array. Precondition: kind() is fixed_array or dynamic_array.
    const AbiType& element() const noexcept { return children_.front(); }
    /// The components of a tuple (empty for other kinds).
    const std::vector<AbiParam>& components() const noexcept { return components_; }

    /// True for bytes, string, T[], and arrays or tuples that contain one of them (ABI spec, "dynamic").
    bool is_dynamic() const noexcept { return dynamic_; }
    /// Bytes the type occupies in the head of an enclosing tuple: 32 for dynamic types, else its full static
    /// size (saturated above kAbiMaxStaticSize).
    uint64_t head_size() const noexcept { return dynamic_ ? 32 : static_size_; }
    /// Nesting depth: 0 for elementary types.
    unsigned depth() const noexcept { return depth_; }

    /// The canonical type string used in signatures: "uint256", "(uint256,string)[3]".
    std::string canonical() const;

    /// Structural equality (component names, indexed flags and internal types are ignored).
    friend bool operator==(const AbiType& a, const AbiType& b) noexcept;

private:
    void finish();

    AbiKind kind_ = AbiKind::unsigned_int;
    unsigned size_ = 256;
    uint64_t length_ = 0;
    std::vector<AbiType> children_;      // the element of an array
    std::vector<AbiParam> components_;   // the fields of a tuple
    bool dynamic_ = false;
    uint64_t static_size_ = 32;
    unsigned depth_ = 0;
};

/// A parameter: a type with the names and flags that the JSON ABI and human-readable signatures carry.
struct AbiParam {
    std::string name;           ///< may be empty
    AbiType type;
    bool indexed = false;       ///< event parameters only
    std::string internal_type;  ///< solc's "internalType" ("struct T.P[]", "contract IERC20"); may be empty

    friend bool operator==(const AbiParam&, const AbiParam&) = default;
};

/// Parses a type string: an elementary type, a tuple "(T1,T2)" (also written "tuple(T1,T2)", and with
/// optional component names "(uint256 a,string b)"), followed by any number of "[k]" or "[]". Whitespace
/// around tokens is allowed. Returns bad_type for anything else (including a bare "tuple", which needs its
/// components from a JSON ABI), type_too_deep or type_too_large past the limits.
Result<AbiType, AbiError> parse_abi_type(std::string_view text);

/// Parses the longest type at the start of `text` (after leading whitespace) and sets `consumed` to the
/// number of characters it used; what follows (a parameter name, "indexed") is left to the caller. Errors as
/// parse_abi_type.
Result<AbiType, AbiError> parse_abi_type_prefix(std::string_view text, size_t& consumed);

/// "(T1,...,Tn)" for a parameter list: the argument part of a canonical signature.
std::string canonical_list(const std::vector<AbiParam>& params);

/// The types of a parameter list.
std::vector<AbiType> types_of(const std::vector<AbiParam>& params);

}  // namespace swarm::vm
