#include "chain/state/slot_map.hpp"

#include <gtest/gtest.h>

#include <map>
#include <random>
#include <vector>

namespace {

using namespace swarm;
using namespace swarm::chain;

std::map<uint256, StorageSlot> contents(const SlotMap& m) {
    std::map<uint256, StorageSlot> out;
    uint256 prev;
    bool first = true;
    for (const auto& [k, v] : m) {
        EXPECT_TRUE(first || prev < k) << "iteration is in strictly increasing key order";
        prev = k;
        first = false;
        out[k] = v;
    }
    return out;
}

TEST(SlotMap, EmptyMapFindsNothing) {
    SlotMap m;
    EXPECT_TRUE(m.empty());
    EXPECT_EQ(m.find(uint256{1}), m.end());
    EXPECT_EQ(m.get(uint256{1}), nullptr);
    EXPECT_EQ(m.begin(), m.end());
}

TEST(SlotMap, EmplaceKeepsAnExistingSlotAndIndexInsertsZero) {
    SlotMap m;
    m.emplace(uint256{5}, StorageSlot{uint256{1}, uint256{2}});
    EXPECT_EQ(m.emplace(uint256{5}, StorageSlot{uint256{9}, uint256{9}}), (StorageSlot{uint256{1}, uint256{2}}));
    EXPECT_EQ(m[uint256{6}], StorageSlot{});
    EXPECT_EQ(m.size(), 2u);
    m[uint256{6}].current = uint256{3};
    ASSERT_NE(m.get(uint256{6}), nullptr);
    EXPECT_EQ(m.get(uint256{6})->current, uint256{3});
}

// Random inserts and writes in many leaves, against std::map; with copies taken along the way that must
// keep their contents whatever is later written to the original or to another copy.
TEST(SlotMap, MatchesStdMapAndCopiesAreIndependent) {
    std::mt19937_64 rng(11);
    SlotMap m;
    std::map<uint256, StorageSlot> ref;
    std::vector<std::pair<SlotMap, std::map<uint256, StorageSlot>>> snapshots;
    for (int step = 0; step < 20000; ++step) {
        // Keys from a small range (so writes hit existing slots) and from anywhere (so leaves split).
        const uint256 key = (step % 3 == 0) ? uint256{rng()} : uint256{rng() % 3000};
        const StorageSlot slot{uint256{rng()}, uint256{static_cast<uint64_t>(step)}};
        if (rng() % 2 == 0) {
            m[key] = slot;
            ref[key] = slot;
        } else {
            m.emplace(key, slot);
            ref.emplace(key, slot);
        }
        if (step % 2500 == 0) snapshots.emplace_back(m, ref);
        if (step % 4000 == 1000 && !snapshots.empty()) {
            // Write into an old copy: neither the original nor other copies may see it.
            auto& [copy, copy_ref] = snapshots.front();
            for (int i = 0; i < 200; ++i) {
                const uint256 k{rng() % 3000};
                copy[k].current = uint256{7};
                copy_ref[k].current = uint256{7};
            }
        }
    }
    EXPECT_EQ(m.size(), ref.size());
    EXPECT_EQ(contents(m), ref);
    for (const auto& [k, v] : ref) {
        auto it = m.find(k);
        ASSERT_NE(it, m.end());
        EXPECT_EQ(it->first, k);
        EXPECT_EQ(it->second, v);
    }
    EXPECT_EQ(m.find(uint256{1} << 200), m.end());
    for (const auto& [copy, copy_ref] : snapshots) {
        EXPECT_EQ(copy.size(), copy_ref.size());
        EXPECT_EQ(contents(copy), copy_ref);
    }
}

TEST(SlotMap, KeysBelowEveryLeafGoToTheFirstLeaf) {
    SlotMap m;
    for (uint64_t k = 1000; k > 0; --k) m[uint256{k}].current = uint256{k};
    EXPECT_EQ(m.size(), 1000u);
    uint64_t expect = 1;
    for (const auto& [k, v] : m) {
        EXPECT_EQ(k, uint256{expect});
        EXPECT_EQ(v.current, uint256{expect});
        ++expect;
    }
}

}  // namespace
