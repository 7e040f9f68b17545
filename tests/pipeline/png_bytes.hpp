// Hand-made PNG files for tests: every byte the test's choice (chunks, bit depth, colour type),
// the image data stored uncompressed, so that no PNG writer stands between a test and its file.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace smash::test {

inline void put32be(std::string& s, uint32_t v) {
    for (int i = 3; i >= 0; --i) s += char(v >> (8 * i));
}

inline uint32_t crc32(const std::string& bytes) {
    uint32_t c = 0xffffffffu;
    for (unsigned char b : bytes) {
        c ^= b;
        for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
    }
    return ~c;
}

inline void png_chunk(std::string& png, const char* type, const std::string& data) {
    put32be(png, uint32_t(data.size()));
    const std::string body = type + data;
    png += body;
    put32be(png, crc32(body));
}

// A PNG declaring w x h pixels of `depth` bits and colour `type` (0 grey, 2 RGB, 4 grey+alpha,
// 6 RGBA), with the chunks `before_data` (type, data) between IHDR and IDAT, and an IDAT of `raw`
// (each row's filter byte then its samples, 16-bit ones big-endian) as one stored deflate block.
inline std::string png_bytes(uint32_t w, uint32_t h, int depth, int type, const std::string& raw,
                             const std::vector<std::pair<std::string, std::string>>& before_data = {}) {
    std::string png = "\x89PNG\r\n\x1a\n", ihdr;
    put32be(ihdr, w), put32be(ihdr, h);
    ihdr += char(depth), ihdr += char(type), ihdr += std::string(3, '\0');
    png_chunk(png, "IHDR", ihdr);
    for (const auto& [name, data] : before_data) png_chunk(png, name.c_str(), data);
    std::string z = "\x78\x01\x01";  // zlib header, one final stored block
    z += char(raw.size()), z += char(raw.size() >> 8), z += char(~raw.size()), z += char(~raw.size() >> 8);
    z += raw;
    uint32_t a = 1, b = 0;
    for (unsigned char c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
    put32be(z, b << 16 | a);
    png_chunk(png, "IDAT", z);
    png_chunk(png, "IEND", "");
    return png;
}

// An 8-bit RGBA PNG with no colour chunks.
inline std::string png_declaring(uint32_t w, uint32_t h, const std::string& raw) { return png_bytes(w, h, 8, 6, raw); }

// The data of a gAMA chunk for gamma g (stored as g * 100000).
inline std::string gama_chunk(double g) {
    std::string s;
    put32be(s, uint32_t(g * 100000 + 0.5));
    return s;
}

}  // namespace smash::test
