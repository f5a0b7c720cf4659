#pragma once
/// Per-frame state of the interpreter (internal to vm/evm). Hot values (pc, stack top, gas) live in
/// locals of the dispatch loop; this struct holds what the out-of-line instructions need.

#include <cstdint>
#include <cstdlib>
#include <cstring>

#include "vm/base/bytes.hpp"
#include "vm/evm/analysis.hpp"
#include "vm/evm/host.hpp"

namespace swarm::vm {

/// EVM memory: byte-addressed, zero-initialised, grown in 32-byte words. Owns its buffer.
class Memory {
  public:
    /// Memory is never allowed past 4 GiB: the expansion gas for that is ~3.6e13, beyond any gas limit,
    /// and keeping offsets below 2^32 lets offset + size be computed in 64 bits without overflow.
    static constexpr uint64_t kMaxSize = uint64_t{1} << 32;

    Memory() noexcept = default;
    Memory(const Memory&) = delete;
    Memory& operator=(const Memory&) = delete;
    ~Memory() { std::free(data_); }

    uint8_t* data() noexcept { return data_; }
    const uint8_t* data() const noexcept { return data_; }
    size_t size() const noexcept { return size_; }

    /// Grows to `new_size` bytes (a multiple of 32, larger than size()), zero-filling the new part.
    /// Returns false when the allocation fails.
    bool grow(size_t new_size) noexcept {
        if (new_size > capacity_) {
            size_t cap = capacity_ == 0 ? kInitialCapacity : capacity_ * 2;
            if (cap < new_size) cap = new_size;
            auto* p = static_cast<uint8_t*>(std::realloc(data_, cap));
            if (p == nullptr) return false;
            data_ = p;
            capacity_ = cap;
        }
        std::memset(data_ + size_, 0, new_size - size_);
        size_ = new_size;
        return true;
    }

  private:
    static constexpr size_t kInitialCapacity = 4096;
    uint8_t* data_ = nullptr;
    size_t size_ = 0;
    size_t capacity_ = 0;
};

/// Everything about one frame that is not a hot local of the loop.
struct ExecutionState {
    Host& host;
    const Message& msg;
    const AnalyzedCode& code;
    Memory memory;
    bytes return_data;  ///< output of the last nested call or create (EIP-211)
    int64_t gas_refund = 0;
    size_t output_offset = 0;  ///< RETURN/REVERT data region in memory
    size_t output_size = 0;

    ExecutionState(Host& h, const Message& m, const AnalyzedCode& c) noexcept : host(h), msg(m), code(c) {}
};

/// What an out-of-line instruction reports: success (continue) or the status that ends the frame,
/// and the gas left after it.
struct OpResult {
    StatusCode status;
    int64_t gas_left;
};

}  // namespace swarm::vm
