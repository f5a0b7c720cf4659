#pragma once
/// A typed JSON-RPC client for a swarm node (the Ethereum methods a robot needs: chain id, nonces, raw
/// transactions, receipts, calls, logs, blocks). Every method returns a ClientFailure instead of throwing;
/// kUnreachable means "try again later" (the node may be restarting), the other codes are answers.
///
/// Not thread-safe (one per controller thread); the transport is borrowed and must outlive the client.

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "robots/client/rpc_transport.hpp"
#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"

namespace swarm::robots {

/// Why a chain call failed.
enum class [[nodiscard]] ClientError : uint8_t {
    kUnreachable,  ///< transport failure: the node is down, restarting or too slow
    kRpcError,     ///< the node answered with a JSON-RPC error (rpc_code, message)
    kReverted,     ///< eth_call reverted (JSON-RPC code 3)
    kBadResponse,  ///< the answer is not what the method returns (malformed JSON, wrong types)
    kSigning,      ///< the transaction could not be signed
    kAbi,          ///< ABI encoding or decoding failed
};

/// "unreachable", "rpc error", ...
std::string_view to_string(ClientError e) noexcept;

/// A failure with its context.
struct ClientFailure {
    ClientError code = ClientError::kBadResponse;
    std::string message;
    int64_t rpc_code = 0;  ///< the JSON-RPC error code for kRpcError / kReverted
};

/// "rpc error -32000: nonce too low" and the like.
std::string to_string(const ClientFailure& f);

template <class T>
using ClientResult = Result<T, ClientFailure>;

/// One log entry as eth_getLogs and receipts return it.
struct LogEntry {
    Address address;
    std::vector<Hash> topics;
    bytes data;
    uint64_t block_number = 0;
    Hash block_hash;
    Hash tx_hash;
    uint64_t log_index = 0;
    bool removed = false;
};

/// The fields of a receipt the client uses.
struct ReceiptInfo {
    Hash tx_hash;
    uint64_t block_number = 0;
    Hash block_hash;
    bool success = false;
    std::vector<LogEntry> logs;
};

/// The identity of one block.
struct BlockInfo {
    uint64_t number = 0;
    Hash hash;
    Hash parent_hash;
};

/// An eth_getLogs filter over an inclusive block range.
struct LogFilter {
    uint64_t from_block = 0;
    uint64_t to_block = 0;
    std::optional<Address> address;
    /// Position-wise topic filter; nullopt is a wildcard.
    std::vector<std::optional<Hash>> topics;
};

class NodeClient {
  public:
    explicit NodeClient(RpcTransport& transport) noexcept : transport_(transport) {}

    /// eth_chainId.
    ClientResult<uint64_t> chain_id();
    /// eth_blockNumber.
    ClientResult<uint64_t> block_number();
    /// eth_getBlockByNumber(n, false); nullopt when the node has no such block.
    ClientResult<std::optional<BlockInfo>> block_by_number(uint64_t number);
    /// eth_getBlockByNumber("latest", false).
    ClientResult<BlockInfo> latest_block();
    /// eth_getTransactionCount(address, tag) with tag "latest" or "pending".
    ClientResult<uint64_t> transaction_count(const Address& address, std::string_view tag);
    /// eth_sendRawTransaction; returns the hash the node computed.
    ClientResult<Hash> send_raw_transaction(bytes_view raw);
    /// eth_getTransactionReceipt; nullopt while the transaction is not in the canonical chain.
    ClientResult<std::optional<ReceiptInfo>> transaction_receipt(const Hash& tx_hash);
    /// eth_call at "latest"; returns the return data, kReverted with the revert reason on a revert.
    ClientResult<bytes> call(const Address& to, bytes_view data, const std::optional<Address>& from = {});
    /// eth_getLogs.
    ClientResult<std::vector<LogEntry>> get_logs(const LogFilter& filter);

    /// Requests sent so far (for tests and logs).
    [[nodiscard]] uint64_t requests() const noexcept { return next_id_ - 1; }

  private:
    ClientResult<std::string> request(std::string_view method, const std::string& params_json);

    RpcTransport& transport_;
    uint64_t next_id_ = 1;
};

}  // namespace swarm::robots
