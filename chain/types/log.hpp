#pragma once
/// Logs (LOG0..LOG4 records), their 2048-bit bloom filter (Yellow Paper 4.3.1) and the logs hash used by the
/// ethereum/tests state tests (keccak256 of the RLP list of logs). Pure functions, thread-safe.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"

namespace swarm::chain {

/// One log record as emitted by LOGn.
struct Log {
    Address address;
    std::vector<Hash> topics;
    bytes data;

    friend bool operator==(const Log&, const Log&) = default;
};

/// A 2048-bit bloom filter, big-endian as in block headers and receipts.
struct Bloom {
    std::array<uint8_t, 256> bytes{};

    /// Sets the three bits of keccak256(item) (Yellow Paper M3:2048).
    void add(bytes_view item) noexcept;
    /// True when all three bits of item are set (a possible member).
    bool may_contain(bytes_view item) const noexcept;
    /// ORs another filter into this one.
    Bloom& operator|=(const Bloom& other) noexcept;

    friend bool operator==(const Bloom&, const Bloom&) = default;
};

/// The bloom of a list of logs: every log's address and topics.
Bloom logs_bloom(std::span<const Log> logs) noexcept;

/// RLP of one log: [address, [topic...], data].
bytes encode_log(const Log& log);

/// RLP list of logs.
bytes encode_logs(std::span<const Log> logs);

/// keccak256(RLP list of logs): the `logs` field of a state-test post state.
Hash logs_hash(std::span<const Log> logs);

}  // namespace swarm::chain
