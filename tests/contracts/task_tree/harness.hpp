#pragma once
/// A one-contract chain for task-tree tests: chain::State with the token and the task tree installed as the
/// genesis installer would (token minter = the task tree), reports sent as transactions through
/// chain::transition() (journaled state, real reverts, EIP-2929 gas), views run as calls on a checkpoint that
/// is then reverted. After every transaction the harness checks token conservation:
///   sum of robot balances + the task tree's token balance == total supply,
///   the task tree's token balance == outstandingDeposits() == sum over reports of their deposits,
///   change of supply == sum of Reward amounts + change of outstanding deposits.

#include <gtest/gtest.h>

#include <map>
#include <string>
#include <vector>

#include "chain/execution/host.hpp"
#include "chain/execution/transition.hpp"
#include "chain/state/state_root.hpp"
#include "contracts/task_tree/grf.hpp"
#include "contracts/task_tree/task_tree.hpp"
#include "contracts/token/token.hpp"
#include "vm/abi/revert.hpp"
#include "vm/native/abi_types.hpp"

namespace swarm::contracts::task_tree::testing {

using vm::native::Int256;

/// A signed 256-bit amount as a long double (test arithmetic only).
inline long double to_ld(const uint256& v) {
    long double r = 0;
    for (int i = 3; i >= 0; --i) r = r * 18446744073709551616.0L + static_cast<long double>(v.w[i]);
    return r;
}
inline long double to_ld(const Int256& v) {
    return v.is_negative() ? -to_ld(-v.bits) : to_ld(v.bits);
}

inline Address robot_address(uint64_t i) {
    Address a;
    a.bytes[0] = 0xab;
    for (int k = 0; k < 8; ++k) a.bytes[19 - k] = static_cast<uint8_t>((i + 1) >> (8 * k));
    return a;
}

struct RewardEvent {
    uint64_t report = 0;
    Address robot;
    Int256 amount;
};

struct Submission {
    bool ok = false;
    std::string reason;  ///< revert reason when !ok
    uint64_t id = 0;
    uint64_t gas = 0;
    std::vector<RewardEvent> rewards;
    std::vector<std::pair<uint64_t, Point>> confirmed;
    std::vector<uint64_t> removed;
};

struct ReportView {
    Address robot;
    int64_t x = 0, y = 0;
    uint8_t task = 0;
    uint256 deposit;
    Int256 reward;
    uint8_t status = 0;
    uint64_t block_number = 0;
};

class Harness {
  public:
    /// Robots robot_address(0..n-1) with the given balances.
    Harness(const TaskTreeParams& params, const std::vector<uint256>& balances) : params_(params) {
        EXPECT_TRUE(token::register_token(registry_));
        EXPECT_TRUE(register_task_tree(registry_));
        token::TokenGenesis g;
        g.minter = tree_;
        for (size_t i = 0; i < balances.size(); ++i) {
            robots_.push_back(robot_address(i));
            if (balances[i]) g.holders.emplace_back(robots_.back(), balances[i]);
        }
        auto ts = token::genesis_storage(g);
        EXPECT_TRUE(ts);
        auto tt = genesis_storage(params);
        EXPECT_TRUE(tt) << (tt ? "" : to_string(tt.error()));
        state_.put_account(params.token, 1, {}, token::code(), ts ? *ts : std::map<uint256, uint256>{});
        state_.put_account(tree_, 1, {}, code(), tt ? *tt : std::map<uint256, uint256>{});
        env_.number = 1;
        env_.timestamp = 1000;
        env_.gas_limit = 30'000'000;
        env_.chain_id = uint256{1337};
        env_.natives = &registry_;
        last_supply_ = supply();
        last_outstanding_ = outstanding();
    }

    const std::vector<Address>& robots() const { return robots_; }
    const Address& tree() const { return tree_; }
    chain::State& state() { return state_; }
    int64_t block_number() const { return env_.number; }
    void next_block(int64_t n = 1) {
        env_.number += n;
        env_.timestamp += 2 * n;
    }
    /// Conservation is checked after every transaction unless switched off (for timing).
    bool check_every_tx = true;

    /// Sends submitReport(x, y, task) from `robot` as a transaction.
    Submission submit(const Address& robot, int64_t x, int64_t y, uint8_t task) {
        return submit_raw(robot, vm::native::abi_encode_call("submitReport(int256,int256,uint8)", Int256::from_int64(x),
                                                             Int256::from_int64(y), task));
    }

