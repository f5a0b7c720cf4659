#pragma once
// An in-memory stand-in for a swarm node's JSON-RPC, behind RpcTransport (no sockets): a canonical chain of
// blocks, a mempool, receipts, and a tiny model of the task-tree contract (reports, Reward logs, views), with the
// faults the chain client must survive: the node going down, restarting with an empty pool, reorganisations,
// rejections and reverts.
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "chain/types/transaction.hpp"
#include "robots/client/node_client.hpp"
#include "robots/client/rpc_transport.hpp"

namespace swarm::robots::testing {

class FakeNode final : public RpcTransport {
  public:
    struct Report {
        Address robot;
        int64_t x_um = 0;
        int64_t y_um = 0;
        uint8_t task = 0;
        uint8_t status = 1;
        uint64_t block_number = 0;
    };
    struct Block {
        uint64_t number = 0;
        Hash hash;
        Hash parent;
        std::vector<Hash> txs;
        std::vector<LogEntry> logs;
    };

    explicit FakeNode(uint64_t chain_id = 99);

    Result<std::string> post(std::string_view body) override;

    // Faults.
    bool down = false;                       ///< every call fails as unreachable
    std::optional<std::string> reject_with;  ///< eth_sendRawTransaction answers this error
    bool revert_next = false;                ///< the next included submitReport reverts (receipt status 0)

    /// Seals one block with every pooled transaction (sender order, then nonce). Returns its number.
    uint64_t mine();
    /// Restart: the pool is lost (blocks stay).
    void restart() { pool_.clear(); }
    /// Drops every block above `keep` and re-seals `count` new blocks on top, without the removed
    /// transactions unless `reinclude` (then they go back to the pool first).
    void reorg(uint64_t keep, uint32_t count, bool reinclude);
    /// Emits Reward(report_id, robot, amount base units) in a new block and sets the report's status.
    uint64_t reward(uint64_t report_id, int64_t amount, uint8_t new_status);
    /// Emits LandmarkConfirmed in a new block.
    uint64_t confirm_landmark(uint64_t id, int64_t x_um, int64_t y_um);

    std::vector<std::pair<int64_t, int64_t>> proposals;  ///< open proposals (x, y) for proposals()
    std::vector<std::pair<int64_t, int64_t>> consensus;  ///< consensusSet()
    std::map<Address, uint64_t> balances;                ///< balanceOf in base units

    [[nodiscard]] const std::vector<Report>& reports() const { return reports_; }
    [[nodiscard]] uint64_t head() const { return blocks_.back().number; }
    /// Distinct transaction hashes ever offered by eth_sendRawTransaction.
    [[nodiscard]] const std::set<Hash>& offered() const { return offered_; }
    [[nodiscard]] uint64_t send_calls() const { return send_calls_; }
    /// Transactions in canonical blocks.
    [[nodiscard]] size_t included_count() const;
    [[nodiscard]] std::optional<chain::Transaction> last_tx() const { return last_tx_; }
    [[nodiscard]] uint64_t nonce_of(const Address& a) const;

  private:
    struct Pooled {
        chain::Transaction tx;
        Address sender;
        Hash hash;
    };
    struct Included {
        uint64_t block = 0;
        bool success = true;
        Address sender;
        uint64_t nonce = 0;
        std::vector<LogEntry> logs;
    };
    Result<std::string> dispatch(const std::string& method, const std::string& params_json);
    Block& new_block();
    void execute(const Pooled& p, Block& b);

    uint64_t chain_id_;
    uint64_t fork_salt_ = 0;
    std::vector<Block> blocks_;
    std::map<Hash, Pooled> pool_;
    std::map<Hash, Included> included_;
    std::map<Hash, Pooled> known_;  ///< every transaction seen (for reorg re-inclusion)
    std::vector<Report> reports_;
    std::set<Hash> offered_;
    uint64_t send_calls_ = 0;
    std::optional<chain::Transaction> last_tx_;
};

}  // namespace swarm::robots::testing
