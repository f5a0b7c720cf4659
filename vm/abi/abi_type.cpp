#include "vm/abi/abi_type.hpp"

#include <cassert>
#include <charconv>
#include <optional>

namespace swarm::vm {

namespace {

uint64_t saturating_mul(uint64_t a, uint64_t b) noexcept {
    uint64_t r = 0;
    return __builtin_mul_overflow(a, b, &r) ? UINT64_MAX : r;
}

uint64_t saturating_add(uint64_t a, uint64_t b) noexcept {
    uint64_t r = 0;
    return __builtin_add_overflow(a, b, &r) ? UINT64_MAX : r;
}

}  // namespace

AbiType AbiType::unsigned_int(unsigned bits) {
    assert(bits >= 8 && bits <= 256 && bits % 8 == 0);
    AbiType t;
    t.kind_ = AbiKind::unsigned_int;
    t.size_ = bits;
    return t;
}

AbiType AbiType::signed_int(unsigned bits) {
    AbiType t = unsigned_int(bits);
    t.kind_ = AbiKind::signed_int;
    return t;
}

AbiType AbiType::address() {
    AbiType t;
    t.kind_ = AbiKind::address;
    t.size_ = 0;
    return t;
}

AbiType AbiType::boolean() {
    AbiType t;
    t.kind_ = AbiKind::boolean;
    t.size_ = 0;
    return t;
}

AbiType AbiType::fixed_bytes(unsigned n) {
    assert(n >= 1 && n <= 32);
    AbiType t;
    t.kind_ = AbiKind::fixed_bytes;
    t.size_ = n;
    return t;
}

AbiType AbiType::bytes() {
    AbiType t;
    t.kind_ = AbiKind::bytes;
    t.size_ = 0;
    t.finish();
    return t;
}

AbiType AbiType::string() {
    AbiType t;
    t.kind_ = AbiKind::string;
    t.size_ = 0;
    t.finish();
    return t;
}

AbiType AbiType::array(AbiType element, uint64_t length) {
    assert(length >= 1);
    AbiType t;
    t.kind_ = AbiKind::fixed_array;
    t.size_ = 0;
    t.length_ = length;
    t.children_.push_back(std::move(element));
    t.finish();
    return t;
}

AbiType AbiType::dynamic_array(AbiType element) {
    AbiType t;
    t.kind_ = AbiKind::dynamic_array;
    t.size_ = 0;
    t.children_.push_back(std::move(element));
    t.finish();
    return t;
}

AbiType AbiType::tuple(std::vector<AbiParam> components) {
    AbiType t;
    t.kind_ = AbiKind::tuple;
    t.size_ = 0;
    t.components_ = std::move(components);
    t.finish();
    return t;
}

AbiType AbiType::tuple_of(std::vector<AbiType> components) {
    std::vector<AbiParam> params;
    params.reserve(components.size());
    for (auto& c : components) params.push_back(AbiParam{{}, std::move(c), false, {}});
    return tuple(std::move(params));
}

void AbiType::finish() {
    switch (kind_) {
        case AbiKind::bytes:
        case AbiKind::string:
            dynamic_ = true;
            static_size_ = 32;
            depth_ = 0;
            break;
        case AbiKind::dynamic_array:
            dynamic_ = true;
            static_size_ = 32;
            depth_ = children_.front().depth_ + 1;
            break;
        case AbiKind::fixed_array: {
            const AbiType& e = children_.front();
            dynamic_ = e.dynamic_;
            static_size_ = saturating_mul(e.head_size(), length_);
            depth_ = e.depth_ + 1;
            break;
        }
        case AbiKind::tuple: {
            dynamic_ = false;
            static_size_ = 0;
            depth_ = 1;
            for (const auto& c : components_) {
                dynamic_ = dynamic_ || c.type.dynamic_;
                static_size_ = saturating_add(static_size_, c.type.head_size());
                if (c.type.depth_ + 1 > depth_) depth_ = c.type.depth_ + 1;
            }
            break;
        }
        default:
            dynamic_ = false;
            static_size_ = 32;
            depth_ = 0;
    }
}

std::string AbiType::canonical() const {
    switch (kind_) {
        case AbiKind::unsigned_int:
            return "uint" + std::to_string(size_);
        case AbiKind::signed_int:
            return "int" + std::to_string(size_);
        case AbiKind::address:
            return "address";
        case AbiKind::boolean:
            return "bool";
        case AbiKind::fixed_bytes:
            return "bytes" + std::to_string(size_);
        case AbiKind::bytes:
            return "bytes";
        case AbiKind::string:
            return "string";
        case AbiKind::fixed_array:
            return element().canonical() + "[" + std::to_string(length_) + "]";
        case AbiKind::dynamic_array:
            return element().canonical() + "[]";
        case AbiKind::tuple:
            return canonical_list(components_);
    }
    return {};
}

bool operator==(const AbiType& a, const AbiType& b) noexcept {
    if (a.kind_ != b.kind_ || a.size_ != b.size_ || a.length_ != b.length_) return false;
    if (a.children_.size() != b.children_.size() || a.components_.size() != b.components_.size()) return false;
    for (size_t i = 0; i < a.children_.size(); ++i)
        if (!(a.children_[i] == b.children_[i])) return false;
    for (size_t i = 0; i < a.components_.size(); ++i)
        if (!(a.components_[i].type == b.components_[i].type)) return false;
    return true;
}

std::string canonical_list(const std::vector<AbiParam>& params) {
    std::string s = "(";
    for (size_t i = 0; i < params.size(); ++i) {
        if (i) s += ',';
        s += params[i].type.canonical();
    }
    return s + ")";
}

std::vector<AbiType> types_of(const std::vector<AbiParam>& params) {
    std::vector<AbiType> out;
    out.reserve(params.size());
    for (const auto& p : params) out.push_back(p.type);
    return out;
}

// ---------------------------------------------------------------------------------------------------------
// The type-string parser: recursive descent over
//   type  := base ('[' digits? ']')*
//   base  := ('tuple')? '(' [param (',' param)*] ')' | elementary
//   param := type name?
// with the depth checked on the way down so a hostile "((((...))))" cannot exhaust the stack.

namespace {

class TypeParser {
public:
    explicit TypeParser(std::string_view s) : s_(s) {}

