#pragma once
/// A transport-independent JSON-RPC 2.0 dispatcher for the Ethereum methods a swarm node serves (eth_*, net_*,
/// web3_clientVersion, clique_getSigners). It takes a request body (one request or a batch) and returns the
/// response body; it never throws and never aborts on any input.
///
/// Error codes (JSON-RPC 2.0 and geth): -32700 parse error, -32600 invalid request, -32601 method not found,
/// -32602 invalid params, -32603 internal error, 3 execution reverted (revert data in `data`, as geth), -32000
/// rejected transaction or a call that cannot run (with the reason).
///
/// Thread safety: handle() may be called concurrently from any number of threads (the Blockchain serializes
/// its own access; the TxSubmitter and peer-count callback must be thread-safe themselves).

#include <cstddef>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>

#include "chain/blockchain/blockchain.hpp"
#include "chain/types/transaction.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"

namespace swarm::chain::rpc {

/// Where eth_sendRawTransaction hands transactions (the node adapts its mempool to this).
class TxSubmitter {
  public:
    virtual ~TxSubmitter() = default;
    /// Offers a decoded, signature-checked transaction (`raw` is its canonical encoding). Returns its hash
    /// when accepted, or the rejection reason ("nonce too low", "pool full", ...). Must be thread-safe.
    virtual Result<Hash, std::string> submit(const Transaction& tx, bytes_view raw) = 0;
    /// The number of transactions waiting in the pool.
    virtual size_t pending_count() const = 0;
    /// The next nonce of `sender` counting its pooled transactions, or nullopt when the pool holds none of
    /// them (the chain's nonce applies).
    virtual std::optional<uint64_t> pending_nonce(const Address& sender) const {
        (void)sender;
        return std::nullopt;
    }
};

/// Dispatcher settings; every field has a usable default.
struct DispatcherOptions {
    /// web3_clientVersion. Default "swarmchain/<project version>".
    std::string client_version;
    /// eth_getLogs: the widest block range one query may scan. Default 10,000 blocks.
    uint64_t max_log_block_range = 10'000;
    /// eth_getLogs: the most logs one query may return. Default 10,000.
    size_t max_logs = 10'000;
    /// The most requests in one batch. Default 1,000 (as geth).
    size_t max_batch = 1'000;
    /// eth_feeHistory: the most blocks one query covers. Default 1,024 (as geth).
    uint64_t max_fee_history = 1'024;
    /// eth_maxPriorityFeePerGas, and the tip part of eth_gasPrice. Default 0 (a swarm chain has no fee market).
    uint256 suggested_priority_fee;
};

/// The JSON-RPC method table over one Blockchain (see the file comment).
class Dispatcher {
  public:
    /// `chain` must outlive the dispatcher. `submitter` may be null (eth_sendRawTransaction then fails with
    /// -32000); when given it must outlive the dispatcher.
    Dispatcher(const Blockchain& chain, TxSubmitter* submitter, DispatcherOptions options = {});

    /// Sets the source of net_peerCount (0 without one). Call before serving requests.
    void set_peer_count(std::function<size_t()> peer_count);

    /// A method served besides the built-in table (e.g. the node's admin_* methods). It gets the params
    /// array as JSON text and returns the result as JSON text, or an error message (answered with -32602
    /// when it starts with "invalid params", else -32000). Must be thread-safe and must not throw.
    using ExtraMethod = std::function<Result<std::string, std::string>(const std::string& params_json)>;

    /// Adds (or replaces) an extra method; built-in names cannot be overridden. Call before serving requests.
    void add_method(std::string name, ExtraMethod method);

    /// Handles one request body: a request object or a batch array. Returns the response body (an object or
    /// array), or an empty string when nothing must be answered (only notifications). Never throws.
    std::string handle(std::string_view request_body) const noexcept;

    /// The options in effect (client_version filled in).
    const DispatcherOptions& options() const noexcept { return options_; }

  private:
    const Blockchain& chain_;
    TxSubmitter* submitter_;
    DispatcherOptions options_;
    std::function<size_t()> peer_count_;
    std::map<std::string, ExtraMethod, std::less<>> extra_;

    friend class Methods;
};

}  // namespace swarm::chain::rpc
