#pragma once
/// The Cancun precompiled contracts 0x01..0x0a: ecrecover, sha256, ripemd160, identity, modexp (EIP-198 with
/// EIP-2565 pricing), alt_bn128 add, mul and pairing (EIP-196, EIP-197, EIP-1108 prices), blake2f
/// (EIP-152) and the KZG point evaluation (EIP-4844).
/// The host calls these instead of running code at those addresses; every function is pure, noexcept and
/// thread-safe, and no input (length, content or gas) can crash it.

#include <cstdint>

#include "vm/base/bytes.hpp"
#include "vm/base/types.hpp"
#include "vm/evm/host.hpp"

namespace swarm::vm {

/// True for the addresses 0x01..0x0a (19 zero bytes, then 1..10).
bool is_precompile(const Address& addr) noexcept;

/// Gas the precompile at `addr` charges for `input`: INT64_MAX (treated as never payable) when the price does
/// not fit in an int64, 0 when `addr` is not a precompile.
int64_t precompile_gas_cost(const Address& addr, bytes_view input) noexcept;

/// Runs the precompile at `addr` on `input` with `gas` available.
/// - success: gas_left = gas - cost and the output (for ecrecover an empty output when the signature does not
///   recover, which is not a failure);
/// - out_of_gas with gas_left 0 when the cost exceeds `gas` (the cost is charged before the input is decoded,
///   so a malformed input without enough gas is out_of_gas too), and for a modexp modulus over 16 MiB, whose
///   price (over 10^12 gas) no block pays;
/// - precompile_failure with gas_left 0 on invalid input: a bn254 coordinate >= p, a point off its curve or
///   outside G2, a pairing input that is not a multiple of 192 bytes, a blake2f input that is not 213 bytes
///   (priced at 0, so this fails whatever the gas) or whose final flag is not 0 or 1, a point-evaluation input
///   that is not 192 bytes, whose versioned hash does not match its commitment, whose z or y is not below
///   BLS_MODULUS, whose commitment or proof is not a valid compressed G1 point, or whose proof does not verify
///   (EIP-4844: every failure consumes all gas);
/// - internal_error with gas_left 0 if memory cannot be allocated, or for an address that is not a precompile.
/// gas_refund is always 0. The output is owned by the result.
ExecResult run_precompile(const Address& addr, bytes_view input, int64_t gas) noexcept;

}  // namespace swarm::vm
