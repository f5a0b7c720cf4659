#include "vm/evm/analysis.hpp"

#include <cstring>

#include "vm/evm/instruction_traits.hpp"

namespace swarm::vm {

AnalyzedCode::AnalyzedCode() noexcept : padded_(new uint8_t[kPadding]()), size_(0) {}

AnalyzedCode analyze(bytes_view code) {
    AnalyzedCode a;
    a.size_ = code.size();
    a.padded_.reset(new uint8_t[code.size() + AnalyzedCode::kPadding]);
    if (!code.empty()) std::memcpy(a.padded_.get(), code.data(), code.size());
    std::memset(a.padded_.get() + code.size(), 0, AnalyzedCode::kPadding);
    a.jumpdests_.assign((code.size() + 63) / 64, 0);
    for (size_t i = 0; i < code.size(); ++i) {
        const uint8_t op = code[i];
        if (op == OP_JUMPDEST) {
            a.jumpdests_[i / 64] |= uint64_t{1} << (i % 64);
        } else if (op >= OP_PUSH1 && op <= OP_PUSH32) {
            i += static_cast<size_t>(op - OP_PUSH1 + 1);
        }
    }
    return a;
}

}  // namespace swarm::vm
