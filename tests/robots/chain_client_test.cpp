// ChainClient against the in-memory FakeNode: signing (EIP-1559 and EIP-155 legacy), report outcomes with the
// contract's report ids, node outages and restarts (no report lost, none sent as a second transaction), rejections,
// reverts, reorganisations (rewards re-read from the canonical chain), malicious attribution and the views.
#include <gtest/gtest.h>

#include <cmath>

#include "robots/client/chain_client.hpp"
#include "robots/client/task_tree_abi.hpp"
#include "tests/robots/fake_node.hpp"
#include "vm/abi/signature.hpp"

namespace swarm::robots {
namespace {

using testing::FakeNode;

PrivateKey key(std::string_view seed = "robot-0") { return PrivateKey::from_seed(seed); }

ReportRequest request(uint64_t id, int64_t x, int64_t y, Task task, Task chosen) {
    ReportRequest r;
    r.request_id = id;
    r.x_um = x;
    r.y_um = y;
    r.task = task;
    r.chosen_task = chosen;
    return r;
}

ChainClientConfig config(bool misreport = false) {
    ChainClientConfig c;
    c.misreport = misreport;
    c.resend_every_polls = 1;
    return c;
}

TEST(ChainClientTest, ConnectReadsChainIdNonceAndTokenScale) {
    FakeNode node(1234);
    ChainClient c(node, key(), config());
    ASSERT_TRUE(c.connect());
    EXPECT_TRUE(c.connected());
    EXPECT_EQ(c.next_nonce(), 0u);
    ChainClientConfig wrong = config();
    wrong.chain_id = 7;
    ChainClient w(node, key(), wrong);
    auto r = w.connect();
    ASSERT_FALSE(r);
    EXPECT_NE(r.error().message.find("1234"), std::string::npos);
}

TEST(ChainClientTest, ConnectFailsAsUnreachableWhileTheNodeIsDown) {
    FakeNode node;
    node.down = true;
    ChainClient c(node, key(), config());
    auto r = c.connect();
    ASSERT_FALSE(r);
    EXPECT_EQ(r.error().code, ClientError::kUnreachable);
    const ChainUpdate up = c.poll();
    EXPECT_FALSE(up.reachable);
    node.down = false;
    EXPECT_TRUE(c.poll().reachable);
    EXPECT_TRUE(c.connected());
}

TEST(ChainClientTest, IncludedReportComesBackWithTheContractsReportId) {
    FakeNode node;
    ChainClient c(node, key(), config());
    ASSERT_TRUE(c.connect());
    auto h = c.submit(request(1, 300'000, -400'000, Task::kLandmark, Task::kLandmark));
    ASSERT_TRUE(h);
    ASSERT_TRUE(node.last_tx());
    EXPECT_EQ(node.last_tx()->type, chain::TxType::kDynamicFee);
    EXPECT_EQ(*node.last_tx()->chain_id, 99u);
    EXPECT_EQ(node.last_tx()->to, task_tree::default_address());
    EXPECT_EQ(*chain::recover_sender(*node.last_tx()), key().address());
    EXPECT_TRUE(c.poll().outcomes.empty());  // still in the pool
    node.mine();
    const ChainUpdate up = c.poll();
    ASSERT_EQ(up.outcomes.size(), 1u);
    EXPECT_EQ(up.outcomes[0].request_id, 1u);
    EXPECT_EQ(up.outcomes[0].status, ReportStatus::kIncluded);
    EXPECT_EQ(up.outcomes[0].report_id, 1u);
    ASSERT_EQ(node.reports().size(), 1u);
    EXPECT_EQ(node.reports()[0].x_um, 300'000);
    EXPECT_EQ(node.reports()[0].y_um, -400'000);
    EXPECT_EQ(node.reports()[0].task, 1);
    // The deposit's Reward event is this robot's, attributed to the chosen arm, in tokens (18 decimals).
    ASSERT_EQ(up.new_rewards.size(), 1u);
    EXPECT_EQ(up.new_rewards[0].report_id, 1u);
    EXPECT_DOUBLE_EQ(up.new_rewards[0].amount, -25e-18);
    EXPECT_EQ(up.new_rewards[0].chosen_task, Task::kLandmark);
    EXPECT_EQ(up.new_rewards[0].report_status, 1);
    EXPECT_TRUE(c.poll().outcomes.empty());  // delivered once
    EXPECT_EQ(c.next_nonce(), 1u);
}

TEST(ChainClientTest, LegacyTransactionsCarryEip155ReplayProtection) {
    FakeNode node;
    ChainClientConfig cfg = config();
    cfg.eip1559 = false;
    ChainClient c(node, key(), cfg);
    ASSERT_TRUE(c.connect());
    ASSERT_TRUE(c.submit(request(1, 1, 2, Task::kFreeSpace, Task::kFreeSpace)));
    ASSERT_TRUE(node.last_tx());
    EXPECT_EQ(node.last_tx()->type, chain::TxType::kLegacy);
    EXPECT_EQ(node.last_tx()->chain_id, std::optional<uint64_t>(99));
    node.mine();
    EXPECT_EQ(c.poll().outcomes.at(0).status, ReportStatus::kIncluded);
}

TEST(ChainClientTest, AReportSubmittedWhileTheNodeIsDownIsSentOnceItIsBack) {
    FakeNode node;
    ChainClient c(node, key(), config());
    ASSERT_TRUE(c.connect());
    node.down = true;
    ASSERT_TRUE(c.submit(request(1, 10, 20, Task::kLandmark, Task::kLandmark)));
    for (int i = 0; i < 3; ++i) EXPECT_FALSE(c.poll().reachable);
    EXPECT_EQ(c.pending_reports(), 1u);
    node.down = false;
    const ChainUpdate back = c.poll();
    EXPECT_TRUE(back.reachable);
    EXPECT_TRUE(back.reconnected);
    node.mine();
    const ChainUpdate up = c.poll();
    ASSERT_EQ(up.outcomes.size(), 1u);
    EXPECT_EQ(up.outcomes[0].status, ReportStatus::kIncluded);
    EXPECT_EQ(node.reports().size(), 1u);
    EXPECT_EQ(node.offered().size(), 1u);  // one transaction, however often it was offered
    EXPECT_EQ(c.stats().transactions_signed, 1u);
}

TEST(ChainClientTest, ANodeRestartThatLostThePoolGetsTheSameTransactionAgain) {
    FakeNode node;
    ChainClient c(node, key(), config());
    ASSERT_TRUE(c.connect());
    ASSERT_TRUE(c.submit(request(1, 10, 20, Task::kLandmark, Task::kLandmark)));
    ASSERT_TRUE(c.submit(request(2, 30, 40, Task::kFreeSpace, Task::kFreeSpace)));
    EXPECT_EQ(node.offered().size(), 2u);
    // The node goes down and comes back with an empty pool.
    node.down = true;
    EXPECT_FALSE(c.poll().reachable);
    node.restart();
    node.down = false;
    EXPECT_TRUE(c.poll().reconnected);
    node.mine();
    ChainUpdate up = c.poll();
    ASSERT_EQ(up.outcomes.size(), 2u);
    EXPECT_EQ(node.reports().size(), 2u);
    EXPECT_EQ(node.offered().size(), 2u);
    EXPECT_EQ(node.included_count(), 2u);
    EXPECT_EQ(node.nonce_of(key().address()), 2u);
    EXPECT_GE(node.send_calls(), 4u);
    // A restart without losing anything changes nothing either.
    node.down = true;
    (void)c.poll();
    node.down = false;
    up = c.poll();
    EXPECT_TRUE(up.outcomes.empty());
    EXPECT_EQ(node.included_count(), 2u);
    EXPECT_EQ(c.next_nonce(), 2u);
}

TEST(ChainClientTest, ARejectedReportIsDroppedAndItsNonceReused) {
    FakeNode node;
    ChainClient c(node, key(), config());
    ASSERT_TRUE(c.connect());
    node.reject_with = "pool full";
    ASSERT_TRUE(c.submit(request(1, 10, 20, Task::kLandmark, Task::kLandmark)));
    const ChainUpdate up = c.poll();
    ASSERT_EQ(up.outcomes.size(), 1u);
    EXPECT_EQ(up.outcomes[0].status, ReportStatus::kDropped);
    EXPECT_EQ(c.next_nonce(), 0u);
    node.reject_with.reset();
    ASSERT_TRUE(c.submit(request(2, 10, 20, Task::kLandmark, Task::kLandmark)));
    EXPECT_EQ(node.last_tx()->nonce, 0u);
    node.mine();
    const ChainUpdate up2 = c.poll();
    ASSERT_EQ(up2.outcomes.size(), 1u);
    EXPECT_EQ(up2.outcomes[0].request_id, 2u);
    EXPECT_EQ(up2.outcomes[0].status, ReportStatus::kIncluded);
}

TEST(ChainClientTest, ARevertedReportIsDropped) {
    FakeNode node;
    ChainClient c(node, key(), config());
    ASSERT_TRUE(c.connect());
    node.revert_next = true;
    ASSERT_TRUE(c.submit(request(1, 10, 20, Task::kLandmark, Task::kLandmark)));
    node.mine();
    const ChainUpdate up = c.poll();
    ASSERT_EQ(up.outcomes.size(), 1u);
    EXPECT_EQ(up.outcomes[0].status, ReportStatus::kDropped);
    EXPECT_TRUE(node.reports().empty());
}

TEST(ChainClientTest, RewardsAreReReadFromTheCanonicalChainAfterAReorg) {
    FakeNode node;
    ChainClient c(node, key(), config());
    ASSERT_TRUE(c.connect());
    ASSERT_TRUE(c.submit(request(1, 10, 20, Task::kLandmark, Task::kLandmark)));
    node.mine();                                      // block 1: the report and its deposit
    (void)c.poll();
    const uint64_t settle = node.reward(1, 100, 3);  // block 2: won
    ChainUpdate up = c.poll();
    ASSERT_EQ(up.new_rewards.size(), 1u);
    EXPECT_EQ(up.new_rewards[0].block_number, settle);
    EXPECT_EQ(c.canonical_rewards().size(), 2u);
    // Block 2 is replaced by two blocks without the reward.
    node.reorg(1, 2, false);
    up = c.poll();
    EXPECT_TRUE(up.reorg);
    EXPECT_EQ(up.fork_block, 1u);
    EXPECT_TRUE(up.rewards_rewritten);
    ASSERT_EQ(c.canonical_rewards().size(), 1u);  // only the deposit of block 1 is canonical
    EXPECT_EQ(c.stats().reorgs, 1u);
    // The new branch pays it in another block.
    const uint64_t again = node.reward(1, 120, 3);
    up = c.poll();
    ASSERT_EQ(up.new_rewards.size(), 1u);
    EXPECT_EQ(up.new_rewards[0].block_number, again);
    EXPECT_DOUBLE_EQ(up.new_rewards[0].amount, 120e-18);
    EXPECT_EQ(c.canonical_rewards().size(), 2u);
}

TEST(ChainClientTest, AReorgThatRemovesTheReportsBlockFollowsItIntoTheNewBlock) {
    FakeNode node;
    ChainClient c(node, key(), config());
    ASSERT_TRUE(c.connect());
    ASSERT_TRUE(c.submit(request(1, 10, 20, Task::kLandmark, Task::kLandmark)));
    node.mine();
    ASSERT_EQ(c.poll().outcomes.size(), 1u);
    node.reorg(0, 2, true);  // the report's block is gone; the transaction is re-included in block 1 again
    ChainUpdate up = c.poll();
    EXPECT_TRUE(up.reorg);
    EXPECT_TRUE(up.outcomes.empty());  // its outcome was delivered already
    EXPECT_EQ(node.reports().size(), 1u);
    EXPECT_EQ(node.offered().size(), 1u);
    ASSERT_EQ(c.canonical_rewards().size(), 1u);  // the deposit, read again from the new block
    EXPECT_EQ(c.canonical_rewards()[0].block_number, 1u);
}

TEST(ChainClientTest, AMaliciousRobotsRewardsGoToTheArmItChose) {
    FakeNode node;
    ChainClient c(node, key(), config(true));
    ASSERT_TRUE(c.connect());
    // It explored free space and reports the place as a landmark.
    ASSERT_TRUE(c.submit(request(1, 10, 20, Task::kLandmark, Task::kFreeSpace)));
    node.mine();
    ChainUpdate up = c.poll();
    ASSERT_EQ(up.new_rewards.size(), 1u);
    EXPECT_EQ(up.new_rewards[0].chosen_task, Task::kFreeSpace);
    EXPECT_EQ(node.reports().at(0).task, 1);
    // A fresh client (no memory of the request) attributes through getReport and the swap.
    ChainClient fresh(node, key(), config(true));
    ASSERT_TRUE(fresh.connect());
    up = fresh.poll();
    ASSERT_EQ(up.new_rewards.size(), 1u);
    EXPECT_EQ(up.new_rewards[0].chosen_task, Task::kFreeSpace);
}

TEST(ChainClientTest, OtherRobotsRewardsAreNotOurs) {
    FakeNode node;
    ChainClient other(node, key("robot-1"), config());
    ASSERT_TRUE(other.connect());
    ASSERT_TRUE(other.submit(request(1, 10, 20, Task::kLandmark, Task::kLandmark)));
    node.mine();
    ChainClient c(node, key(), config());
    ASSERT_TRUE(c.connect());
    const ChainUpdate up = c.poll();
    EXPECT_TRUE(up.new_rewards.empty());
    // ... but its free-space reports and confirmed landmarks grow everyone's GRF.
    ASSERT_TRUE(other.submit(request(2, 500'000, 600'000, Task::kFreeSpace, Task::kFreeSpace)));
    node.mine();
    node.confirm_landmark(1, 1'000'000, 1'500'000);
    const ChainUpdate up2 = c.poll();
    EXPECT_EQ(up2.landmarks_confirmed, 1u);
    ASSERT_EQ(up2.new_grf_points.size(), 2u);
    EXPECT_DOUBLE_EQ(up2.new_grf_points[0].x_m, 1.0);  // the confirmation (logs are read first)
    EXPECT_DOUBLE_EQ(up2.new_grf_points[1].x_m, 0.5);  // the free-space report
}

TEST(ChainClientTest, ViewsReachTheAccessors) {
    FakeNode node;
    ChainClient c(node, key(), config());
    node.balances[key().address()] = 7;
    node.proposals = {{100'000, 200'000}};
    node.consensus = {{-300'000, 400'000}, {1, 2}};
    ASSERT_TRUE(c.connect());
    EXPECT_TRUE(std::isnan(c.balance()));
    (void)c.poll();
    EXPECT_DOUBLE_EQ(c.balance(), 7e-18);
    ASSERT_EQ(c.proposals().size(), 1u);
    EXPECT_DOUBLE_EQ(c.proposals()[0].centre.x_m, 0.1);
    EXPECT_TRUE(c.proposals()[0].landmark);
    ASSERT_EQ(c.consensus().size(), 2u);
    EXPECT_DOUBLE_EQ(c.consensus()[0].x_m, -0.3);
}

TEST(ChainClientTest, StatusChangesOfPendingReportsAreNoticed) {
    FakeNode node;
    ChainClientConfig cfg = config();
    cfg.status_every_polls = 1;
    ChainClient c(node, key(), cfg);
    ASSERT_TRUE(c.connect());
    ASSERT_TRUE(c.submit(request(1, 10, 20, Task::kLandmark, Task::kLandmark)));
    node.mine();
    (void)c.poll();
    ASSERT_EQ(c.canonical_rewards().at(0).report_status, 1);
    // Settled without a further Reward event (a lost report keeps its deposit burned).
    (void)node.reward(1, 0, 4);
    const ChainUpdate up = c.poll();
    EXPECT_TRUE(up.statuses_changed);
    EXPECT_EQ(c.canonical_rewards().at(0).report_status, 4);
}

TEST(TaskTreeAbiTest, SubmitReportUsesTheFixedSignature) {
    const bytes data = task_tree::encode_submit_report(-5, 7, 2);
    ASSERT_EQ(data.size(), 4u + 3 * 32);
    const vm::Selector s = vm::selector("submitReport(int256,int256,uint8)");
    EXPECT_TRUE(std::equal(s.begin(), s.end(), data.begin()));
    EXPECT_EQ(data[4], 0xff);  // -5 sign-extended
    EXPECT_EQ(data[4 + 31], 0xfb);
    EXPECT_EQ(data[4 + 32 + 31], 7);
    EXPECT_EQ(data[4 + 64 + 31], 2);
}

TEST(TaskTreeAbiTest, SignedWordsConvert) {
    EXPECT_EQ(task_tree::int256_to_int64(uint256{5}), 5);
    EXPECT_EQ(task_tree::int256_to_int64(-uint256{5}), -5);
    EXPECT_EQ(task_tree::int256_to_int64(uint256{0, 1, 0, 0}), std::nullopt);
    EXPECT_EQ(task_tree::int256_to_int64(uint256{1ull << 63}), std::nullopt);
    EXPECT_DOUBLE_EQ(task_tree::int256_to_double(-uint256{1000}), -1000.0);
    EXPECT_DOUBLE_EQ(task_tree::int256_to_double(uint256{0, 1, 0, 0}), 18446744073709551616.0);
}

TEST(TaskTreeAbiTest, MalformedLogsAndReturnDataAreErrors) {
    LogEntry l;
    l.topics = {task_tree::reward_topic()};
    EXPECT_FALSE(task_tree::decode_reward(l));
    l.topics = {task_tree::reward_topic(), Hash{}, Hash{}};
    l.data = bytes(31, 0);
    EXPECT_FALSE(task_tree::decode_reward(l));
    EXPECT_FALSE(task_tree::decode_uint(bytes(31, 0)));
    EXPECT_FALSE(task_tree::decode_proposals(bytes(64, 0xff)));
    EXPECT_FALSE(task_tree::decode_get_report(bytes{}));
    EXPECT_EQ(task_tree::reward_topic(), vm::event_topic("Reward(uint256,address,int256)"));
}

TEST(RpcUrlTest, ParsesHostPortAndPath) {
    auto a = parse_http_url("http://127.0.0.1:8545");
    ASSERT_TRUE(a);
    EXPECT_EQ(a->host, "127.0.0.1");
    EXPECT_EQ(a->port, 8545);
    EXPECT_EQ(a->path, "/");
    auto b = parse_http_url("localhost:1/rpc");
    ASSERT_TRUE(b);
    EXPECT_EQ(b->path, "/rpc");
    EXPECT_FALSE(parse_http_url("https://x:1"));
    EXPECT_FALSE(parse_http_url("http://x"));
    EXPECT_FALSE(parse_http_url("http://x:0"));
    EXPECT_FALSE(parse_http_url("http://x:65536"));
}

TEST(NodeClientTest, TransportFailuresAndRpcErrorsAreTold) {
    FakeNode node;
    NodeClient n(node);
    node.down = true;
    auto a = n.block_number();
    ASSERT_FALSE(a);
    EXPECT_EQ(a.error().code, ClientError::kUnreachable);
    node.down = false;
    auto b = n.call(Address{}, bytes{});
    ASSERT_FALSE(b);
    EXPECT_EQ(b.error().code, ClientError::kReverted);
    EXPECT_EQ(b.error().rpc_code, 3);
    auto c = n.send_raw_transaction(bytes{0x01});
    ASSERT_FALSE(c);
    EXPECT_EQ(c.error().code, ClientError::kRpcError);
    EXPECT_EQ(to_string(c.error()), "rpc error -32000: bad transaction");
}

/// A transport that answers garbage.
class GarbageTransport final : public RpcTransport {
  public:
    std::string answer;
    Result<std::string> post(std::string_view) override { return answer; }
};

TEST(NodeClientTest, MalformedAnswersAreBadResponses) {
    GarbageTransport t;
    NodeClient n(t);
    for (const char* answer : {"", "[]", "{\"result\":\"0xzz\"}", "{\"result\":5}", "{}", "{\"result\":\"0x\"}"}) {
        t.answer = answer;
        auto r = n.block_number();
        ASSERT_FALSE(r) << answer;
        EXPECT_EQ(r.error().code, ClientError::kBadResponse) << answer;
    }
    t.answer = R"({"result":{"number":"0x1"}})";
    EXPECT_FALSE(n.latest_block());
    t.answer = R"({"result":[{"address":"0x01"}]})";
    EXPECT_FALSE(n.get_logs({}));
}

}  // namespace
}  // namespace swarm::robots
