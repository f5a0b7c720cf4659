#pragma once
/// alt_bn128 (BN254) curve arithmetic and the optimal ate pairing behind precompiles 0x06 (ECADD), 0x07 (ECMUL)
/// and 0x08 (ECPAIRING), EIP-196 and EIP-197. G1 is y^2 = x^3 + 3 over Fp; G2 is the order-r subgroup of the
/// sextic D-type twist y^2 = x^3 + 3 / (9 + i) over Fp2. Internal to vm/precompiles (exposed for its tests).
/// All functions are pure, noexcept, allocation-free and thread-safe; untrusted input gets an error value.

#include <array>
#include <cstdint>
#include <span>
#include <string_view>

#include "vm/base/bytes.hpp"
#include "vm/base/result.hpp"
#include "vm/precompiles/bn254_field.hpp"
#include "vm/precompiles/curve.hpp"

namespace swarm::vm::bn254 {

enum class [[nodiscard]] Bn254Error{
    kCoordinateNotInField,  ///< a 32-byte coordinate is >= p (EIP-196: such input is invalid)
    kNotOnCurve,            ///< a G1 or twist point that does not satisfy its curve equation
    kNotInSubgroup,         ///< a twist point outside the order-r subgroup G2 (EIP-197)
    kBadLength,             ///< pairing input whose length is not a multiple of 192 bytes
};

/// A short, stable English name of the error.
std::string_view to_string(Bn254Error e) noexcept;

/// Points in Jacobian and affine coordinates (vm/precompiles/curve.hpp); an affine point at infinity is encoded
/// as all zeros by EIP-196/197.
using ec::Affine;
using ec::Jacobian;

/// Points of G1 (over Fp) and of the twist (over Fp2), projective and affine.
using G1 = Jacobian<Fp>;
using G2 = Jacobian<Fp2>;
using G1Affine = Affine<Fp>;
using G2Affine = Affine<Fp2>;

/// The generators of G1 (1, 2) and G2 (EIP-197).
G1Affine g1_generator() noexcept;
G2Affine g2_generator() noexcept;

/// Curve membership (the point at infinity is on both curves).
bool on_curve(const G1Affine& p) noexcept;
bool on_curve(const G2Affine& q) noexcept;
/// True when r * q is the point at infinity, i.e. q is in G2. `q` must be on the twist.
bool in_g2_subgroup(const G2Affine& q) noexcept;

/// Group law on G1 (complete: handles doubling, inverses and infinity).
G1Affine g1_add(const G1Affine& a, const G1Affine& b) noexcept;
/// k * a for any 256-bit k (not reduced mod r, so this is exact for any point of the curve).
G1Affine g1_mul(const G1Affine& a, const Limbs& k) noexcept;
/// k * a on the twist, for tests of the subgroup check.
G2Affine g2_mul(const G2Affine& a, const Limbs& k) noexcept;
G1Affine g1_neg(const G1Affine& a) noexcept;
G2Affine g2_neg(const G2Affine& a) noexcept;

/// The reduced optimal ate pairing of several pairs multiplied together: prod e(p_i, q_i) in GT, computed with
/// one shared Miller loop and one final exponentiation. Points must be valid (on curve, q_i in G2); pairs with a
/// point at infinity contribute 1.
Fp12 multi_pairing(std::span<const G1Affine> ps, std::span<const G2Affine> qs) noexcept;

/// Decoding of the EIP-196/197 wire format: each coordinate is a 32-byte big-endian integer below p; (0, 0) is
/// the point at infinity; G2 coordinates are Fp2 elements written imaginary part first (a * i + b as a || b).
/// Fails with kCoordinateNotInField, kNotOnCurve or (G2 only) kNotInSubgroup.
Result<G1Affine, Bn254Error> decode_g1(const uint8_t* in64) noexcept;
Result<G2Affine, Bn254Error> decode_g2(const uint8_t* in128) noexcept;
/// 64 bytes x || y, all zeros for the point at infinity.
std::array<uint8_t, 64> encode_g1(const G1Affine& p) noexcept;

/// Precompile 0x06: input right-padded with zeros (or truncated) to 128 bytes = two G1 points; returns their sum.
Result<std::array<uint8_t, 64>, Bn254Error> ecadd(bytes_view input) noexcept;
/// Precompile 0x07: input padded/truncated to 96 bytes = a G1 point and a 256-bit scalar; returns the product.
Result<std::array<uint8_t, 64>, Bn254Error> ecmul(bytes_view input) noexcept;
/// Precompile 0x08: k pairs of (G1, G2), 192 bytes each (k = 0 allowed). Returns whether the product of the
/// pairings is 1. Fails with kBadLength when the length is not a multiple of 192, or on any invalid point.
Result<bool, Bn254Error> ecpairing(bytes_view input) noexcept;

}  // namespace swarm::vm::bn254
