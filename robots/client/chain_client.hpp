#pragma once
/// ChainClient: the robot's view of the chain through its node's JSON-RPC.
///
/// Reports. submit() signs a submitReport transaction (EIP-1559 or EIP-155 legacy) with the next nonce and sends
/// it. Every report is followed by its transaction hash and nonce until its outcome is known:
///   - included: a receipt with status 1; the contract's report id is read back (reportsOf + getReport, matched on
///     position, task and block number) and delivered as ReportOutcome{kIncluded, report_id};
///   - dropped: the node rejected it for good, its receipt has status 0 (reverted), or its nonce was consumed by
///     another transaction; delivered as ReportOutcome{kDropped}. The FSM then resubmits or gives up.
/// A transaction the node forgot (restart with an empty mempool, a reorg that removed its block) is re-sent as
/// the same signed bytes, so it keeps its hash and nonce: a report is never sent twice as two transactions, and
/// none is lost while the node is down (it waits, signed, until the node answers again).
///
/// Rewards. Reward(reportId, robot, amount) logs naming this robot are read by block range as the head moves. The
/// client remembers the hashes of the blocks it has read; when one is no longer canonical it finds the fork
/// point, forgets every reward above it and re-reads them from the canonical chain (poll() then says
/// rewards_rewritten and the caller rebuilds its Q-values from canonical_rewards()). Each reward carries the arm
/// it belongs to: the task of its report (getReport), swapped back for a misreporting robot.
///
/// Views. Each poll reads balanceOf, proposals() and consensusSet(), and turns new free-space reports
/// (reportCount/getReport) and LandmarkConfirmed logs into navigation GRF points.
///
/// Not thread-safe. The transport is borrowed and must outlive the client. Never throws.

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "robots/behaviour/task_fsm.hpp"
#include "robots/client/node_client.hpp"
#include "robots/client/task_tree_abi.hpp"
#include "vm/base/uint256.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::robots {

/// Settings of a ChainClient.
struct ChainClientConfig {
    Address task_tree = task_tree::default_address();
    Address token = task_tree::token_address();
    /// 0: use the node's eth_chainId.
    uint64_t chain_id = 0;
    /// true: EIP-1559 (type 2) transactions; false: EIP-155 legacy.
    bool eip1559 = true;
    uint64_t gas_limit = 5'000'000;
    /// Gas price may be zero on a swarm chain (DESIGN.md).
    uint256 max_fee_per_gas{0};
    uint256 max_priority_fee_per_gas{0};
    /// The robot swaps the task of its reports (malicious): rewards are attributed to the other arm.
    bool misreport = false;
    /// A report still without a receipt is re-sent (same bytes) every this many polls.
    uint32_t resend_every_polls = 10;
    /// Blocks of history searched for a fork point; a reorg deeper than that re-reads everything.
    uint32_t max_reorg_depth = 256;
    /// Reports read per poll when following the contract's report list for GRF points.
    uint32_t max_reports_per_poll = 64;
    /// The status of own reports still pending (only their deposit taken) is re-read every this many polls.
    uint32_t status_every_polls = 5;
    /// Token base units per token (10^decimals); 0: ask the token's decimals() at connect (18 if it fails).
    double token_unit = 0.0;
    /// Read proposals, consensus set, balance and new reports on every poll (false: only receipts and rewards).
    bool read_views = true;
};

/// One Reward event of this robot on the canonical chain.
struct CanonicalReward {
    uint64_t block_number = 0;
    Hash block_hash;
    uint64_t log_index = 0;
    uint64_t report_id = 0;
    double amount = 0.0;             ///< tokens
    std::optional<Task> chosen_task; ///< the arm, when the report could be read
    /// getReport(report_id).status when the reward was read (1 pending: only its deposit has been taken;
    /// 2 refunded, 3 won, 4 lost: settled); 0 when unknown.
    uint8_t report_status = 0;
};

/// What one poll learnt.
struct ChainUpdate {
    bool reachable = false;              ///< the node answered this poll
    bool reconnected = false;            ///< the node answered again after being unreachable
    bool reorg = false;                  ///< a block the client had read left the canonical chain
    uint64_t fork_block = 0;             ///< with reorg: the last common block
    std::vector<ReportOutcome> outcomes; ///< new outcomes of submitted reports
    std::vector<CanonicalReward> new_rewards;  ///< rewards first seen this poll (canonical order)
    bool rewards_rewritten = false;      ///< a reorg removed rewards: rebuild from canonical_rewards()
    bool statuses_changed = false;       ///< a report of canonical_rewards() settled since it was read
    std::vector<Point2> new_grf_points;  ///< free-space report locations and confirmed landmarks, metres
    uint32_t landmarks_confirmed = 0;    ///< LandmarkConfirmed logs seen this poll
    std::vector<std::string> notes;      ///< human-readable events (for the log)
};

/// Counters for logs and tests.
struct ChainClientStats {
    uint64_t transactions_signed = 0;  ///< distinct transactions (hashes) created
    uint64_t sends = 0;                ///< eth_sendRawTransaction calls, re-sends included
    uint64_t resends = 0;
    uint64_t reorgs = 0;
    uint64_t unreachable_polls = 0;
    uint64_t included = 0;
    uint64_t dropped = 0;
};