    Result<AbiType, AbiError> parse_whole() {
        auto t = parse_type(0);
        if (!t) return t;
        skip_space();
        if (pos_ != s_.size()) return tl::unexpected(AbiError::bad_type);
        return t;
    }

    Result<AbiType, AbiError> parse_prefix(size_t& consumed) {
        auto t = parse_type(0);
        consumed = pos_;
        return t;
    }

private:
    void skip_space() {
        while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
            ++pos_;
    }

    static bool ident_char(char c) {
        return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '$';
    }

    std::string_view word() {
        const size_t start = pos_;
        while (pos_ < s_.size() && ident_char(s_[pos_])) ++pos_;
        return s_.substr(start, pos_ - start);
    }

    /// A decimal number without sign or leading zeros; nullopt when absent or malformed.
    static std::optional<uint64_t> number(std::string_view digits) {
        if (digits.empty() || digits.size() > 19 || (digits.size() > 1 && digits[0] == '0')) return std::nullopt;
        uint64_t v = 0;
        const auto [p, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), v);
        if (ec != std::errc{} || p != digits.data() + digits.size()) return std::nullopt;
        return v;
    }

    static Result<AbiType, AbiError> elementary(std::string_view w) {
        auto sized = [&](std::string_view prefix) -> std::optional<std::optional<uint64_t>> {
            if (w.substr(0, prefix.size()) != prefix) return std::nullopt;
            const std::string_view rest = w.substr(prefix.size());
            if (rest.empty()) return std::optional<uint64_t>{};
            const auto n = number(rest);
            if (!n) return std::optional<uint64_t>{UINT64_MAX};
            return n;
        };
        if (w == "address") return AbiType::address();
        if (w == "bool") return AbiType::boolean();
        if (w == "string") return AbiType::string();
        if (w == "bytes") return AbiType::bytes();
        if (auto n = sized("bytes")) {
            if (!*n || **n < 1 || **n > 32) return tl::unexpected(AbiError::bad_type);
            return AbiType::fixed_bytes(static_cast<unsigned>(**n));
        }
        const bool is_uint = w.substr(0, 4) == "uint";
        if (auto n = sized(is_uint ? "uint" : "int")) {
            const uint64_t bits = *n ? **n : 256;
            if (bits < 8 || bits > 256 || bits % 8 != 0) return tl::unexpected(AbiError::bad_type);
            return is_uint ? AbiType::unsigned_int(static_cast<unsigned>(bits))
                           : AbiType::signed_int(static_cast<unsigned>(bits));
        }
        return tl::unexpected(AbiError::bad_type);
    }

