#include "smash/sha256.hpp"

#include <openssl/evp.h>

#include "smash/error.hpp"

namespace smash {

std::string sha256_hex(std::string_view bytes) {
    unsigned char md[EVP_MAX_MD_SIZE];
    unsigned int n = 0;
    if (EVP_Digest(bytes.data(), bytes.size(), md, &n, EVP_sha256(), nullptr) != 1)
        throw Error("SHA-256 failed (OpenSSL)");
    static const char* digits = "0123456789abcdef";
    std::string s(2 * n, '0');
    for (unsigned i = 0; i < n; ++i) s[2 * i] = digits[md[i] >> 4], s[2 * i + 1] = digits[md[i] & 15];
    return s;
}

}  // namespace smash