class ChainClient {
  public:
    ChainClient(RpcTransport& transport, const PrivateKey& key, ChainClientConfig config);

    /// Reads the chain id (and checks it against the configured one), the robot's nonce and the token scale.
    /// Fails with the node's failure; kUnreachable means the node is not up yet (call again).
    ClientResult<void> connect();
    [[nodiscard]] bool connected() const noexcept { return connected_; }

    /// Signs and sends a report. It is kept and followed even when the node is unreachable now (sent on a later
    /// poll). Fails only when signing fails or the client was never connected (chain id unknown).
    ClientResult<Hash> submit(const ReportRequest& request);

    /// Follows receipts, the head, rewards and views. Never fails: an unreachable node gives reachable = false.
    ChainUpdate poll();

    /// This robot's rewards on the canonical chain as last read, in chain order.
    [[nodiscard]] const std::vector<CanonicalReward>& canonical_rewards() const noexcept { return rewards_; }
    /// Balance in tokens (NaN until read).
    [[nodiscard]] double balance() const noexcept { return balance_; }
    [[nodiscard]] const std::vector<ProposalView>& proposals() const noexcept { return proposals_; }
    [[nodiscard]] const std::vector<Point2>& consensus() const noexcept { return consensus_; }
    [[nodiscard]] const ChainClientStats& stats() const noexcept { return stats_; }
    [[nodiscard]] const Address& address() const noexcept { return address_; }
    /// Reports not yet settled (no outcome delivered, or included in a block that may still be reorganised out).
    [[nodiscard]] size_t pending_reports() const noexcept;
    /// The nonce the next report will use.
    [[nodiscard]] uint64_t next_nonce() const noexcept { return next_nonce_; }
    /// The head the client last read.
    [[nodiscard]] uint64_t head_number() const noexcept { return scanned_to_; }
    /// True when a poll has work beyond reading the head: a report to send or an outcome to deliver.
    [[nodiscard]] bool has_local_work() const noexcept;

  private:
    enum class TxState : uint8_t { kUnsent, kSent, kIncluded, kDropped };
    struct Tracked {
        ReportRequest request;
        uint64_t nonce = 0;
        Hash tx_hash;
        bytes raw;
        TxState state = TxState::kUnsent;
        bool outcome_delivered = false;
        uint64_t block_number = 0;
        Hash block_hash;
        std::optional<uint64_t> report_id;
        uint32_t polls_without_receipt = 0;
    };

    ClientResult<Hash> sign(Tracked& t) const;
    void send(Tracked& t, ChainUpdate& up);
    void follow_reports(ChainUpdate& up);
    /// Follows the head given (already read) or reads it; false when the node is unreachable.
    bool follow_head(ChainUpdate& up, std::optional<BlockInfo> latest = std::nullopt);

    void rollback(uint64_t fork, ChainUpdate& up);
    void scan_logs(uint64_t from, uint64_t to, ChainUpdate& up);
    void read_views(ChainUpdate& up);
    void refresh_statuses(ChainUpdate& up);
    std::optional<uint64_t> resolve_report_id(const Tracked& t);
    std::optional<Task> chosen_task_of(uint64_t report_id);
    /// getReport(id).status now (0 when it cannot be read).
    uint8_t report_status_of(uint64_t report_id);
    double tokens(double base_units) const noexcept { return base_units / token_unit_; }
    bool note_failure(const ClientFailure& f, ChainUpdate& up);

    NodeClient node_;
    PrivateKey key_;
    Address address_;
    ChainClientConfig config_;
    bool connected_ = false;
    bool reachable_ = false;
    uint64_t chain_id_ = 0;
    uint64_t next_nonce_ = 0;
    double token_unit_ = 1e18;
    std::deque<Tracked> tracked_;                 ///< in nonce order
    std::map<uint64_t, Hash> known_blocks_;       ///< block number -> hash the client read there
    uint64_t scanned_to_ = 0;                     ///< logs read up to this block (inclusive); 0: none yet
    bool scanned_any_ = false;
    std::vector<CanonicalReward> rewards_;
    std::map<uint64_t, std::optional<Task>> report_tasks_;  ///< report id -> our arm (cleared on reorg)
    std::map<uint64_t, bool> claimed_ids_;        ///< report ids matched to one of our transactions
    double balance_;
    std::vector<ProposalView> proposals_;
    std::vector<Point2> consensus_;
    uint64_t reports_read_ = 0;                   ///< contract reports scanned for GRF points
    std::optional<uint64_t> report_id_base_;      ///< 0 or 1: the contract's first report id
    ChainClientStats stats_;
    uint64_t polls_ = 0;
    /// The head hash after the last complete poll. Receipts, logs and views (eth_call at the head) cannot change
    /// while the head does not, so a poll that finds the same head reads nothing else.
    std::optional<Hash> polled_head_;
    bool views_caught_up_ = false;  ///< read_views read every report the contract had
    std::string last_note_;
    uint64_t note_repeats_ = 0;
};

}  // namespace swarm::robots