    Submission submit_raw(const Address& robot, const bytes& data) {
        chain::Transaction tx;
        tx.type = chain::TxType::kDynamicFee;
        tx.chain_id = 1337;
        const chain::Account* a = state_.find(robot);
        tx.nonce = a ? a->nonce : 0;
        tx.gas_limit = 29'000'000;
        tx.to = tree_;
        tx.data = data;
        auto r = chain::transition(state_, env_, tx, robot);
        Submission s;
        EXPECT_TRUE(r);
        if (!r) return s;
        s.gas = r->gas_used;
        s.ok = r->receipt.success;
        if (!s.ok) {
            auto reason = vm::decode_error_string(r->output);
            s.reason = reason ? *reason : "<no reason, status " + std::to_string(static_cast<int>(r->status)) + ">";
            return s;
        }
        s.id = load_be32(r->output.data()).w[0];
        const Hash reward_topic = keccak256(as_bytes("Reward(uint256,address,int256)"));
        const Hash confirmed_topic = keccak256(as_bytes("LandmarkConfirmed(uint256,int256,int256)"));
        const Hash removed_topic = keccak256(as_bytes("LandmarkRemoved(uint256)"));
        uint256 reward_sum;
        for (const chain::Log& l : r->receipt.logs) {
            if (l.address != tree_ || l.topics.empty()) continue;
            if (l.topics[0] == reward_topic) {
                RewardEvent e;
                e.report = load_be(l.topics[1].view()).w[0];
                e.robot = Address::from_view(l.topics[2].view().substr(12));
                e.amount = Int256{load_be32(l.data.data())};
                reward_sum += e.amount.bits;
                s.rewards.push_back(e);
            } else if (l.topics[0] == confirmed_topic) {
                const Int256 x{load_be32(l.data.data())}, y{load_be32(l.data.data() + 32)};
                s.confirmed.emplace_back(load_be(l.topics[1].view()).w[0],
                                         Point{static_cast<int64_t>(x.bits.w[0]), static_cast<int64_t>(y.bits.w[0])});
            } else if (l.topics[0] == removed_topic) {
                s.removed.push_back(load_be(l.topics[1].view()).w[0]);
            }
        }
        if (check_every_tx) {
            check_conservation();
            const uint256 sup = supply(), out = outstanding();
            // supply' - supply == sum(Reward) + (outstanding' - outstanding), modulo 2^256.
            EXPECT_EQ(sup - last_supply_, reward_sum + (out - last_outstanding_)) << "supply change not explained";
            last_supply_ = sup;
            last_outstanding_ = out;
        }
        return s;
    }

    /// A view call (state restored afterwards). Returns the output, or nullopt with the revert reason.
    std::optional<bytes> call(const bytes& data, std::string* reason = nullptr, int64_t* gas_used = nullptr) {
        const size_t cp = state_.checkpoint();
        vm::TxContext ctx;
        ctx.block_number = env_.number;
        ctx.timestamp = env_.timestamp;
        ctx.chain_id = env_.chain_id;
        ctx.gas_limit = env_.gas_limit;
        chain::ExecutionHost host(state_, ctx, nullptr, &registry_);
        vm::Message m;
        m.kind = vm::CallKind::call;
        m.gas = 100'000'000;
        m.recipient = tree_;
        m.code_address = tree_;
        m.sender = robots_.empty() ? Address{} : robots_[0];
        m.input = data;
        (void)state_.access_account(tree_);
        const vm::ExecResult r = host.call(m);
        state_.revert(cp);
        state_.finalize_transaction();
        if (gas_used) *gas_used = m.gas - r.gas_left;
        if (r.status != vm::StatusCode::success) {
            if (reason) {
                auto s = vm::decode_error_string(r.output);
                *reason = s ? *s : "<no reason>";
            }
            return std::nullopt;
        }
        return r.output;
    }

    // ---- direct storage reads (no execution) -------------------------------------------------------------
    uint256 token_balance(const Address& who) {
        StateReader s(state_, params_.token);
        return token::TokenStorage(s).balances[who].get();
    }
    uint256 supply() {
        StateReader s(state_, params_.token);
        return token::TokenStorage(s).total_supply.get();
    }
    /// outstandingDeposits(), slot 10 of the task tree.
    uint256 outstanding() { return state_.get_storage(tree_, uint256{10}); }
    uint64_t report_count() { return state_.get_storage(tree_, uint256{8}).w[0]; }

    ReportView report(uint64_t id) {
        auto out = call(vm::native::abi_encode_call("getReport(uint256)", uint256{id}));
        ReportView v;
        EXPECT_TRUE(out);
        if (!out) return v;
        std::tuple<Address, Int256, Int256, uint8_t, uint256, Int256, uint8_t, uint64_t> t;
        EXPECT_TRUE(vm::native::abi_decode(*out, t));
        v.robot = std::get<0>(t);
        v.x = static_cast<int64_t>(std::get<1>(t).bits.w[0]);
        v.y = static_cast<int64_t>(std::get<2>(t).bits.w[0]);
        v.task = std::get<3>(t);
        v.deposit = std::get<4>(t);
        v.reward = std::get<5>(t);
        v.status = std::get<6>(t);
        v.block_number = std::get<7>(t);
        return v;
    }

