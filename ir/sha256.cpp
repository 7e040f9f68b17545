#include "smash/sha256.hpp"

// OpenSSL 3 marks the SHA256_* calls deprecated in favour of EVP_Digest, but EVP's first call
// loads the default provider: 1.7-1.9 ms against 0.06 ms here (a 50 KB input, Debian 12's
// OpenSSL 3.0), and a process that loads two cached kernels hashes before its first pixel.
#define OPENSSL_SUPPRESS_DEPRECATED
#include <openssl/sha.h>

namespace smash {

std::string sha256_hex(std::string_view bytes) {
    unsigned char md[SHA256_DIGEST_LENGTH];
    SHA256_CTX c;
    SHA256_Init(&c);
    SHA256_Update(&c, bytes.data(), bytes.size());
    SHA256_Final(md, &c);
    static const char* digits = "0123456789abcdef";
    std::string s(2 * SHA256_DIGEST_LENGTH, '0');
    for (int i = 0; i < SHA256_DIGEST_LENGTH; ++i) s[2 * i] = digits[md[i] >> 4], s[2 * i + 1] = digits[md[i] & 15];
    return s;
}

}  // namespace smash
