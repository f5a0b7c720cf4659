#include "chain/natives/params.hpp"

#include <charconv>
#include <limits>

namespace swarm::chain::natives {

using nlohmann::json;

Result<json> parse_params_object(std::string_view text, const std::string& where) {
    json doc = json::parse(text.begin(), text.end(), nullptr, /*allow_exceptions=*/false);
    if (doc.is_discarded()) return fail_msg(where + ": not valid JSON");
    if (!doc.is_object()) return fail_msg(where + ": expected an object");
    return doc;
}

Result<uint256> parse_uint256_value(const json& v, const std::string& what) {
    if (v.is_number_unsigned()) return uint256{v.get<uint64_t>()};
    if (v.is_number_integer()) {
        const int64_t i = v.get<int64_t>();
        if (i < 0) return fail_msg(what + ": must not be negative (got " + std::to_string(i) + ")");
        return uint256{static_cast<uint64_t>(i)};
    }
    if (v.is_string()) {
        const auto& s = v.get_ref<const std::string&>();
        auto r = parse_uint256(s);
        if (!r) return fail_msg(what + ": not an unsigned integer: \"" + s + "\"");
        return *r;
    }
    if (v.is_number_float()) return fail_msg(what + ": expected an integer, got a fractional number");
    return fail_msg(what + ": expected an integer (number, decimal or 0x-hex string), got " +
                    std::string(v.type_name()));
}

ParamsReader::ParamsReader(const json& object, std::string where) : object_(object), where_(std::move(where)) {}

std::string ParamsReader::path(std::string_view key) const {
    return where_ + "." + std::string(key);
}

const json* ParamsReader::find(std::string_view key) {
    known_.emplace(key);
    if (!object_.is_object()) return nullptr;
    const auto it = object_.find(std::string(key));
    return it == object_.end() ? nullptr : &*it;
}

void ParamsReader::error(std::string_view key, const std::string& message) {
    if (!error_) error_ = Error{path(key) + ": " + message};
}

bool ParamsReader::string(std::string_view key, std::string& out) {
    const json* v = find(key);
    if (v == nullptr) return false;
    if (!v->is_string()) {
        error(key, "expected a string, got " + std::string(v->type_name()));
        return false;
    }
    out = v->get<std::string>();
    return true;
}

bool ParamsReader::uint256_field(std::string_view key, uint256& out) {
    const json* v = find(key);
    if (v == nullptr) return false;
    auto r = parse_uint256_value(*v, path(key));
    if (!r) {
        if (!error_) error_ = r.error();
        return false;
    }
    out = *r;
    return true;
}

bool ParamsReader::uint64_range(std::string_view key, uint64_t& out, uint64_t min, uint64_t max) {
    uint256 v;
    const json* raw = object_.is_object() && object_.contains(std::string(key)) ? &object_[std::string(key)] : nullptr;
    if (!uint256_field(key, v)) return false;
    const std::string shown = raw != nullptr ? raw->dump() : to_string(v);
    if (!v.fits64() || v.low64() < min || v.low64() > max) {
        error(key, "must be in " + std::to_string(min) + ".." + std::to_string(max) + " (got " + shown + ")");
        return false;
    }
    out = v.low64();
    return true;
}

bool ParamsReader::int64_range(std::string_view key, int64_t& out, int64_t min, int64_t max) {
    const json* v = find(key);
    if (v == nullptr) return false;
    int64_t value = 0;
    bool parsed = false;
    if (v->is_number_unsigned()) {
        const uint64_t u = v->get<uint64_t>();
        if (u <= static_cast<uint64_t>(std::numeric_limits<int64_t>::max())) {
            value = static_cast<int64_t>(u);
            parsed = true;
        }
    } else if (v->is_number_integer()) {
        value = v->get<int64_t>();
        parsed = true;
    } else if (v->is_string()) {
        const auto& s = v->get_ref<const std::string&>();
        const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
        parsed = ec == std::errc{} && end == s.data() + s.size() && !s.empty();
        if (!parsed) {
            error(key, "not a signed decimal integer: \"" + s + "\"");
            return false;
        }
    } else {
        error(key, "expected an integer, got " + std::string(v->is_number_float() ? "a fractional number"
                                                                                   : v->type_name()));
        return false;
    }
    if (!parsed || value < min || value > max) {
        error(key, "must be in " + std::to_string(min) + ".." + std::to_string(max) + " (got " + v->dump() + ")");
        return false;
    }
    out = value;
    return true;
}

bool ParamsReader::boolean(std::string_view key, bool& out) {
    const json* v = find(key);
    if (v == nullptr) return false;
    if (!v->is_boolean()) {
        error(key, "expected true or false, got " + std::string(v->type_name()));
        return false;
    }
    out = v->get<bool>();
    return true;
}

bool ParamsReader::address(std::string_view key, Address& out) {
    const json* v = find(key);
    if (v == nullptr) return false;
    if (!v->is_string()) {
        error(key, "expected an address string (0x + 40 hex digits), got " + std::string(v->type_name()));
        return false;
    }
    auto a = Address::from_hex(v->get_ref<const std::string&>());
    if (!a) {
        error(key, "not an address (0x + 40 hex digits): \"" + v->get<std::string>() + "\"");
        return false;
    }
    out = *a;
    return true;
}

const json* ParamsReader::object(std::string_view key) {
    const json* v = find(key);
    if (v == nullptr) return nullptr;
    if (!v->is_object()) {
        error(key, "expected an object, got " + std::string(v->type_name()));
        return nullptr;
    }
    return v;
}

const json* ParamsReader::array(std::string_view key) {
    const json* v = find(key);
    if (v == nullptr) return nullptr;
    if (!v->is_array()) {
        error(key, "expected an array, got " + std::string(v->type_name()));
        return nullptr;
    }
    return v;
}

Result<void> ParamsReader::finish() const {
    if (error_) return fail(*error_);
    if (!object_.is_object()) return fail_msg(where_ + ": expected an object");
    for (const auto& [key, value] : object_.items()) {
        if (known_.contains(key)) continue;
        std::string known;
        for (const auto& k : known_) known += (known.empty() ? "" : ", ") + k;
        return fail_msg(path(key) + ": unknown field (known fields here: " + (known.empty() ? "none" : known) + ")");
    }
    return {};
}

}  // namespace swarm::chain::natives
