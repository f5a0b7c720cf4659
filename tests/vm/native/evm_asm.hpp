#pragma once
/// A tiny EVM assembler for hand-written test and benchmark bytecode: opcodes, minimal PUSHes and labels.

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::vm::native::testing {

namespace op {
inline constexpr uint8_t kStop = 0x00, kAdd = 0x01, kMul = 0x02, kDiv = 0x04, kLt = 0x10, kGt = 0x11, kEq = 0x14,
                         kIsZero = 0x15, kShr = 0x1c, kCallValue = 0x34, kCallDataLoad = 0x35, kCallDataSize = 0x36,
                         kCallDataCopy = 0x37, kExtCodeSize = 0x3b, kReturnDataSize = 0x3d, kReturnDataCopy = 0x3e,
                         kPop = 0x50, kMload = 0x51, kMstore = 0x52, kSload = 0x54, kSstore = 0x55, kJump = 0x56,
                         kJumpi = 0x57, kGas = 0x5a, kJumpDest = 0x5b, kPush0 = 0x5f, kDup1 = 0x80, kSwap1 = 0x90,
                         kCall = 0xf1, kReturn = 0xf3, kStaticCall = 0xfa, kRevert = 0xfd;
inline constexpr uint8_t dup(int n) {
    return static_cast<uint8_t>(0x80 + n - 1);
}
inline constexpr uint8_t swap(int n) {
    return static_cast<uint8_t>(0x90 + n - 1);
}
}  // namespace op

class Asm {
  public:
    Asm& operator()(uint8_t opcode) {
        code_.push_back(opcode);
        return *this;
    }
    /// The shortest PUSH of v (PUSH0 for zero).
    Asm& push(const uint256& v) {
        const bytes b = to_be_compact(v);
        if (b.empty()) return (*this)(op::kPush0);
        code_.push_back(static_cast<uint8_t>(0x60 + b.size() - 1));
        code_ += b;
        return *this;
    }
    Asm& push(const Address& a) {
        code_.push_back(0x73);  // PUSH20
        code_ += a.view();
        return *this;
    }
    /// PUSH2 of a label's offset, resolved by build().
    Asm& push_label(const std::string& name) {
        code_.push_back(0x61);
        fixups_.emplace_back(code_.size(), name);
        code_ += bytes(2, 0);
        return *this;
    }
    /// A JUMPDEST named `name`.
    Asm& label(const std::string& name) {
        labels_[name] = code_.size();
        return (*this)(op::kJumpDest);
    }
    /// RETURN(0, 32) of the top of the stack.
    Asm& return_top() { return push(uint256{})(op::kMstore).push(uint256{32}).push(uint256{})(op::kReturn); }

    bytes build() const {
        bytes out = code_;
        for (const auto& [pos, name] : fixups_) {
            const size_t target = labels_.at(name);
            out[pos] = static_cast<uint8_t>(target >> 8);
            out[pos + 1] = static_cast<uint8_t>(target);
        }
        return out;
    }

  private:
    bytes code_;
    std::map<std::string, size_t> labels_;
    std::vector<std::pair<size_t, std::string>> fixups_;
};

/// Bytecode that forwards its whole calldata to `target` with CALL (or STATICCALL) and returns, or reverts
/// with, whatever the callee returned.
inline bytes forwarder(const Address& target, bool is_static) {
    Asm a;
    a(op::kCallDataSize).push(uint256{}).push(uint256{})(op::kCallDataCopy);
    a.push(uint256{}).push(uint256{})(op::kCallDataSize).push(uint256{});
    if (!is_static) a.push(uint256{});  // value
    a.push(target)(op::kGas)(is_static ? op::kStaticCall : op::kCall);
    a(op::kReturnDataSize).push(uint256{}).push(uint256{})(op::kReturnDataCopy);
    a.push_label("ok")(op::kJumpi);
    a(op::kReturnDataSize).push(uint256{})(op::kRevert);
    a.label("ok")(op::kReturnDataSize).push(uint256{})(op::kReturn);
    return a.build();
}

}  // namespace swarm::vm::native::testing