    Result<AbiType, AbiError> parse_type(unsigned depth) {
        if (depth > kAbiMaxTypeDepth) return tl::unexpected(AbiError::type_too_deep);
        skip_space();
        Result<AbiType, AbiError> base = tl::unexpected(AbiError::bad_type);
        if (pos_ < s_.size() && s_[pos_] == '(') {
            base = parse_tuple(depth);
        } else {
            const std::string_view w = word();
            if (w == "tuple") {
                skip_space();
                if (pos_ >= s_.size() || s_[pos_] != '(') return tl::unexpected(AbiError::bad_type);
                base = parse_tuple(depth);
            } else {
                base = elementary(w);
            }
        }
        if (!base) return base;
        AbiType t = std::move(*base);
        unsigned levels = 0;
        for (;;) {
            skip_space();
            if (pos_ >= s_.size() || s_[pos_] != '[') break;
            ++pos_;
            skip_space();
            const size_t start = pos_;
            while (pos_ < s_.size() && s_[pos_] >= '0' && s_[pos_] <= '9') ++pos_;
            const std::string_view digits = s_.substr(start, pos_ - start);
            skip_space();
            if (pos_ >= s_.size() || s_[pos_] != ']') return tl::unexpected(AbiError::bad_type);
            ++pos_;
            if (depth + ++levels > kAbiMaxTypeDepth) return tl::unexpected(AbiError::type_too_deep);
            if (digits.empty()) {
                t = AbiType::dynamic_array(std::move(t));
            } else {
                const auto n = number(digits);
                if (!n || *n == 0) return tl::unexpected(AbiError::bad_type);
                if (*n > kAbiMaxStaticSize) return tl::unexpected(AbiError::type_too_large);
                t = AbiType::array(std::move(t), *n);
            }
            if (t.head_size() > kAbiMaxStaticSize) return tl::unexpected(AbiError::type_too_large);
        }
        return t;
    }

    Result<AbiType, AbiError> parse_tuple(unsigned depth) {
        ++pos_;  // '('
        std::vector<AbiParam> components;
        skip_space();
        if (pos_ < s_.size() && s_[pos_] == ')') return tl::unexpected(AbiError::bad_type);  // () is not a type
        for (;;) {
            auto t = parse_type(depth + 1);
            if (!t) return tl::unexpected(t.error());
            AbiParam p;
            p.type = std::move(*t);
            skip_space();
            const std::string_view name = word();
            if (!name.empty()) {
                if (name[0] >= '0' && name[0] <= '9') return tl::unexpected(AbiError::bad_type);
                p.name = std::string(name);
            }
            components.push_back(std::move(p));
            skip_space();
            if (pos_ < s_.size() && s_[pos_] == ',') {
                ++pos_;
                continue;
            }
            if (pos_ < s_.size() && s_[pos_] == ')') {
                ++pos_;
                break;
            }
            return tl::unexpected(AbiError::bad_type);
        }
        AbiType t = AbiType::tuple(std::move(components));
        if (t.head_size() > kAbiMaxStaticSize) return tl::unexpected(AbiError::type_too_large);
        return t;
    }

    std::string_view s_;
    size_t pos_ = 0;
};

}  // namespace

Result<AbiType, AbiError> parse_abi_type(std::string_view text) { return TypeParser(text).parse_whole(); }

Result<AbiType, AbiError> parse_abi_type_prefix(std::string_view text, size_t& consumed) {
    return TypeParser(text).parse_prefix(consumed);
}

std::string_view to_string(AbiError e) noexcept {
    switch (e) {
        case AbiError::bad_type:
            return "not a supported ABI type";
        case AbiError::type_too_deep:
            return "ABI type nested too deeply";
        case AbiError::type_too_large:
            return "ABI type too large";
        case AbiError::bad_signature:
            return "malformed ABI signature";
        case AbiError::value_mismatch:
            return "value does not match its ABI type";
        case AbiError::value_out_of_range:
            return "value out of range for its ABI type";
        case AbiError::wrong_length:
            return "value has the wrong length for its ABI type";
        case AbiError::too_many_values:
            return "number of values differs from number of types";
        case AbiError::truncated:
            return "ABI data truncated";
        case AbiError::bad_offset:
            return "ABI offset out of bounds or misaligned";
        case AbiError::length_too_large:
            return "ABI length exceeds the data";
        case AbiError::dirty_bits:
            return "ABI word not in canonical form (dirty high bits or padding)";
        case AbiError::non_canonical:
            return "ABI data is not the canonical encoding";
        case AbiError::too_large:
            return "ABI data would decode to too much memory";
        case AbiError::bad_selector:
            return "missing or unexpected 4-byte selector";
        case AbiError::too_many_indexed:
            return "too many indexed event parameters";
        case AbiError::bad_topics:
            return "log topics do not match the event";
    }
    return "ABI error";
}

}  // namespace swarm::vm
