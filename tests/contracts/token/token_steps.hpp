#pragma once
/// The differential sequence for the token: one list of calls (failing ones included) to run against the
/// native token and against the solc-compiled ReferenceToken, comparing status, return or revert data,
/// logs and final state. Used here through a test host and meant for the transaction-path test of
/// chain/execution (same steps, sent as transactions).
///
/// Genesis the steps expect (TokenGenesis): minter kMinter, holders {kAlice: 1000, kBob: 50}; kAlice
/// also holds 10 wei of ether (for the "value to non-payable" step).

#include <string>
#include <vector>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/base/uint256.hpp"
#include "vm/native/abi_types.hpp"

namespace swarm::contracts::token::testing {

using vm::native::abi_encode_call;

/// An address with `n` in its last bytes.
inline Address test_address(uint64_t n) {
    Address a;
    for (int i = 0; i < 8; ++i) a.bytes[19 - i] = static_cast<uint8_t>(n >> (8 * i));
    return a;
}

inline const Address kMinter = test_address(0x7a5c);
inline const Address kAlice = test_address(0xa11ce);
inline const Address kBob = test_address(0xb0b);
inline const Address kCarol = test_address(0xca201);
inline const Address kDave = test_address(0xda7e);

/// One call: who sends it, the calldata, the ether value.
struct Step {
    std::string what;
    Address from;
    bytes input;
    uint256 value;
};

inline std::vector<Step> differential_steps() {
    auto call = [](std::string what, const Address& from, bytes input, uint256 value = {}) {
        return Step{std::move(what), from, std::move(input), value};
    };
    const uint256 kMax = uint256::max();
    std::vector<Step> s;
    s.push_back(call("name", kBob, abi_encode_call("name()")));
    s.push_back(call("symbol", kBob, abi_encode_call("symbol()")));
    s.push_back(call("decimals", kBob, abi_encode_call("decimals()")));
    s.push_back(call("totalSupply", kBob, abi_encode_call("totalSupply()")));
    s.push_back(call("minter", kBob, abi_encode_call("minter()")));
    s.push_back(call("balanceOf alice", kBob, abi_encode_call("balanceOf(address)", kAlice)));
    s.push_back(call("transfer", kAlice, abi_encode_call("transfer(address,uint256)", kCarol, uint256{30})));
    s.push_back(call("transfer 0", kAlice, abi_encode_call("transfer(address,uint256)", kCarol, uint256{0})));
    s.push_back(call("transfer too much", kBob, abi_encode_call("transfer(address,uint256)", kCarol, uint256{51})));
    s.push_back(call("transfer to zero", kBob, abi_encode_call("transfer(address,uint256)", Address{}, uint256{1})));
    s.push_back(call("transfer to self", kBob, abi_encode_call("transfer(address,uint256)", kBob, uint256{20})));
    s.push_back(call("approve", kAlice, abi_encode_call("approve(address,uint256)", kCarol, uint256{100})));
    s.push_back(call("approve zero", kAlice, abi_encode_call("approve(address,uint256)", Address{}, uint256{1})));
    s.push_back(call("transferFrom", kCarol,
                     abi_encode_call("transferFrom(address,address,uint256)", kAlice, kBob, uint256{60})));
    s.push_back(call("transferFrom over allowance", kCarol,
                     abi_encode_call("transferFrom(address,address,uint256)", kAlice, kBob, uint256{41})));
    s.push_back(call("transferFrom to zero", kCarol,
                     abi_encode_call("transferFrom(address,address,uint256)", kAlice, Address{}, uint256{1})));
    s.push_back(call("transferFrom zero owner", kCarol,
                     abi_encode_call("transferFrom(address,address,uint256)", Address{}, kBob, uint256{0})));
    s.push_back(call("allowance", kBob, abi_encode_call("allowance(address,address)", kAlice, kCarol)));
    s.push_back(call("approve max", kAlice, abi_encode_call("approve(address,uint256)", kDave, kMax)));
    s.push_back(call("transferFrom infinite", kDave,
                     abi_encode_call("transferFrom(address,address,uint256)", kAlice, kDave, uint256{5})));
    s.push_back(call("mint by stranger", kAlice, abi_encode_call("mint(address,uint256)", kAlice, uint256{1})));
    s.push_back(call("mint", kMinter, abi_encode_call("mint(address,uint256)", kCarol, uint256{500})));
    s.push_back(call("mint to zero", kMinter, abi_encode_call("mint(address,uint256)", Address{}, uint256{1})));
    s.push_back(call("mint overflow", kMinter, abi_encode_call("mint(address,uint256)", kCarol, kMax)));
    s.push_back(call("burn too much", kMinter, abi_encode_call("burn(address,uint256)", kBob, uint256{1000})));
    s.push_back(call("burn", kMinter, abi_encode_call("burn(address,uint256)", kBob, uint256{30})));
    s.push_back(call("burn from zero", kMinter, abi_encode_call("burn(address,uint256)", Address{}, uint256{1})));
    s.push_back(call("burn by stranger", kBob, abi_encode_call("burn(address,uint256)", kBob, uint256{1})));
    s.push_back(call("value to non-payable", kAlice, abi_encode_call("transfer(address,uint256)", kCarol, uint256{1}),
                     uint256{1}));
    s.push_back(call("unknown selector", kAlice, *from_hex("deadbeef")));
    s.push_back(call("empty calldata", kAlice, {}));
    s.push_back(call("three bytes", kAlice, *from_hex("a9059c")));
    s.push_back(call("short arguments", kAlice,
                     abi_encode_call("transfer(address,uint256)", kCarol, uint256{1}).substr(0, 4 + 40)));
    bytes dirty = abi_encode_call("transfer(address,uint256)", kCarol, uint256{1});
    dirty[4 + 5] = 0xff;
    s.push_back(call("dirty address", kAlice, dirty));
    bytes trailing = abi_encode_call("transfer(address,uint256)", kCarol, uint256{2});
    trailing += *from_hex("0102030405");
    s.push_back(call("trailing bytes", kAlice, trailing));
    for (const Address& who : {kAlice, kBob, kCarol, kDave, kMinter})
        s.push_back(call("final balance", kBob, abi_encode_call("balanceOf(address)", who)));
    s.push_back(call("final supply", kBob, abi_encode_call("totalSupply()")));
    return s;
}

}  // namespace swarm::contracts::token::testing
