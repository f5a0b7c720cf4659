// Crash safety of the chain database: a child process imports a prepared chain into a LevelDB datadir and is
// killed with SIGKILL at random moments (mid-execution, mid-batch, between batches); after every kill the
// datadir reopens at a consistent head (a prefix of the chain, at least every block the child reported as
// committed), whose persisted state matches the head's state root, and importing carries on from there.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include "chain/blockchain/blockchain.hpp"
#include "chain/state/state_root.hpp"
#include "chain/storage/chain_store.hpp"

namespace {

using namespace swarm;
using namespace swarm::chain;
namespace fs = std::filesystem;

constexpr uint64_t kChainId = 1337;
constexpr size_t kBlocks = 80;

/// slot[calldata[0..32]] = (slot + 1) % 3: creates, modifies and deletes storage slots.
const bytes kCounterCode = *from_hex("600035805460010160039006905500");

class CrashSafetyTest : public ::testing::Test {
  protected:
    CrashSafetyTest() {
        for (const char* seed : {"crash-signer-a", "crash-signer-b", "crash-signer-c"})
            signers.push_back(PrivateKey::from_seed(seed));
        std::sort(signers.begin(), signers.end(),
                  [](const PrivateKey& a, const PrivateKey& b) { return a.address() < b.address(); });
        for (int i = 0; i < 4; ++i) senders.push_back(PrivateKey::from_seed("crash-sender-" + std::to_string(i)));
        genesis.config.chain_id = kChainId;
        genesis.config.clique.period = 1;
        genesis.timestamp = 1000;
        for (const auto& k : signers) genesis.signers.push_back(k.address());
        for (const auto& k : senders) genesis.alloc[k.address()].balance = uint256{1'000'000'000'000ULL};
        counter.bytes[19] = 0xcc;
        genesis.alloc[counter].code = kCounterCode;
        dir = fs::temp_directory_path() / ("swarm-crash-test-" + std::to_string(::getpid()));
        fs::remove_all(dir);
        build_reference_chain();
    }
    ~CrashSafetyTest() override { fs::remove_all(dir); }

    Transaction tx(size_t sender, uint64_t nonce, uint64_t salt) const {
        Transaction t;
        t.type = TxType::kDynamicFee;
        t.chain_id = kChainId;
        t.nonce = nonce;
        t.gas_limit = 100'000;
        if (salt % 3 == 0) {
            Address to;
            to.bytes[0] = 0xb0;
            to.bytes[19] = static_cast<uint8_t>(salt);  // new recipients appear as the chain grows
            t.to = to;
            t.value = uint256{1 + salt};
        } else {
            t.to = counter;
            t.data = bytes(32, 0);
            t.data[31] = static_cast<uint8_t>(salt % 7);
        }
        EXPECT_TRUE(sign_transaction(t, senders[sender]).has_value());
        return t;
    }

    void build_reference_chain() {
        auto bc = Blockchain::open(genesis);
        ASSERT_TRUE(bc.has_value());
        std::vector<uint64_t> nonces(senders.size(), 0);
        for (size_t n = 1; n <= kBlocks; ++n) {
            std::vector<Transaction> txs;
            for (size_t s = 0; s < senders.size(); ++s)
                for (int k = 0; k < 3; ++k)
                    txs.push_back(tx(s, nonces[s]++, n * 13 + s * 5 + static_cast<uint64_t>(k)));
            const Header head = (*bc)->head();
            auto b = (*bc)->build_block(txs, head.timestamp + 1, signers[n % signers.size()]);
            ASSERT_TRUE(b.has_value());
            ASSERT_EQ(b->transactions.size(), txs.size());
            ASSERT_TRUE((*bc)->import_block(*b).has_value());
            chain.push_back(*b);
        }
    }

    /// The child: imports chain[head+1 ..] into the datadir, writing each committed number to `fd`; never
    /// returns (the parent kills it, or it waits to be killed once done).
    [[noreturn]] void child(int fd) {
        auto store = ChainStore::open(dir.string());
        if (!store) _exit(3);
        auto bc = Blockchain::open(genesis, store->get());
        if (!bc) _exit(4);
        for (uint64_t n = (*bc)->head().number + 1; n <= kBlocks; ++n) {
            if (!(*bc)->import_block(chain[n - 1])) _exit(5);
            const uint64_t reported = n;
            if (::write(fd, &reported, sizeof reported) != sizeof reported) _exit(6);
        }
        for (;;) ::pause();
    }

