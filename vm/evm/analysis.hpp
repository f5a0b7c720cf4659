#pragma once
/// Code analysis done once per contract code: a padded copy of the code and the JUMPDEST bitmap.
/// A host that runs the same code many times (a contract called in every block) can keep an AnalyzedCode
/// next to the code and pass it to execute() instead of the raw bytes.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "vm/base/bytes.hpp"

namespace swarm::vm {

/// Immutable after analyze(); safe to share between threads for concurrent executions.
class AnalyzedCode {
  public:
    /// Bytes of zero padding after the code: a PUSH32 as the last byte reads only zeros and execution
    /// then runs into STOP (0x00), so the interpreter never checks the code end.
    static constexpr size_t kPadding = 64;

    AnalyzedCode() noexcept;

    /// The original code (without padding).
    bytes_view code() const noexcept { return {padded_.get(), size_}; }
    /// The code followed by kPadding zero bytes.
    const uint8_t* padded_code() const noexcept { return padded_.get(); }
    size_t size() const noexcept { return size_; }

    /// True when `pos` is a JUMPDEST opcode (not PUSH data) inside the code.
    bool is_jumpdest(uint64_t pos) const noexcept {
        return pos < size_ && ((jumpdests_[pos / 64] >> (pos % 64)) & 1) != 0;
    }

    /// Scans `code` once. Never fails (any byte string is valid legacy EVM code).
    friend AnalyzedCode analyze(bytes_view code);

  private:
    std::unique_ptr<uint8_t[]> padded_;
    size_t size_ = 0;
    std::vector<uint64_t> jumpdests_;  ///< bit i set when code[i] is a valid jump destination
};

/// Builds the padded code and the JUMPDEST bitmap (Yellow Paper 9.4.3: a JUMPDEST inside PUSH data
/// is not a destination). Allocates about code.size() * 1.02 bytes.
AnalyzedCode analyze(bytes_view code);

}  // namespace swarm::vm
