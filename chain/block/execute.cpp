#include "chain/block/execute.hpp"

#include "chain/execution/sender_cache.hpp"
#include "chain/state/state_root.hpp"
#include "vm/native/registry.hpp"

namespace swarm::chain {

std::string_view to_string(BlockError e) noexcept {
    switch (e) {
        case BlockError::kBadTransactionsRoot:
            return "bad transactions root";
        case BlockError::kBadSignature:
            return "bad transaction signature";
        case BlockError::kInvalidTransaction:
            return "invalid transaction";
        case BlockError::kTransactionRejected:
            return "transaction rejected";
        case BlockError::kBadGasUsed:
            return "bad gas used";
        case BlockError::kBadBlobGasUsed:
            return "bad blob gas used";
        case BlockError::kBadReceiptsRoot:
            return "bad receipts root";
        case BlockError::kBadLogsBloom:
            return "bad logs bloom";
        case BlockError::kBadStateRoot:
            return "bad state root";
    }
    return "unknown block error";
}

std::string to_string(const BlockFailure& f) {
    std::string s(to_string(f.error));
    if (f.tx_index) s += " at index " + std::to_string(*f.tx_index);
    if (f.tx_error) s += std::string(": ") + std::string(to_string(*f.tx_error));
    if (f.validation) s += std::string(": ") + std::string(to_string(*f.validation));
    return s;
}

BlockEnv block_env(const Header& header, const ChainConfig& config, const BlockHashSource* block_hashes) noexcept {
    BlockEnv env;
    env.number = static_cast<int64_t>(header.number);
    env.timestamp = static_cast<int64_t>(header.timestamp);
    env.gas_limit = static_cast<int64_t>(header.gas_limit);
    env.coinbase = header.coinbase;
    // EIP-4399: PREVRANDAO reads the header's mix hash (zero on a Clique chain).
    env.prev_randao = load_be32(header.mix_hash.data());
    env.base_fee = header.base_fee_per_gas;
    env.excess_blob_gas = header.excess_blob_gas;
    env.chain_id = uint256{config.chain_id};
    env.block_hashes = block_hashes;
    // Native contracts (vm/native) dispatch through the process-wide registry; chain/natives registers every
    // kind in it when a genesis with natives is opened (Blockchain::open, ledger replay).
    env.natives = &vm::native::default_registry();
    return env;
}

Result<BlockOutcome, BlockFailure> execute_block(State& state, const Block& block, const ChainConfig& config,
                                                 const BlockHashSource* block_hashes) {
    const Header& h = block.header;
    if (transactions_root(block.transactions) != h.transactions_root)
        return fail(BlockFailure{BlockError::kBadTransactionsRoot, {}, {}, {}});
    const BlockEnv env = block_env(h, config, block_hashes);
    BlockOutcome out;
    out.receipts.reserve(block.transactions.size());
    for (size_t i = 0; i < block.transactions.size(); ++i) {
        const Transaction& tx = block.transactions[i];
        if (auto c = check_transaction(tx, config.chain_id); !c)
            return fail(BlockFailure{BlockError::kInvalidTransaction, i, c.error(), {}});
        // The mempool usually recovered this sender already (see SenderCache).
        auto sender = SenderCache::global().recover(tx, transaction_hash(tx));
        if (!sender) return fail(BlockFailure{BlockError::kBadSignature, i, sender.error(), {}});
        // gas_used <= gas_limit is kept by transition(): it rejects a tx whose limit exceeds the gas left.
        const int64_t gas_left = static_cast<int64_t>(h.gas_limit - std::min(h.gas_limit, out.gas_used));
        auto r = transition(state, env, tx, *sender, gas_left);
        if (!r) return fail(BlockFailure{BlockError::kTransactionRejected, i, {}, r.error()});
        out.gas_used += r->gas_used;
        out.blob_gas_used += r->blob_gas_used;
        Receipt receipt = std::move(r->receipt);
        receipt.cumulative_gas_used = out.gas_used;
        out.receipts.push_back(std::move(receipt));
        out.senders.push_back(*sender);
    }
    if (out.gas_used != h.gas_used) return fail(BlockFailure{BlockError::kBadGasUsed, {}, {}, {}});
    if (out.blob_gas_used != h.blob_gas_used) return fail(BlockFailure{BlockError::kBadBlobGasUsed, {}, {}, {}});
    if (receipts_root(out.receipts) != h.receipts_root)
        return fail(BlockFailure{BlockError::kBadReceiptsRoot, {}, {}, {}});
    out.logs_bloom = block_bloom(out.receipts);
    if (out.logs_bloom != h.logs_bloom) return fail(BlockFailure{BlockError::kBadLogsBloom, {}, {}, {}});
    out.state_root = state_root(state);
    if (out.state_root != h.state_root) return fail(BlockFailure{BlockError::kBadStateRoot, {}, {}, {}});
    return out;
}

AppliedTransactions apply_candidates(State& state, const Header& header, std::span<const Transaction> candidates,
                                     const ChainConfig& config, const BlockHashSource* block_hashes) {
    const BlockEnv env = block_env(header, config, block_hashes);
    AppliedTransactions out;
    for (const Transaction& tx : candidates) {
        if (!check_transaction(tx, config.chain_id)) continue;
        auto sender = SenderCache::global().recover(tx, transaction_hash(tx));
        if (!sender) continue;
        const int64_t gas_left = static_cast<int64_t>(header.gas_limit - std::min(header.gas_limit, out.gas_used));
        auto r = transition(state, env, tx, *sender, gas_left);
        if (!r) continue;
        out.gas_used += r->gas_used;
        out.blob_gas_used += r->blob_gas_used;
        Receipt receipt = std::move(r->receipt);
        receipt.cumulative_gas_used = out.gas_used;
        out.receipts.push_back(std::move(receipt));
        out.included.push_back(tx);
    }
    return out;
}

}  // namespace swarm::chain
