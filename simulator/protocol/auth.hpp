#pragma once
/// Client authentication of the swarm-sim protocol (PROTOCOL.md, "Authentication"). The simulator opens every
/// connection with a Challenge holding a fresh random nonce; the client's Hello carries a proof bound to that nonce
/// and to every other Hello field (version, role, flags, id):
///
/// - robot and clock clients sign hello_digest(nonce, hello) with their chain key (secp256k1, vm/crypto): a robot
///   with its own key, a node with its signer key. The simulator recovers the address and checks it against the
///   robot address list (robot `id` must be list[id]; a clock must be one of the listed addresses).
/// - control clients send a MAC of the digest under the run's control secret, 32 random bytes that only the
///   launcher and the simulator hold; the simulator compares it in constant time.
///
/// A proof made for one nonce is worthless on any other connection, so a recorded Hello cannot be replayed.
/// Everything here is pure and thread-safe, except the file and randomness helpers (which touch the OS only).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>

#include "simulator/protocol/messages.hpp"
#include "vm/base/result.hpp"
#include "vm/base/types.hpp"
#include "vm/crypto/secp256k1.hpp"

namespace swarm::sim::protocol {

/// Bytes of a control secret.
inline constexpr size_t kSecretBytes = 32;
/// Bytes of a signature proof: r (32, big-endian) || s (32, big-endian, low-s) || recovery id (1: 0 or 1).
inline constexpr size_t kSignatureProofBytes = 65;
/// Bytes of a MAC proof: keccak256(domain || secret || hello digest).
inline constexpr size_t kMacProofBytes = 32;

/// A control secret. The bytes are wiped on destruction.
struct Secret {
    std::array<uint8_t, kSecretBytes> bytes{};
    Secret() = default;
    Secret(const Secret&) = default;
    Secret& operator=(const Secret&) = default;
    ~Secret();
};

/// What a client proves itself with: nothing (a simulator started with --no-auth), a chain key (robot, clock) or
/// the control secret (control).
using Credential = std::variant<std::monostate, PrivateKey, Secret>;

/// keccak256("swarm-sim/hello/v2" || nonce || version u16 LE || role u8 || flags u8 || id u32 LE): what a proof
/// covers (every Hello field except the proof itself).
Hash hello_digest(const Hash& nonce, const Hello& hello) noexcept;

/// Sets hello.proof for `credential` and the connection's `nonce`: a 65-byte signature for a key, a 32-byte MAC for
/// a secret, empty for none. Never fails (signing with a valid key cannot fail).
void attach_proof(Hello& hello, const Credential& credential, const Hash& nonce);

/// The address whose key signed `hello` for `nonce`. Fails with kInvalidSignatureR when the proof is not
/// kSignatureProofBytes long, and as recover_address otherwise (high s is refused). A signature made for another
/// nonce or other fields recovers some other address (or fails), never the signer's.
Result<Address, CryptoError> proof_signer(const Hash& nonce, const Hello& hello) noexcept;

/// True when hello.proof is the MAC of `hello` for `nonce` under `secret`. Constant time in the proof's content.
bool mac_proof_matches(const Secret& secret, const Hash& nonce, const Hello& hello) noexcept;

/// Compares two byte strings in time that depends only on their lengths.
bool constant_time_equal(bytes_view a, bytes_view b) noexcept;

/// 32 bytes from the kernel's random generator (getrandom). Fails with a message when it is unavailable.
Result<Hash> random_nonce();

/// A fresh random control secret (getrandom). Fails with a message when the generator is unavailable.
Result<Secret> generate_secret();

/// Parses a secret file's text: 64 hex digits (0x optional), surrounding whitespace ignored. Fails naming the
/// problem (length, bad digit).
Result<Secret> parse_secret(std::string_view text);

/// Reads a secret file. Refuses a file that others can read or write (any group/other permission bit: the
/// message says to chmod 600), a file that is not a regular file, and bad contents (parse_secret). Fails naming
/// the file.
Result<Secret> load_secret_file(const std::string& path);

/// Creates `path` with mode 0600 (it must not exist yet: O_EXCL) and writes the secret as 64 hex digits and a
/// newline. Fails naming the file.
Result<void> write_secret_file(const std::string& path, const Secret& secret);

}  // namespace swarm::sim::protocol
