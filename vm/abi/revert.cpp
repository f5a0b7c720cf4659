#include "vm/abi/revert.hpp"

#include "vm/abi/abi_type.hpp"

namespace swarm::vm {

namespace {

tl::unexpected<AbiError> err(AbiError e) { return tl::unexpected(e); }

bytes with_selector(const Selector& s, const bytes& body) {
    bytes out(s.begin(), s.end());
    out.append(body);
    return out;
}

/// The payload after `s`, or bad_selector.
Result<bytes_view, AbiError> payload(bytes_view data, const Selector& s) {
    const auto got = call_selector(data);
    if (!got || *got != s) return err(AbiError::bad_selector);
    return data.substr(4);
}

}  // namespace

bytes encode_error_string(std::string_view message) {
    const AbiType types[] = {AbiType::string()};
    const AbiValue values[] = {AbiValue::of_string(message)};
    return with_selector(kErrorStringSelector, *abi_encode(types, values));  // a string always encodes
}

bytes encode_panic(const uint256& code) {
    const AbiType types[] = {AbiType::unsigned_int(256)};
    const AbiValue values[] = {AbiValue::of_uint(code)};
    return with_selector(kPanicSelector, *abi_encode(types, values));
}

Result<std::string, AbiError> decode_error_string(bytes_view data) {
    const auto body = payload(data, kErrorStringSelector);
    if (!body) return err(body.error());
    const AbiType types[] = {AbiType::string()};
    auto v = abi_decode(types, *body);
    if (!v) return err(v.error());
    return *(*v)[0].string();
}

Result<uint256, AbiError> decode_panic(bytes_view data) {
    const auto body = payload(data, kPanicSelector);
    if (!body) return err(body.error());
    const AbiType types[] = {AbiType::unsigned_int(256)};
    auto v = abi_decode(types, *body);
    if (!v) return err(v.error());
    return *(*v)[0].word();
}

Result<bytes, AbiError> encode_custom_error(const AbiCustomError& e, std::span<const AbiValue> args) {
    auto body = abi_encode(std::span<const AbiParam>{e.inputs}, args);
    if (!body) return err(body.error());
    return with_selector(e.selector(), *body);
}

Result<std::vector<AbiValue>, AbiError> decode_custom_error(const AbiCustomError& e, bytes_view data,
                                                            const AbiDecodeOptions& options) {
    const auto body = payload(data, e.selector());
    if (!body) return err(body.error());
    return abi_decode(std::span<const AbiParam>{e.inputs}, *body, options);
}

}  // namespace swarm::vm