    /// Reopens the datadir and checks it: returns the head number.
    uint64_t verify_reopen(uint64_t at_least) {
        auto store = ChainStore::open(dir.string());
        EXPECT_TRUE(store.has_value());
        if (!store) return 0;
        // Blockchain::open refuses a persisted state whose root differs from the head's state root.
        auto bc = Blockchain::open(genesis, store->get());
        EXPECT_TRUE(bc.has_value()) << (bc ? "" : bc.error().message);
        if (!bc) return 0;
        const Header head = (*bc)->head();
        EXPECT_GE(head.number, at_least) << "a committed block was lost";
        EXPECT_LE(head.number, kBlocks);
        if (head.number > 0) {
            EXPECT_EQ(head.hash(), chain[head.number - 1].hash()) << "the head is not on the imported chain";
            EXPECT_EQ(state_root(*(*bc)->head_state()), chain[head.number - 1].header.state_root);
            for (const Transaction& t : chain[head.number - 1].transactions)
                EXPECT_TRUE((*bc)->tx_lookup(transaction_hash(t)).has_value());
        }
        for (uint64_t n = 1; n <= head.number; ++n) {
            auto b = (*bc)->block_by_number(n);
            EXPECT_TRUE(b.has_value() && b->hash() == chain[n - 1].hash()) << "block " << n;
        }
        return head.number;
    }

    std::vector<PrivateKey> signers;
    std::vector<PrivateKey> senders;
    Address counter;
    Genesis genesis;
    std::vector<Block> chain;
    fs::path dir;
};

TEST_F(CrashSafetyTest, SigkillAtRandomMomentsNeverLosesOrCorruptsTheHead) {
    ASSERT_EQ(chain.size(), kBlocks);
    std::mt19937_64 rng(20260214);
    uint64_t head = 0;
    int kills = 0;
    while (head < kBlocks && kills < 12) {
        int fds[2];
        ASSERT_EQ(::pipe(fds), 0);
        std::fflush(nullptr);
        const pid_t pid = ::fork();
        ASSERT_GE(pid, 0);
        if (pid == 0) {
            ::close(fds[0]);
            child(fds[1]);
        }
        ::close(fds[1]);
        // Kill after a random number of further commits, then a random extra spin so the kill lands anywhere
        // inside the next block's execution or write.
        const uint64_t target = std::min<uint64_t>(kBlocks, head + 1 + rng() % 12);
        uint64_t reported = head;
        while (reported < target) {
            uint64_t n = 0;
            const ssize_t got = ::read(fds[0], &n, sizeof n);
            if (got != sizeof n) break;
            reported = n;
        }
        const auto spin_until = std::chrono::steady_clock::now() + std::chrono::microseconds(rng() % 3000);
        while (std::chrono::steady_clock::now() < spin_until) {
        }
        ::kill(pid, SIGKILL);
        int status = 0;
        ASSERT_EQ(::waitpid(pid, &status, 0), pid);
        ::close(fds[0]);
        ASSERT_TRUE(WIFSIGNALED(status)) << "the child failed with exit code " << WEXITSTATUS(status);
        ++kills;
        head = verify_reopen(reported);
        std::printf("kill %d: child reported block %llu, reopened at head %llu\n", kills,
                    static_cast<unsigned long long>(reported), static_cast<unsigned long long>(head));
        ASSERT_FALSE(HasFatalFailure());
    }
    EXPECT_GE(kills, 5);
    // Whatever the kills left behind, importing the rest completes the chain.
    {
        auto store = ChainStore::open(dir.string());
        ASSERT_TRUE(store.has_value());
        auto bc = Blockchain::open(genesis, store->get());
        ASSERT_TRUE(bc.has_value());
        for (uint64_t n = (*bc)->head().number + 1; n <= kBlocks; ++n)
            ASSERT_TRUE((*bc)->import_block(chain[n - 1]).has_value()) << "block " << n;
        EXPECT_EQ((*bc)->head().hash(), chain.back().hash());
    }
    EXPECT_EQ(verify_reopen(kBlocks), kBlocks);
}

}  // namespace
