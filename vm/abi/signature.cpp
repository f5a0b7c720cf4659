#include "vm/abi/signature.hpp"

#include <cstring>

#include "vm/crypto/keccak.hpp"

namespace swarm::vm {

namespace {

tl::unexpected<AbiError> err(AbiError e) { return tl::unexpected(e); }

bool ident_start(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_' || c == '$'; }
bool ident_char(char c) { return ident_start(c) || (c >= '0' && c <= '9'); }

/// Words that may follow a parameter type in human-readable signatures and carry no ABI meaning.
bool is_location_word(std::string_view w) {
    return w == "memory" || w == "calldata" || w == "storage" || w == "payable";
}

/// Words that may follow a function's parameter list.
bool is_function_modifier(std::string_view w) {
    return w == "external" || w == "public" || w == "internal" || w == "private" || w == "virtual" ||
           w == "override" || w == "constant";
}

class SignatureParser {
public:
    explicit SignatureParser(std::string_view s) : s_(s) {}

    void skip_space() {
        while (pos_ < s_.size() && (s_[pos_] == ' ' || s_[pos_] == '\t' || s_[pos_] == '\n' || s_[pos_] == '\r'))
            ++pos_;
    }

    bool at_end() {
        skip_space();
        return pos_ == s_.size();
    }

    bool eat(char c) {
        skip_space();
        if (pos_ < s_.size() && s_[pos_] == c) {
            ++pos_;
            return true;
        }
        return false;
    }

    /// An identifier, or empty when none starts here.
    std::string_view word() {
        skip_space();
        if (pos_ >= s_.size() || !ident_start(s_[pos_])) return {};
        const size_t start = pos_;
        while (pos_ < s_.size() && ident_char(s_[pos_])) ++pos_;
        return s_.substr(start, pos_ - start);
    }

    /// The next identifier without consuming it.
    std::string_view peek_word() {
        const size_t saved = pos_;
        const std::string_view w = word();
        pos_ = saved;
        return w;
    }

    /// The name before '(' (after an optional keyword such as "function").
    Result<std::string, AbiError> name(std::string_view keyword) {
        std::string_view w = word();
        if (w == keyword) w = word();
        if (w.empty()) return err(AbiError::bad_signature);
        return std::string(w);
    }

    /// '(' [param (',' param)*] ')'.
    Result<std::vector<AbiParam>, AbiError> params(bool allow_indexed) {
        std::vector<AbiParam> out;
        if (!eat('(')) return err(AbiError::bad_signature);
        if (eat(')')) return out;
        for (;;) {
            size_t consumed = 0;
            auto t = parse_abi_type_prefix(s_.substr(pos_), consumed);
            if (!t) return err(t.error() == AbiError::bad_type ? AbiError::bad_signature : t.error());
            pos_ += consumed;
            AbiParam p;
            p.type = std::move(*t);
            for (std::string_view w = word(); !w.empty(); w = word()) {
                if (is_location_word(w)) continue;
                if (w == "indexed") {
                    if (!allow_indexed || p.indexed || !p.name.empty()) return err(AbiError::bad_signature);
                    p.indexed = true;
                    continue;
                }
                if (!p.name.empty()) return err(AbiError::bad_signature);
                p.name = std::string(w);
            }
            out.push_back(std::move(p));
            if (eat(',')) continue;
            if (eat(')')) break;
            return err(AbiError::bad_signature);
        }
        return out;
    }

private:
    std::string_view s_;
    size_t pos_ = 0;
};

Selector first4(const Hash& h) {
    Selector s;
    std::memcpy(s.data(), h.data(), 4);
    return s;
}

}  // namespace

Selector selector(std::string_view canonical_signature) noexcept {
    return first4(keccak256(as_bytes(canonical_signature)));
}

Hash event_topic(std::string_view canonical_signature) noexcept { return keccak256(as_bytes(canonical_signature)); }

Result<Selector, AbiError> call_selector(bytes_view calldata) {
    if (calldata.size() < 4) return err(AbiError::bad_selector);
    Selector s;
    std::memcpy(s.data(), calldata.data(), 4);
    return s;
}

std::string_view to_string(StateMutability m) noexcept {
    switch (m) {
        case StateMutability::pure:
            return "pure";
        case StateMutability::view:
            return "view";
        case StateMutability::nonpayable:
            return "nonpayable";
        case StateMutability::payable:
            return "payable";
    }
    return "nonpayable";
}

std::optional<StateMutability> parse_state_mutability(std::string_view text) noexcept {
    if (text == "pure") return StateMutability::pure;
    if (text == "view") return StateMutability::view;
    if (text == "nonpayable") return StateMutability::nonpayable;
    if (text == "payable") return StateMutability::payable;
    return std::nullopt;
}

std::string AbiFunction::canonical() const { return name + canonical_list(inputs); }
Selector AbiFunction::selector() const { return vm::selector(canonical()); }
std::string AbiEvent::canonical() const { return name + canonical_list(inputs); }
Hash AbiEvent::topic0() const { return event_topic(canonical()); }
std::string AbiCustomError::canonical() const { return name + canonical_list(inputs); }
Selector AbiCustomError::selector() const { return vm::selector(canonical()); }

const AbiFunction* ContractAbi::find_function(const Selector& s) const noexcept {
    for (const auto& f : functions)
        if (f.selector() == s) return &f;
    return nullptr;
}

const AbiFunction* ContractAbi::find_function(std::string_view name) const noexcept {
    for (const auto& f : functions)
        if (f.name == name) return &f;
    return nullptr;
}

const AbiEvent* ContractAbi::find_event(const Hash& topic0) const noexcept {
    for (const auto& e : events)
        if (!e.anonymous && e.topic0() == topic0) return &e;
    return nullptr;
}

Result<AbiFunction, AbiError> parse_function_signature(std::string_view text) {
    SignatureParser p(text);
    AbiFunction f;
    auto name = p.name("function");
    if (!name) return err(name.error());
    f.name = std::move(*name);
    auto inputs = p.params(false);
    if (!inputs) return err(inputs.error());
    f.inputs = std::move(*inputs);
    bool mutability_seen = false;
    for (std::string_view w = p.word(); !w.empty(); w = p.word()) {
        if (is_function_modifier(w)) continue;
        if (const auto m = parse_state_mutability(w)) {
            if (mutability_seen) return err(AbiError::bad_signature);
            mutability_seen = true;
            f.state_mutability = *m;
            continue;
        }
        if (w == "returns") {
            auto outputs = p.params(false);
            if (!outputs) return err(outputs.error());
            f.outputs = std::move(*outputs);
            if (!p.at_end()) return err(AbiError::bad_signature);
            return f;
        }
        return err(AbiError::bad_signature);
    }
    if (!p.at_end()) return err(AbiError::bad_signature);
    return f;
}

Result<AbiEvent, AbiError> parse_event_signature(std::string_view text) {
    SignatureParser p(text);
    AbiEvent e;
    auto name = p.name("event");
    if (!name) return err(name.error());
    e.name = std::move(*name);
    auto inputs = p.params(true);
    if (!inputs) return err(inputs.error());
    e.inputs = std::move(*inputs);
    if (p.peek_word() == "anonymous") {
        p.word();
        e.anonymous = true;
    }
    if (!p.at_end()) return err(AbiError::bad_signature);
    size_t indexed = 0;
    for (const auto& in : e.inputs) indexed += in.indexed ? 1 : 0;
    if (indexed > (e.anonymous ? 4u : 3u)) return err(AbiError::too_many_indexed);
    return e;
}

Result<AbiCustomError, AbiError> parse_error_signature(std::string_view text) {
    SignatureParser p(text);
    AbiCustomError e;
    auto name = p.name("error");
    if (!name) return err(name.error());
    e.name = std::move(*name);
    auto inputs = p.params(false);
    if (!inputs) return err(inputs.error());
    e.inputs = std::move(*inputs);
    if (!p.at_end()) return err(AbiError::bad_signature);
    return e;
}

Result<bytes, AbiError> encode_call(const AbiFunction& f, std::span<const AbiValue> args) {
    auto body = abi_encode(std::span<const AbiParam>{f.inputs}, args);
    if (!body) return err(body.error());
    const Selector s = f.selector();
    bytes out(s.begin(), s.end());
    out.append(*body);
    return out;
}

Result<std::vector<AbiValue>, AbiError> decode_call(const AbiFunction& f, bytes_view calldata,
                                                    const AbiDecodeOptions& options) {
    const auto s = call_selector(calldata);
    if (!s || *s != f.selector()) return err(AbiError::bad_selector);
    return abi_decode(std::span<const AbiParam>{f.inputs}, calldata.substr(4), options);
}

Result<bytes, AbiError> encode_return(const AbiFunction& f, std::span<const AbiValue> values) {
    return abi_encode(std::span<const AbiParam>{f.outputs}, values);
}

Result<std::vector<AbiValue>, AbiError> decode_return(const AbiFunction& f, bytes_view data,
                                                      const AbiDecodeOptions& options) {
    return abi_decode(std::span<const AbiParam>{f.outputs}, data, options);
}

}  // namespace swarm::vm
