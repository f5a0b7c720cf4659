#include "vm/native/event.hpp"

namespace swarm::vm::native {

bytes abi_encode_pieces(const std::vector<AbiPiece>& pieces) {
    size_t head_size = 0;
    for (const auto& p : pieces) head_size += p.dynamic ? 32 : p.encoding.size();
    bytes out;
    bytes tail;
    for (const auto& p : pieces) {
        if (p.dynamic) {
            abi_detail::put_word(out, uint256{head_size + tail.size()});
            tail += p.encoding;
        } else {
            out += p.encoding;
        }
    }
    out += tail;
    return out;
}

bool same_types(const std::vector<AbiParam>& params, const std::vector<std::string>& cpp_types) {
    if (params.size() != cpp_types.size()) return false;
    for (size_t i = 0; i < params.size(); ++i)
        if (params[i].type.canonical() != cpp_types[i]) return false;
    return true;
}

EventDeclaration::EventDeclaration(std::string_view text, const std::vector<std::string>& cpp_types) {
    auto parsed = parse_event_signature(text);
    if (!parsed) {
        error_ = std::string(text) + ": " + std::string(to_string(parsed.error()));
        return;
    }
    abi_ = std::move(*parsed);
    if (!same_types(abi_.inputs, cpp_types)) error_ = std::string(text) + ": parameter types differ from the C++ types";
}

ErrorDeclaration::ErrorDeclaration(std::string_view text, const std::vector<std::string>& cpp_types) {
    auto parsed = parse_error_signature(text);
    if (!parsed) {
        error_ = std::string(text) + ": " + std::string(to_string(parsed.error()));
        return;
    }
    abi_ = std::move(*parsed);
    if (!same_types(abi_.inputs, cpp_types)) error_ = std::string(text) + ": parameter types differ from the C++ types";
}

}  // namespace swarm::vm::native