    struct Proposal {
        uint64_t id;
        Point centre;
        uint256 deposit;
    };
    std::vector<Proposal> proposals() {
        auto out = call(vm::native::abi_encode_call("proposals()"));
        std::vector<Proposal> ps;
        EXPECT_TRUE(out);
        if (!out) return ps;
        std::tuple<std::vector<uint256>, std::vector<Int256>, std::vector<Int256>, std::vector<uint256>> t;
        EXPECT_TRUE(vm::native::abi_decode(*out, t));
        for (size_t i = 0; i < std::get<0>(t).size(); ++i)
            ps.push_back(
                {std::get<0>(t)[i].w[0],
                 {static_cast<int64_t>(std::get<1>(t)[i].bits.w[0]), static_cast<int64_t>(std::get<2>(t)[i].bits.w[0])},
                 std::get<3>(t)[i]});
        return ps;
    }
    std::vector<std::pair<uint64_t, Point>> consensus_set() {
        auto out = call(vm::native::abi_encode_call("consensusSet()"));
        std::vector<std::pair<uint64_t, Point>> g;
        EXPECT_TRUE(out);
        if (!out) return g;
        std::tuple<std::vector<uint256>, std::vector<Int256>, std::vector<Int256>> t;
        EXPECT_TRUE(vm::native::abi_decode(*out, t));
        for (size_t i = 0; i < std::get<0>(t).size(); ++i)
            g.emplace_back(std::get<0>(t)[i].w[0], Point{static_cast<int64_t>(std::get<1>(t)[i].bits.w[0]),
                                                         static_cast<int64_t>(std::get<2>(t)[i].bits.w[0])});
        return g;
    }
    std::vector<uint64_t> cluster_of(uint8_t node, uint64_t id) {
        auto out = call(vm::native::abi_encode_call("clusterOf(uint8,uint256)", node, uint256{id}));
        std::vector<uint64_t> m;
        EXPECT_TRUE(out);
        if (!out) return m;
        std::tuple<std::vector<uint256>> t;
        EXPECT_TRUE(vm::native::abi_decode(*out, t));
        for (const auto& v : std::get<0>(t)) m.push_back(v.w[0]);
        return m;
    }

    /// Conservation: balances + deposits == supply; the tree's balance is exactly the outstanding deposits.
    void check_conservation() {
        uint256 sum;
        for (const Address& r : robots_) sum += token_balance(r);
        const uint256 held = token_balance(tree_);
        EXPECT_EQ(sum + held, supply()) << "balances + deposits != total supply";
        EXPECT_EQ(held, outstanding()) << "the task tree's balance is not the outstanding deposits";
        uint256 deposits;
        for (const Address& r : robots_) deposits += state_deposit_of(r);
        EXPECT_EQ(deposits, held) << "per-robot deposits do not add up";
    }

    /// depositsOf(robot) read from storage (mapping at slot 13).
    uint256 state_deposit_of(const Address& r) {
        StateReader s(state_, tree_);
        return vm::native::Mapping<Address, uint256>(s, uint256{13})[r].get();
    }

    Hash state_root() { return chain::state_root(state_); }
    /// keccak over the task tree's storage, slot by slot in key order.
    Hash storage_digest() {
        const chain::Account* a = state_.find(tree_);
        bytes b;
        if (a) {
            std::map<uint256, uint256> sorted;
            for (const auto& kv : a->storage) sorted[kv.first] = state_.get_storage(tree_, kv.first);
            for (const auto& [k, v] : sorted) {
                if (!v) continue;
                b.append(to_be_bytes(k));
                b.append(to_be_bytes(v));
            }
        }
        return keccak256(b);
    }

  private:
    class StateReader final : public vm::native::StorageBackend {
      public:
        StateReader(chain::State& s, const Address& a) : s_(s), a_(a) {}
        uint256 load(const uint256& slot) noexcept override { return s_.get_storage(a_, slot); }
        void store(const uint256&, const uint256&) noexcept override {}

      private:
        chain::State& s_;
        Address a_;
    };

    TaskTreeParams params_;
    vm::native::NativeRegistry registry_;
    chain::State state_;
    chain::BlockEnv env_;
    Address tree_ = default_task_tree_address();
    std::vector<Address> robots_;
    uint256 last_supply_, last_outstanding_;
};

}  // namespace swarm::contracts::task_tree::testing
