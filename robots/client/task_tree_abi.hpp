#pragma once
/// The task-tree contract's Solidity ABI as the robot uses it (BRIEF item 13): submitReport, the views
/// (balanceOf, reportCount, getReport, reportsOf, proposals, consensusSet) and the Reward / LandmarkConfirmed
/// events. Positions are micrometres; task 1 is landmark localization, 2 free-space exploration. Encoders
/// return call data; decoders take return data or a log and fail with ClientError::kAbi on anything malformed.
/// Pure functions, thread-safe.

#include <cstdint>
#include <vector>

#include "robots/client/node_client.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::robots::task_tree {

/// The fixed address of the native task-tree contract ("swarm:task_tree").
Address default_address() noexcept;
/// The fixed address of the native token ("swarm:token").
Address token_address() noexcept;

/// getReport(id) decoded.
struct ReportInfo {
    Address robot;
    int64_t x_um = 0;
    int64_t y_um = 0;
    uint8_t task = 0;
    uint256 deposit;
    double reward = 0.0;  ///< int256 in base units, as a double
    uint8_t status = 0;
    uint64_t block_number = 0;
};

/// One open root cluster of proposals().
struct ProposalEntry {
    uint64_t id = 0;
    int64_t x_um = 0;
    int64_t y_um = 0;
    uint256 deposit;
};

/// One landmark of consensusSet().
struct ConsensusEntry {
    uint64_t landmark_id = 0;
    int64_t x_um = 0;
    int64_t y_um = 0;
};

/// A Reward(uint256 indexed reportId, address indexed robot, int256 amount) log.
struct RewardLog {
    uint64_t report_id = 0;
    Address robot;
    double amount = 0.0;  ///< base units (may be negative)
};

/// A LandmarkConfirmed(uint256 indexed landmarkId, int256 x, int256 y) log.
struct LandmarkConfirmedLog {
    uint64_t landmark_id = 0;
    int64_t x_um = 0;
    int64_t y_um = 0;
};

bytes encode_submit_report(int64_t x_um, int64_t y_um, uint8_t task);
bytes encode_balance_of(const Address& robot);
bytes encode_report_count();
bytes encode_get_report(uint64_t id);
bytes encode_reports_of(const Address& robot);
bytes encode_proposals();
bytes encode_consensus_set();
/// ERC-20 decimals() (for the token's scale).
bytes encode_decimals();

/// A single uint256 return value (balanceOf, reportCount, totalSupply, decimals).
ClientResult<uint256> decode_uint(bytes_view ret);
ClientResult<ReportInfo> decode_get_report(bytes_view ret);
ClientResult<std::vector<uint64_t>> decode_reports_of(bytes_view ret);
ClientResult<std::vector<ProposalEntry>> decode_proposals(bytes_view ret);
ClientResult<std::vector<ConsensusEntry>> decode_consensus_set(bytes_view ret);

/// keccak256("Reward(uint256,address,int256)").
Hash reward_topic();
/// keccak256("LandmarkConfirmed(uint256,int256,int256)").
Hash landmark_confirmed_topic();
/// keccak256("LandmarkRemoved(uint256)").
Hash landmark_removed_topic();

ClientResult<RewardLog> decode_reward(const LogEntry& log);
ClientResult<LandmarkConfirmedLog> decode_landmark_confirmed(const LogEntry& log);

/// A 256-bit two's-complement value as a double (nearest).
double int256_to_double(const uint256& v) noexcept;
/// The value as int64 when a uint256 read as int256 fits; nullopt otherwise.
std::optional<int64_t> int256_to_int64(const uint256& v) noexcept;
/// The topic word of an address (left-padded to 32 bytes).
Hash address_topic(const Address& a) noexcept;

}  // namespace swarm::robots::task_tree
