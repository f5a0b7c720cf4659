#include "chain/rpc/encode.hpp"

#include <algorithm>

#include "chain/execution/host.hpp"

namespace swarm::chain::rpc {

using nlohmann::json;

std::string quantity(uint64_t v) {
    return to_hex_quantity(uint256{v});
}

namespace {

std::string q(const uint256& v) {
    return to_hex_quantity(v);
}
std::string hex(bytes_view b) {
    return to_hex_0x(b);
}

json access_list_json(const AccessList& list) {
    json out = json::array();
    for (const auto& e : list) {
        json keys = json::array();
        for (const auto& k : e.storage_keys) keys.push_back(k.hex());
        out.push_back({{"address", e.address.hex()}, {"storageKeys", std::move(keys)}});
    }
    return out;
}

}  // namespace

uint256 effective_gas_price(const Transaction& tx, const uint256& base_fee) noexcept {
    if (tx.type == TxType::kLegacy || tx.type == TxType::kAccessList) return tx.gas_price();
    if (tx.max_fee_per_gas < base_fee) return tx.max_fee_per_gas;
    return base_fee + std::min(tx.max_priority_fee_per_gas, tx.max_fee_per_gas - base_fee);
}

json transaction_json(const Transaction& tx, const std::optional<TxPosition>& position) {
    json j;
    const auto sender = recover_sender(tx);
    j["hash"] = transaction_hash(tx).hex();
    j["nonce"] = quantity(tx.nonce);
    j["from"] = sender ? sender->hex() : Address{}.hex();
    j["to"] = tx.to ? json(tx.to->hex()) : json(nullptr);
    j["gas"] = quantity(tx.gas_limit);
    j["value"] = q(tx.value);
    j["input"] = hex(tx.data);
    j["type"] = quantity(static_cast<uint64_t>(tx.type));
    if (position) {
        j["blockHash"] = position->block_hash.hex();
        j["blockNumber"] = quantity(position->block_number);
        j["transactionIndex"] = quantity(position->index);
    } else {
        j["blockHash"] = nullptr;
        j["blockNumber"] = nullptr;
        j["transactionIndex"] = nullptr;
    }
    if (tx.chain_id) j["chainId"] = quantity(*tx.chain_id);
    j["r"] = q(tx.r);
    j["s"] = q(tx.s);
    if (tx.type == TxType::kLegacy) {
        // EIP-155: v = 35 + 2 * chain_id + parity for protected transactions, else 27 + parity.
        const uint256 v = tx.chain_id ? uint256{35} + uint256{*tx.chain_id} * uint256{2} + uint256{tx.y_parity}
                                      : uint256{27u + tx.y_parity};
        j["v"] = q(v);
        j["gasPrice"] = q(tx.gas_price());
        return j;
    }
    j["v"] = quantity(tx.y_parity);
    j["yParity"] = quantity(tx.y_parity);
    j["accessList"] = access_list_json(tx.access_list);
    if (tx.type == TxType::kAccessList) {
        j["gasPrice"] = q(tx.gas_price());
        return j;
    }
    j["maxFeePerGas"] = q(tx.max_fee_per_gas);
    j["maxPriorityFeePerGas"] = q(tx.max_priority_fee_per_gas);
    // geth: a mined dynamic-fee transaction reports its effective price, a pending one its fee cap.
    j["gasPrice"] = position ? q(effective_gas_price(tx, position->base_fee)) : q(tx.max_fee_per_gas);
    if (tx.type == TxType::kBlob) {
        j["maxFeePerBlobGas"] = q(tx.max_fee_per_blob_gas);
        json hashes = json::array();
        for (const auto& h : tx.blob_versioned_hashes) hashes.push_back(h.hex());
        j["blobVersionedHashes"] = std::move(hashes);
    }
    return j;
}

json log_json(const Log& log, const Hash& block_hash, uint64_t block_number, const Hash& tx_hash, uint64_t tx_index,
              uint64_t log_index, bool removed) {
    json topics = json::array();
    for (const auto& t : log.topics) topics.push_back(t.hex());
    return {{"address", log.address.hex()},
            {"topics", std::move(topics)},
            {"data", hex(log.data)},
            {"blockHash", block_hash.hex()},
            {"blockNumber", quantity(block_number)},
            {"transactionHash", tx_hash.hex()},
            {"transactionIndex", quantity(tx_index)},
            {"logIndex", quantity(log_index)},
            {"removed", removed}};
}

json receipt_json(const Block& block, std::span<const Receipt> receipts, size_t index) {
    const Transaction& tx = block.transactions.at(index);
    const Receipt& r = receipts[index];
    const Hash block_hash = block.hash();
    const Hash tx_hash = transaction_hash(tx);
    const uint64_t number = block.header.number;
    uint64_t log_index = 0;
    for (size_t i = 0; i < index; ++i) log_index += receipts[i].logs.size();
    const uint64_t previous = index == 0 ? 0 : receipts[index - 1].cumulative_gas_used;
    const auto sender = recover_sender(tx);

    json logs = json::array();
    for (const auto& l : r.logs) logs.push_back(log_json(l, block_hash, number, tx_hash, index, log_index++));
    json j = {{"transactionHash", tx_hash.hex()},
              {"transactionIndex", quantity(index)},
              {"blockHash", block_hash.hex()},
              {"blockNumber", quantity(number)},
              {"from", sender ? sender->hex() : Address{}.hex()},
              {"to", tx.to ? json(tx.to->hex()) : json(nullptr)},
              {"cumulativeGasUsed", quantity(r.cumulative_gas_used)},
              {"gasUsed", quantity(r.cumulative_gas_used - previous)},
              {"effectiveGasPrice", q(effective_gas_price(tx, block.header.base_fee_per_gas))},
              {"contractAddress", nullptr},
              {"logs", std::move(logs)},
              {"logsBloom", hex({r.bloom.bytes.data(), r.bloom.bytes.size()})},
              {"status", r.success ? "0x1" : "0x0"},
              {"type", quantity(static_cast<uint64_t>(tx.type))}};
    // geth reports the would-be address of every creation, successful or not.
    if (tx.is_create() && sender) j["contractAddress"] = create_address(*sender, tx.nonce).hex();
    return j;
}

json block_json(const Block& block, const uint256& total_difficulty, bool full) {
    const Header& h = block.header;
    const Hash hash = block.hash();
    json txs = json::array();
    for (size_t i = 0; i < block.transactions.size(); ++i) {
        const Transaction& tx = block.transactions[i];
        if (full)
            txs.push_back(transaction_json(tx, TxPosition{hash, h.number, i, h.base_fee_per_gas}));
        else
            txs.push_back(transaction_hash(tx).hex());
    }
    return {{"hash", hash.hex()},
            {"parentHash", h.parent_hash.hex()},
            {"sha3Uncles", h.ommers_hash.hex()},
            {"miner", h.coinbase.hex()},
            {"stateRoot", h.state_root.hex()},
            {"transactionsRoot", h.transactions_root.hex()},
            {"receiptsRoot", h.receipts_root.hex()},
            {"logsBloom", hex({h.logs_bloom.bytes.data(), h.logs_bloom.bytes.size()})},
            {"difficulty", q(h.difficulty)},
            {"totalDifficulty", q(total_difficulty)},
            {"number", quantity(h.number)},
            {"gasLimit", quantity(h.gas_limit)},
            {"gasUsed", quantity(h.gas_used)},
            {"timestamp", quantity(h.timestamp)},
            {"extraData", hex(h.extra_data)},
            {"mixHash", h.mix_hash.hex()},
            {"nonce", hex({h.nonce.data(), h.nonce.size()})},
            {"baseFeePerGas", q(h.base_fee_per_gas)},
            {"withdrawalsRoot", h.withdrawals_root.hex()},
            {"blobGasUsed", quantity(h.blob_gas_used)},
            {"excessBlobGas", quantity(h.excess_blob_gas)},
            {"parentBeaconBlockRoot", h.parent_beacon_block_root.hex()},
            {"size", quantity(encode_block(block).size())},
            {"transactions", std::move(txs)},
            {"uncles", json::array()},
            {"withdrawals", json::array()}};
}

}  // namespace swarm::chain::rpc
