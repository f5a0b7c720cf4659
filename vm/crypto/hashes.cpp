#include "vm/crypto/hashes.hpp"

#include <openssl/evp.h>
#include <openssl/provider.h>

#include <cstdio>
#include <cstdlib>

namespace swarm {

namespace {

/// Fetches a digest once; falls back to the legacy provider (where OpenSSL 3.0.0-3.0.6 keep RIPEMD-160).
/// The fetched object is kept for the life of the process, so calls do not pay the fetch.
const EVP_MD* fetch_digest(const char* name) noexcept {
    EVP_MD* md = EVP_MD_fetch(nullptr, name, nullptr);
    if (md == nullptr) {
        // Loading "legacy" unloads the implicit default provider, so load both explicitly.
        (void)OSSL_PROVIDER_load(nullptr, "default");
        (void)OSSL_PROVIDER_load(nullptr, "legacy");
        md = EVP_MD_fetch(nullptr, name, nullptr);
    }
    if (md == nullptr) {
        std::fprintf(stderr, "fatal: OpenSSL provides no %s digest\n", name);
        std::abort();
    }
    return md;
}

void digest(const EVP_MD* md, bytes_view data, uint8_t* out, unsigned expected_len, const char* name) noexcept {
    unsigned len = 0;
    // An empty view may carry a null pointer; OpenSSL accepts (nullptr, 0) only as a valid pointer.
    static const uint8_t kEmpty = 0;
    const void* p = data.empty() ? &kEmpty : data.data();
    if (EVP_Digest(p, data.size(), out, &len, md, nullptr) != 1 || len != expected_len) {
        std::fprintf(stderr, "fatal: OpenSSL %s digest failed\n", name);
        std::abort();
    }
}

}  // namespace

Hash sha256(bytes_view data) noexcept {
    static const EVP_MD* const md = fetch_digest("SHA256");
    Hash out;
    digest(md, data, out.data(), 32, "SHA256");
    return out;
}

std::array<uint8_t, 20> ripemd160(bytes_view data) noexcept {
    static const EVP_MD* const md = fetch_digest("RIPEMD160");
    std::array<uint8_t, 20> out{};
    digest(md, data, out.data(), 20, "RIPEMD160");
    return out;
}

}  // namespace swarm
