#include "chain/rpc/call.hpp"

#include <algorithm>
#include <map>
#include <memory>

#include "chain/block/execute.hpp"
#include "chain/execution/transition.hpp"

namespace swarm::chain::rpc {

namespace {

/// BLOCKHASH for a call executing in the head block's environment: the 256 canonical blocks below it.
class CanonicalHashes final : public BlockHashSource {
  public:
    CanonicalHashes(const Blockchain& chain, uint64_t current) noexcept : chain_(chain), current_(current) {}
    Hash block_hash(int64_t number) const noexcept override {
        if (number < 0) return {};
        const auto n = static_cast<uint64_t>(number);
        if (n >= current_ || n + 256 < current_) return {};
        auto b = chain_.block_by_number(n);
        return b ? b->hash() : Hash{};
    }

  private:
    const Blockchain& chain_;
    uint64_t current_;
};

Transaction make_transaction(const CallRequest& r, uint64_t chain_id, uint64_t nonce, uint64_t gas,
                             const uint256& base_fee) {
    Transaction tx;
    tx.chain_id = chain_id;
    tx.nonce = nonce;
    tx.gas_limit = gas;
    tx.to = r.to;
    tx.value = r.value;
    tx.data = r.data;
    tx.access_list = r.access_list;
    if (r.max_fee_per_gas || r.max_priority_fee_per_gas) {
        tx.type = TxType::kDynamicFee;
        tx.max_priority_fee_per_gas = r.max_priority_fee_per_gas.value_or(uint256{});
        tx.max_fee_per_gas = r.max_fee_per_gas.value_or(base_fee + tx.max_priority_fee_per_gas);
    } else {
        tx.type = r.access_list.empty() ? TxType::kLegacy : TxType::kAccessList;
        tx.max_fee_per_gas = r.gas_price.value_or(uint256{});
        tx.max_priority_fee_per_gas = tx.max_fee_per_gas;
    }
    return tx;
}

/// The head state as the committed store of a call's scratch State: the call then copies only the accounts
/// and slots it touches, not the whole state (the task tree's storage grows with every report, and robots
/// make several calls per block). The head state is immutable and read-only here, so concurrent calls may
/// share it.
class HeadReader final : public StateReader {
  public:
    explicit HeadReader(std::shared_ptr<const State> head) : head_(std::move(head)) {}

    std::optional<AccountData> read_account(const Address& addr) const noexcept override {
        const Account* acc = head_->find(addr);
        if (acc == nullptr) return std::nullopt;
        codes_.emplace(acc->code_hash, acc->code);
        // Over-approximates (an entry may hold zero): then slots are read here, which returns the right value.
        return AccountData{acc->nonce, acc->balance, acc->code_hash, !acc->storage.empty()};
    }
    uint256 read_storage(const Address& addr, const uint256& key) const noexcept override {
        return head_->get_storage(addr, key);
    }
    std::shared_ptr<const bytes> read_code(const Hash& code_hash) const noexcept override {
        const auto it = codes_.find(code_hash);
        return it != codes_.end() ? it->second : std::make_shared<const bytes>();
    }

  private:
    std::shared_ptr<const State> head_;
    /// Code of the accounts read so far, by hash (State asks for an account's code right after the account).
    mutable std::map<Hash, std::shared_ptr<const bytes>> codes_;
};

}  // namespace

Result<CallOutcome, std::string> call(const Blockchain& chain, const CallRequest& request,
                                      std::optional<uint64_t> gas_limit) {
    const Header head = chain.head();
    const CanonicalHashes hashes(chain, head.number);
    BlockEnv env = block_env(head, chain.config(), &hashes);
    const bool priced = (request.gas_price && *request.gas_price) ||
                        (request.max_fee_per_gas && *request.max_fee_per_gas) ||
                        (request.max_priority_fee_per_gas && *request.max_priority_fee_per_gas);
    // geth's NoBaseFee for calls: an unpriced call runs with a zero base fee, so it needs no funds for gas.
    if (!priced) env.base_fee = uint256{};

    const HeadReader reader(chain.head_state());
    State state(&reader);
    const Address from = request.from.value_or(Address{});
    const Account* acc = state.find(from);
    const uint64_t nonce = acc != nullptr ? acc->nonce : 0;
    // geth caps call gas (RPCGasCap); here the cap is the block gas limit, the most a transaction can use.
    const uint64_t gas = std::min(gas_limit.value_or(request.gas.value_or(head.gas_limit)), head.gas_limit);
    const Transaction tx = make_transaction(request, chain.config().chain_id, nonce, gas, env.base_fee);

    auto r = transition(state, env, tx, from);
    if (!r) return fail(std::string(to_string(r.error())));
    CallOutcome out;
    out.status = r->status;
    out.output = std::move(r->output);
    out.gas_used = r->gas_used;
    return out;
}

Result<uint64_t, EstimateFailure> estimate_gas(const Blockchain& chain, const CallRequest& request) {
    const uint64_t block_gas = chain.head().gas_limit;
    const uint64_t allowance = std::min(request.gas.value_or(block_gas), block_gas);
    auto top = call(chain, request, allowance);
    if (!top) return fail(EstimateFailure{top.error(), false, {}});
    if (top->status == vm::StatusCode::revert) return fail(EstimateFailure{"execution reverted", true, top->output});
    if (top->status != vm::StatusCode::success)
        return fail(EstimateFailure{"gas required exceeds allowance (" + std::to_string(allowance) + ")", false, {}});

    // Invariant: `hi` succeeds, `lo` fails (or is below the intrinsic gas). Refunds and the 63/64 rule
    // (EIP-150) make gas_used a lower bound only (the limit must cover the gas before
    // the refund), so search rather than return it; gas_used - 1 always fails.
    uint64_t hi = allowance;
    uint64_t lo = top->gas_used > 0 ? top->gas_used - 1 : 0;
    if (lo < 20999) lo = 20999;
    if (lo >= hi) return hi;
    while (lo + 1 < hi) {
        const uint64_t mid = lo + (hi - lo) / 2;
        auto r = call(chain, request, mid);
        if (r && r->status == vm::StatusCode::success)
            hi = mid;
        else
            lo = mid;
    }
    return hi;
}

}  // namespace swarm::chain::rpc
