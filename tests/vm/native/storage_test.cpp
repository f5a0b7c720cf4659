#include "vm/native/storage.hpp"

#include <gtest/gtest.h>

#include "tests/vm/native/test_host.hpp"

namespace swarm::vm::native {
namespace {

using testing::addr;

uint256 slot_hex(std::string_view h) {
    return load_be(*from_hex(h));
}

// Expected slots were computed independently with js-sha3 (keccak256 over the hand-built preimage).
TEST(StorageTest, ValueSlotsAreTheDeclaredSlots) {
    MapStorage s;
    Value<uint256>(s, 3).set(42);
    EXPECT_EQ(s.slots().at(3), uint256{42});
    EXPECT_EQ(Value<uint256>(s, 3).get(), uint256{42});
}

TEST(StorageTest, MappingEntryIsKeccakOfPaddedKeyAndSlot) {
    MapStorage s;
    Mapping<Address, uint256> balances(s, 0);
    balances[addr(1)].set(7);
    const uint256 expected = slot_hex("ada5013122d395ba3c54772283fb069b10426056ef8ca54750cb9bb552a59e7d");
    EXPECT_EQ(balances.entry_slot(addr(1)), expected);
    EXPECT_EQ(s.slots().at(expected), uint256{7});
}

TEST(StorageTest, NestedMappingHashesTwice) {
    MapStorage s;
    Mapping<Address, Mapping<Address, uint256>> allowances(s, 1);
    allowances[addr(1)][addr(2)].set(9);
    const uint256 expected = slot_hex("58e76cff22dd72278c8f84685a17f449f02ff85d2e9a03f82022b6f395640860");
    EXPECT_EQ(s.slots().at(expected), uint256{9});
}

TEST(StorageTest, StringKeysAreUnpaddedAndSignedKeysSignExtended) {
    MapStorage s;
    Mapping<std::string, uint256> by_name(s, 7);
    EXPECT_EQ(by_name.entry_slot("abc"), slot_hex("f065990894bc36dbe3cc1442956adcfc9200268c55f326ecb7abd295e52769b8"));
    Mapping<Int256, uint256> by_int(s, 2);
    EXPECT_EQ(by_int.entry_slot(Int256::from_int64(-1)),
              slot_hex("38b5b2ceac7637132d27514ffcf440b705287635075af7b8bd5adcaa6a4cc5bb"));
    Mapping<int8_t, uint256> by_i8(s, 2);
    EXPECT_EQ(by_i8.entry_slot(-1), by_int.entry_slot(Int256::from_int64(-1)));
}

TEST(StorageTest, DynamicArrayDataStartsAtKeccakOfSlot) {
    MapStorage s;
    Array<uint256> a(s, 0);
    a.push(11);
    a.push(22);
    const uint256 data = slot_hex("290decd9548b62a8d60345a988386fc84ba6bc95484008f6362f93160ef3e563");
    EXPECT_EQ(s.slots().at(0), uint256{2});
    EXPECT_EQ(s.slots().at(data), uint256{11});
    EXPECT_EQ(s.slots().at(data + 1), uint256{22});
    EXPECT_EQ(a.at(1).get(), uint256{22});
    EXPECT_TRUE(a.pop());
    EXPECT_EQ(a.length(), uint256{1});
    EXPECT_FALSE(s.slots().contains(data + 1));
}

TEST(StorageTest, SmallArrayElementsPackLikeSolc) {
    // uint64[] packs four to a slot, lower-order first: element 5 is slot data+1, bytes 8..15.
    MapStorage s;
    Array<uint64_t> a(s, 3);
    for (uint64_t i = 0; i < 6; ++i) a.push(i + 1);
    const uint256 data = slot_hex("c2575a0e9e593c00f959f8c92f12db2869c3395a3b0502d05e2516446f71f85b");
    EXPECT_EQ(s.slots().at(data), (uint256{4} << 192) | (uint256{3} << 128) | (uint256{2} << 64) | uint256{1});
    EXPECT_EQ(s.slots().at(data + 1), (uint256{6} << 64) | uint256{5});
    EXPECT_EQ(a.at(4).get(), 5u);
}

TEST(StorageTest, PackedValuesShareASlot) {
    // uint8 decimals; address minter; -> one slot, decimals in byte 0, the address in bytes 1..20.
    MapStorage s;
    Value<uint8_t> decimals(s, 5, 0);
    Value<Address> minter(s, 5, 1);
    decimals.set(18);
    minter.set(addr(0xabcdef));
    EXPECT_EQ(s.slots().at(5), (uint256{0xabcdef} << 8) | uint256{18});
    decimals.set(6);
    EXPECT_EQ(minter.get(), addr(0xabcdef));
    EXPECT_EQ(decimals.get(), 6);
    Value<int16_t> neg(s, 6, 30);
    neg.set(-2);
    EXPECT_EQ(s.slots().at(6), uint256{0xfffe} << 240);
    EXPECT_EQ(neg.get(), -2);
}

TEST(StorageTest, ShortAndLongStringsFollowSolidity) {
    MapStorage s;
    StorageString name(s, 3);
    name.set("Swarm");
    // "Swarm" high-aligned, 2*5 = 10 in the lowest byte.
    EXPECT_EQ(to_hex(to_be_bytes(s.slots().at(3))), "537761726d" + std::string(52, '0') + "0a");
    EXPECT_EQ(name.get(), "Swarm");
    const std::string long_text(40, 'x');
    name.set(long_text);
    EXPECT_EQ(s.slots().at(3), uint256{81});
    const uint256 data = slot_hex("c2575a0e9e593c00f959f8c92f12db2869c3395a3b0502d05e2516446f71f85b");
    EXPECT_TRUE(s.slots().contains(data));
    EXPECT_TRUE(s.slots().contains(data + 1));
    EXPECT_EQ(name.get(), long_text);
    EXPECT_EQ(name.size(), 40u);
    name.set("ok");  // back to short: the data slots are cleared
    EXPECT_FALSE(s.slots().contains(data));
    EXPECT_FALSE(s.slots().contains(data + 1));
    EXPECT_EQ(name.get(), "ok");
    StorageString exactly32(s, 9);
    exactly32.set(std::string(32, 'y'));
    EXPECT_EQ(s.slots().at(9), uint256{65});
    EXPECT_EQ(exactly32.get(), std::string(32, 'y'));
}

TEST(StorageTest, CorruptLengthsAreHarmless) {
    MapStorage s;
    s.store(3, uint256::max());  // odd: a "long" string of 2^255 - 1 bytes
    StorageString str(s, 3);
    EXPECT_EQ(str.get(), "");
    str.set("fine");
    EXPECT_EQ(str.get(), "fine");
}

/// struct Point { int256 x; int256 y; uint8 tag; address owner; }: three slots, tag and owner packed.
struct Point {
    static constexpr uint64_t kSlots = 3;
    Point(StorageBackend& s, const uint256& base)
        : x(s, base), y(s, base + 1), tag(s, base + 2, 0), owner(s, base + 2, 1) {}
    Value<Int256> x;
    Value<Int256> y;
    Value<uint8_t> tag;
    Value<Address> owner;
};

TEST(StorageTest, LayoutPlacesStructMembersLikeSolc) {
    StorageLayout l;
    EXPECT_EQ(l.next<Int256>().slot, uint256{0});
    EXPECT_EQ(l.next<Int256>().slot, uint256{1});
    const auto tag = l.next<uint8_t>();
    const auto owner = l.next<Address>();
    EXPECT_EQ(tag.slot, uint256{2});
    EXPECT_EQ(owner.slot, uint256{2});
    EXPECT_EQ(owner.offset, 1u);
    EXPECT_EQ(l.slots_used(), Point::kSlots);
}

TEST(StorageTest, StructsInMappingsAndArraysTakeConsecutiveSlots) {
    MapStorage s;
    Mapping<uint256, Point> points(s, 4);
    Point p = points[uint256{1}];
    p.x.set(Int256::from_int64(-5));
    p.y.set(Int256::from_int64(6));
    p.tag.set(3);
    p.owner.set(addr(9));
    const uint256 base = points.entry_slot(uint256{1});
    EXPECT_EQ(s.slots().at(base), Int256::from_int64(-5).bits);
    EXPECT_EQ(s.slots().at(base + 1), Int256::from_int64(6).bits);
    EXPECT_EQ(s.slots().at(base + 2), (uint256{9} << 8) | uint256{3});

    Array<Point> arr(s, 10);
    Point q = arr.push();
    q.tag.set(1);
    Point r = arr.push();
    r.tag.set(2);
    EXPECT_EQ(arr.length(), uint256{2});
    EXPECT_EQ(s.slots().at(arr.data_slot() + 3 + 2), uint256{2});  // element 1 (stride 3), its third slot
}

TEST(StorageTest, LayoutAllocatesLikeSolc) {
    // contract { mapping m; mapping m2; uint256 a; string s; string t; uint8 d; address o; bool f; uint256 z; }
    StorageLayout l;
    EXPECT_EQ(l.next_slots(1).slot, uint256{0});
    EXPECT_EQ(l.next_slots(1).slot, uint256{1});
    EXPECT_EQ(l.next<uint256>().slot, uint256{2});
    EXPECT_EQ(l.next<StorageString>().slot, uint256{3});
    EXPECT_EQ(l.next<StorageString>().slot, uint256{4});
    const auto d = l.next<uint8_t>();
    const auto o = l.next<Address>();
    const auto f = l.next<bool>();
    EXPECT_EQ(d.slot, uint256{5});
    EXPECT_EQ(o.slot, uint256{5});
    EXPECT_EQ(o.offset, 1u);
    EXPECT_EQ(f.slot, uint256{5});
    EXPECT_EQ(f.offset, 21u);
    const auto z = l.next<uint256>();  // does not fit after 22 bytes
    EXPECT_EQ(z.slot, uint256{6});
    EXPECT_EQ(l.next<uint8_t>().slot, uint256{7});
    EXPECT_EQ((l.next<Mapping<uint256, uint256>>().slot), uint256{8});  // containers start a new slot
    EXPECT_EQ(l.next<uint8_t>().slot, uint256{9});                      // and what follows them does too
    EXPECT_EQ(l.slots_used(), 10u);
}

}  // namespace
}  // namespace swarm::vm::native
