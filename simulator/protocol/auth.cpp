#include "simulator/protocol/auth.hpp"

#include <fcntl.h>
#include <sys/random.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "vm/crypto/keccak.hpp"

namespace swarm::sim::protocol {

namespace {

constexpr std::string_view kHelloDomain = "swarm-sim/hello/v2";
constexpr std::string_view kMacDomain = "swarm-sim/control-mac/v2";

bytes_view as_bytes(std::string_view s) {
    return {reinterpret_cast<const uint8_t*>(s.data()), s.size()};
}

Hash mac_of(const Secret& secret, const Hash& digest) {
    Keccak256 k;
    k.update(as_bytes(kMacDomain));
    k.update(bytes_view{secret.bytes.data(), secret.bytes.size()});
    k.update(digest.view());
    return k.finalize();
}

bool fill_random(uint8_t* out, size_t n) {
    size_t got = 0;
    while (got < n) {
        const ssize_t r = ::getrandom(out + got, n - got, 0);
        if (r < 0) {
            if (errno == EINTR) continue;
            return false;
        }
        got += static_cast<size_t>(r);
    }
    return true;
}

}  // namespace

Secret::~Secret() {
    // volatile stores: the wipe must not be optimised away as a dead store.
    volatile uint8_t* p = bytes.data();
    for (size_t i = 0; i < bytes.size(); ++i) p[i] = 0;
}

Hash hello_digest(const Hash& nonce, const Hello& h) noexcept {
    uint8_t fields[8];
    fields[0] = static_cast<uint8_t>(h.version);
    fields[1] = static_cast<uint8_t>(h.version >> 8);
    fields[2] = static_cast<uint8_t>(h.role);
    fields[3] = h.flags;
    for (int i = 0; i < 4; ++i) fields[4 + i] = static_cast<uint8_t>(h.id >> (8 * i));
    Keccak256 k;
    k.update(as_bytes(kHelloDomain));
    k.update(nonce.view());
    k.update(bytes_view{fields, sizeof fields});
    return k.finalize();
}

void attach_proof(Hello& h, const Credential& credential, const Hash& nonce) {
    h.proof.clear();
    if (const auto* key = std::get_if<PrivateKey>(&credential)) {
        auto sig = key->sign(hello_digest(nonce, h));
        if (!sig) return;  // not reachable for a valid key; an empty proof is then refused with a reason
        uint8_t out[kSignatureProofBytes];
        store_be(out, sig->r);
        store_be(out + 32, sig->s);
        out[64] = sig->recovery_id;
        h.proof.assign(out, sizeof out);
    } else if (const auto* secret = std::get_if<Secret>(&credential)) {
        const Hash mac = mac_of(*secret, hello_digest(nonce, h));
        h.proof.assign(mac.data(), mac.size());
    }
}

Result<Address, CryptoError> proof_signer(const Hash& nonce, const Hello& h) noexcept {
    if (h.proof.size() != kSignatureProofBytes) return fail(CryptoError::kInvalidSignatureR);
    Signature sig;
    sig.r = load_be32(h.proof.data());
    sig.s = load_be32(h.proof.data() + 32);
    sig.recovery_id = h.proof[64];
    return recover_address(hello_digest(nonce, h), sig, LowS::kRequire);
}

bool constant_time_equal(bytes_view a, bytes_view b) noexcept {
    if (a.size() != b.size()) return false;
    volatile uint8_t diff = 0;
    for (size_t i = 0; i < a.size(); ++i) diff = diff | static_cast<uint8_t>(a[i] ^ b[i]);
    return diff == 0;
}

bool mac_proof_matches(const Secret& secret, const Hash& nonce, const Hello& h) noexcept {
    const Hash want = mac_of(secret, hello_digest(nonce, h));
    // The length is public (the proof's size is on the wire); only the content comparison must not leak.
    return constant_time_equal(want.view(), bytes_view{h.proof.data(), h.proof.size()});
}

Result<Hash> random_nonce() {
    Hash n;
    if (!fill_random(n.data(), n.size())) return fail_msg(std::string("getrandom failed: ") + std::strerror(errno));
    return n;
}

Result<Secret> generate_secret() {
    Secret s;
    if (!fill_random(s.bytes.data(), s.bytes.size()))
        return fail_msg(std::string("getrandom failed: ") + std::strerror(errno));
    return s;
}

Result<Secret> parse_secret(std::string_view text) {
    auto is_space = [](char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; };
    while (!text.empty() && is_space(text.front())) text.remove_prefix(1);
    while (!text.empty() && is_space(text.back())) text.remove_suffix(1);
    if (text.size() >= 2 && text[0] == '0' && (text[1] == 'x' || text[1] == 'X')) text.remove_prefix(2);
    if (text.size() != 2 * kSecretBytes)
        return fail_msg("a secret is " + std::to_string(2 * kSecretBytes) + " hex digits, this one has " +
                        std::to_string(text.size()) + " characters");
    auto raw = from_hex(text);
    if (!raw) return fail_msg("a secret is hex digits only");
    Secret s;
    std::memcpy(s.bytes.data(), raw->data(), kSecretBytes);
    volatile uint8_t* p = raw->data();
    for (size_t i = 0; i < raw->size(); ++i) p[i] = 0;
    return s;
}

Result<Secret> load_secret_file(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC | O_NOFOLLOW);
    if (fd < 0) return fail_msg("secret file " + path + ": " + std::strerror(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        return fail_msg("secret file " + path + ": not a regular file");
    }
    if (st.st_mode & (S_IRWXG | S_IRWXO)) {
        ::close(fd);
        return fail_msg("secret file " + path + ": readable or writable by others (mode " +
                        std::to_string((st.st_mode >> 6) & 7) + std::to_string((st.st_mode >> 3) & 7) +
                        std::to_string(st.st_mode & 7) + "); chmod 600 it");
    }
    char buf[256];
    size_t n = 0;
    for (;;) {
        const ssize_t r = ::read(fd, buf + n, sizeof buf - n);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) break;
        n += static_cast<size_t>(r);
        if (n == sizeof buf) break;
    }
    ::close(fd);
    auto s = parse_secret(std::string_view(buf, n));
    volatile char* p = buf;
    for (size_t i = 0; i < sizeof buf; ++i) p[i] = 0;
    if (!s) return fail_msg("secret file " + path + ": " + s.error().message);
    return s;
}

Result<void> write_secret_file(const std::string& path, const Secret& secret) {
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC | O_NOFOLLOW, 0600);
    if (fd < 0) return fail_msg("secret file " + path + ": cannot create: " + std::strerror(errno));
    std::string text = to_hex(bytes_view{secret.bytes.data(), secret.bytes.size()}) + "\n";
    size_t off = 0;
    bool ok = true;
    while (off < text.size()) {
        const ssize_t w = ::write(fd, text.data() + off, text.size() - off);
        if (w < 0 && errno == EINTR) continue;
        if (w <= 0) {
            ok = false;
            break;
        }
        off += static_cast<size_t>(w);
    }
    volatile char* p = text.data();
    for (size_t i = 0; i < text.size(); ++i) p[i] = 0;
    if (::close(fd) != 0) ok = false;
    if (!ok) return fail_msg("secret file " + path + ": write failed");
    return {};
}

}  // namespace swarm::sim::protocol
