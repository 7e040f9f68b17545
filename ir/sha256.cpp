#include "smash/sha256.hpp"

// libmd's SHA-256 (Debian's libmd, OpenBSD's sha2.c): a 50 KB library where OpenSSL's libcrypto
// is 4.5 MB, whose loading and relocation took 4.2 ms of every smash process's start (an empty
// program linked with each, 60 alternated runs, 2026-12-21 Zen 5) — a warm process's whole budget
// to the first pixel is ~40 ms. Its plain-C compression runs a few hundred MB/s, against
// OpenSSL's SHA instructions: the inputs here are an optimised program's text and a kernel
// object of tens of KB, hashed in well under a millisecond either way.
#include <sha2.h>

namespace smash {

std::string sha256_hex(std::string_view bytes) {
    uint8_t md[SHA256_DIGEST_LENGTH];
    SHA2_CTX c;
    SHA256Init(&c);
    SHA256Update(&c, reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
    SHA256Final(md, &c);
    static const char* digits = "0123456789abcdef";
    std::string s(2 * SHA256_DIGEST_LENGTH, '0');
    for (int i = 0; i < SHA256_DIGEST_LENGTH; ++i) s[2 * i] = digits[md[i] >> 4], s[2 * i + 1] = digits[md[i] & 15];
    return s;
}

}  // namespace smash
