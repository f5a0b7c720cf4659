#include "vm/native/registry.hpp"

namespace swarm::vm::native {

bool valid_kind(std::string_view kind) noexcept {
    if (kind.empty() || kind.size() > kMaxKindLength) return false;
    for (char c : kind)
        if (c < 0x21 || c > 0x7e) return false;
    return true;
}

bytes native_code(std::string_view kind) {
    bytes code{kNativeMarker0, kNativeMarker1};
    code.append(as_bytes(kind));
    return code;
}

std::optional<std::string_view> native_kind(bytes_view code) noexcept {
    if (code.size() < 3 || code[0] != kNativeMarker0 || code[1] != kNativeMarker1) return std::nullopt;
    const std::string_view kind(reinterpret_cast<const char*>(code.data() + 2), code.size() - 2);
    if (!valid_kind(kind)) return std::nullopt;
    return kind;
}

const char* to_string(RegistryError e) noexcept {
    switch (e) {
        case RegistryError::null_contract:
            return "no contract given";
        case RegistryError::invalid_kind:
            return "invalid native contract kind name";
        case RegistryError::duplicate_kind:
            return "a native contract of this kind is already registered";
        case RegistryError::invalid_definition:
            return "the native contract's definition is invalid";
    }
    return "unknown registry error";
}

Result<const NativeContract*, RegistryError> NativeRegistry::add(std::unique_ptr<NativeContract> contract) {
    if (!contract) return fail(RegistryError::null_contract);
    if (!valid_kind(contract->kind())) return fail(RegistryError::invalid_kind);
    if (!contract->definition_error().empty()) return fail(RegistryError::invalid_definition);
    if (contracts_.contains(contract->kind())) return fail(RegistryError::duplicate_kind);
    const NativeContract* p = contract.get();
    contracts_.emplace(contract->kind(), std::move(contract));
    return p;
}

const NativeContract* NativeRegistry::find(std::string_view kind) const noexcept {
    const auto it = contracts_.find(kind);
    return it == contracts_.end() ? nullptr : it->second.get();
}

const NativeContract* NativeRegistry::find_by_code(bytes_view code) const noexcept {
    const auto kind = native_kind(code);
    return kind ? find(*kind) : nullptr;
}

std::vector<std::string> NativeRegistry::kinds() const {
    std::vector<std::string> out;
    for (const auto& [k, _] : contracts_) out.push_back(k);
    return out;
}

NativeRegistry& default_registry() noexcept {
    static NativeRegistry registry;
    return registry;
}

}  // namespace swarm::vm::native
