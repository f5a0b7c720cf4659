#pragma once
/// A ChainSource over a node's JSON-RPC endpoint (chain/rpc's methods, geth shapes). Blocks, transactions
/// and receipts are rebuilt from their JSON fields into chain/block's types and checked: a rebuilt header
/// must hash to the block hash the node reported, a rebuilt transaction to its reported hash, so an audit
/// over RPC checks the same bytes a datadir audit does. Only the head state is served (as chain/rpc).
///
/// Exceptions (cpp-httplib, nlohmann-json) stay inside: every method returns an Error instead.
/// Not thread-safe.

#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "chain/ledger/source.hpp"

namespace swarm::chain::ledger {

/// Decoders from geth-shaped JSON (exposed for tests). Each fails with an Error naming the field.
Result<Header> header_from_json(const nlohmann::json& j);
Result<Transaction> transaction_from_json(const nlohmann::json& j);
Result<Receipt> receipt_from_json(const nlohmann::json& j);

class RpcSource final : public ChainSource {
  public:
    /// `url` is "http://host:port[/path]". Does not connect yet beyond one eth_blockNumber probe: fails when
    /// the endpoint does not answer it.
    static Result<std::unique_ptr<RpcSource>> open(const std::string& url);
    ~RpcSource() override;

    std::string describe() const override { return "rpc " + url_; }
    Result<uint64_t> head_number() override;
    Result<std::optional<Hash>> canonical_hash(uint64_t number) override;
    Result<std::optional<Block>> block_by_hash(const Hash& hash) override;
    Result<std::optional<Block>> block_by_number(uint64_t number) override;
    Result<std::optional<std::vector<Receipt>>> receipts(const Block& block) override;
    Result<std::optional<TxLocation>> tx_location(const Hash& tx_hash) override;
    Result<AccountInfo> account(const Address& address) override;
    Result<uint256> storage(const Address& address, const uint256& slot) override;
    Result<CallResult> call(const Address& to, const bytes& data) override;

    /// One JSON-RPC request; the "result" member, or an Error for transport and JSON-RPC errors.
    Result<nlohmann::json> request(const std::string& method, nlohmann::json params);

  private:
    struct Client;
    RpcSource() = default;
    Result<std::optional<Block>> block_from(const nlohmann::json& j);

    std::string url_;
    std::string path_;
    std::unique_ptr<Client> client_;
    uint64_t next_id_ = 1;
};

}  // namespace swarm::chain::ledger
