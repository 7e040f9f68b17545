// Small glTF, OBJ and PNG files the asset tests write for themselves: a binary buffer built
// value by value, glTF JSON around it (as .gltf with an embedded or external buffer, or .glb),
// and an uncompressed PNG encoder.
#pragma once

#include <sys/wait.h>

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

namespace smash::asset_test {

// A fresh folder for one test's files in the build tree (SMASH_ASSET_TEST_DIR), emptied first.
inline std::filesystem::path scratch(const std::string& name) {
    const std::filesystem::path p = std::filesystem::path(SMASH_ASSET_TEST_DIR) / name;
    std::filesystem::remove_all(p);
    std::filesystem::create_directories(p);
    return p;
}

// A command's exit code (-1 if it did not exit) and its stdout and stderr together.
struct CliRun {
    int rc;
    std::string out;
};
inline CliRun run_command(const std::string& cmd) {
    FILE* p = popen((cmd + " 2>&1").c_str(), "r");
    CliRun r{-1, ""};
    if (!p) return r;
    char buf[4096];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.out.append(buf, n);
    const int status = pclose(p);
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return r;
}

inline void write_bytes(const std::filesystem::path& p, const void* data, size_t n) {
    std::ofstream out(p, std::ios::binary);
    out.write(static_cast<const char*>(data), std::streamsize(n));
}
inline void write_text(const std::filesystem::path& p, const std::string& s) { write_bytes(p, s.data(), s.size()); }

// Little-endian values appended to a buffer, 4-byte aligned where asked.
struct Bytes {
    std::vector<uint8_t> data;
    template <class T>
    size_t put(std::initializer_list<T> values) {
        const size_t at = data.size();
        for (T v : values) {
            const size_t k = data.size();
            data.resize(k + sizeof(T));
            std::memcpy(&data[k], &v, sizeof(T));
        }
        return at;
    }
    void align() {
        while (data.size() % 4) data.push_back(0);
    }
};

inline std::string base64(const std::vector<uint8_t>& d) {
    static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::string s;
    for (size_t i = 0; i < d.size(); i += 3) {
        const uint32_t v =
            uint32_t(d[i]) << 16 | (i + 1 < d.size() ? uint32_t(d[i + 1]) << 8 : 0) | (i + 2 < d.size() ? d[i + 2] : 0);
        s += t[v >> 18 & 63], s += t[v >> 12 & 63];
        s += i + 1 < d.size() ? t[v >> 6 & 63] : '=';
        s += i + 2 < d.size() ? t[v & 63] : '=';
    }
    return s;
}

// The buffer's JSON entry for each way of storing it.
inline std::string embedded_buffer(const std::vector<uint8_t>& bin) {
    return R"({"byteLength": )" + std::to_string(bin.size()) + R"(, "uri": "data:application/octet-stream;base64,)" +
           base64(bin) + "\"}";
}

// A .glb: header, the JSON chunk (padded with spaces) and the BIN chunk (padded with zeros).
inline void write_glb(const std::filesystem::path& p, std::string json, std::vector<uint8_t> bin) {
    while (json.size() % 4) json += ' ';
    while (bin.size() % 4) bin.push_back(0);
    Bytes out;
    const uint32_t total = uint32_t(12 + 8 + json.size() + (bin.empty() ? 0 : 8 + bin.size()));
    out.put<uint32_t>({0x46546C67u, 2u, total, uint32_t(json.size()), 0x4E4F534Au});
    out.data.insert(out.data.end(), json.begin(), json.end());
    if (!bin.empty()) {
        out.put<uint32_t>({uint32_t(bin.size()), 0x004E4942u});
        out.data.insert(out.data.end(), bin.begin(), bin.end());
    }
    write_bytes(p, out.data.data(), out.data.size());
}

// An RGBA8 PNG with stored (uncompressed) deflate blocks; rows top first.
inline std::vector<uint8_t> png_rgba8(int width, int height, const std::vector<uint8_t>& rgba) {
    auto crc = [](const uint8_t* p, size_t n) {
        uint32_t c = 0xffffffffu;
        for (size_t i = 0; i < n; ++i) {
            c ^= p[i];
            for (int k = 0; k < 8; ++k) c = c & 1 ? 0xedb88320u ^ (c >> 1) : c >> 1;
        }
        return c ^ 0xffffffffu;
    };
    std::vector<uint8_t> out = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
    auto be32 = [](std::vector<uint8_t>& v, uint32_t x) {
        for (int s = 24; s >= 0; s -= 8) v.push_back(uint8_t(x >> s));
    };
    auto chunk = [&](const char* type, const std::vector<uint8_t>& body) {
        be32(out, uint32_t(body.size()));
        std::vector<uint8_t> t(type, type + 4);
        t.insert(t.end(), body.begin(), body.end());
        out.insert(out.end(), t.begin(), t.end());
        be32(out, crc(t.data(), t.size()));
    };
    std::vector<uint8_t> ihdr;
    be32(ihdr, uint32_t(width)), be32(ihdr, uint32_t(height));
    ihdr.insert(ihdr.end(), {8, 6, 0, 0, 0});  // 8 bits, RGBA, deflate, filter 0, no interlace
    chunk("IHDR", ihdr);
    std::vector<uint8_t> raw;
    for (int y = 0; y < height; ++y) {
        raw.push_back(0);  // filter: none
        raw.insert(raw.end(), rgba.begin() + 4 * size_t(y) * width, rgba.begin() + 4 * size_t(y + 1) * width);
    }
    std::vector<uint8_t> z = {0x78, 0x01};
    for (size_t i = 0; i < raw.size() || i == 0; i += 65535) {
        const size_t n = std::min<size_t>(65535, raw.size() - i);
        z.push_back(i + n >= raw.size() ? 1 : 0);
        z.insert(z.end(), {uint8_t(n), uint8_t(n >> 8), uint8_t(~n), uint8_t(~n >> 8)});
        z.insert(z.end(), raw.begin() + i, raw.begin() + i + n);
    }
    uint32_t a = 1, b = 0;
    for (uint8_t c : raw) a = (a + c) % 65521, b = (b + a) % 65521;
    be32(z, b << 16 | a);
    chunk("IDAT", z);
    chunk("IEND", {});
    return out;
}

}  // namespace smash::asset_test

namespace smash::asset_test {

// A glTF document built element by element; json() joins the arrays around one buffer.
struct Gltf {
    Bytes bin;
    std::vector<std::string> views, accessors, meshes, nodes, materials, textures, images, samplers, cameras;
    std::string scene_nodes = "[0]", top_extra;  // top_extra: more top-level members, each ending in ','

    int view(size_t offset, size_t length, int stride = 0) {
        views.push_back(R"({"buffer": 0, "byteOffset": )" + std::to_string(offset) + R"(, "byteLength": )" +
                        std::to_string(length) + (stride ? R"(, "byteStride": )" + std::to_string(stride) : "") + "}");
        return int(views.size()) - 1;
    }
    int accessor(int view, int component_type, size_t count, const char* type, size_t offset = 0) {
        accessors.push_back(R"({"bufferView": )" + std::to_string(view) + R"(, "byteOffset": )" +
                            std::to_string(offset) + R"(, "componentType": )" + std::to_string(component_type) +
                            R"(, "count": )" + std::to_string(count) + R"(, "type": ")" + type + "\"}");
        return int(accessors.size()) - 1;
    }
    // An accessor over values appended to the buffer (floats: 5126; indices: 5121, 5123, 5125).
    int floats(const std::vector<float>& v, int per_element, const char* type) {
        bin.align();
        const size_t at = bin.data.size();
        for (float x : v) bin.put<float>({x});
        return accessor(view(at, v.size() * 4), 5126, v.size() / size_t(per_element), type);
    }
    template <class T>
    int indices(const std::vector<T>& v) {
        bin.align();
        const size_t at = bin.data.size();
        for (T x : v) bin.put<T>({x});
        const int ct = sizeof(T) == 1 ? 5121 : sizeof(T) == 2 ? 5123 : 5125;
        return accessor(view(at, v.size() * sizeof(T)), ct, v.size(), "SCALAR");
    }
    // An accessor over integers of type T appended to the buffer (5121 unsigned byte, 5123
    // unsigned short), `normalized` as asked: vertex colours, joints and weights.
    template <class T>
    int integers(const std::vector<T>& v, int per_element, const char* type, bool normalized) {
        bin.align();
        const size_t at = bin.data.size();
        for (T x : v) bin.put<T>({x});
        bin.align();
        const int ct = sizeof(T) == 1 ? 5121 : 5123;
        accessors.push_back(R"({"bufferView": )" + std::to_string(view(at, v.size() * sizeof(T))) +
                            R"(, "componentType": )" + std::to_string(ct) + R"(, "count": )" +
                            std::to_string(v.size() / size_t(per_element)) + R"(, "type": ")" + type + "\"" +
                            (normalized ? R"(, "normalized": true)" : "") + "}");
        return int(accessors.size()) - 1;
    }
    static std::string join(const std::vector<std::string>& v) {
        std::string s = "[";
        for (size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + v[i];
        return s + "]";
    }
    std::string json(const std::string& buffer) const {
        std::string s =
            R"({"asset": {"version": "2.0"}, "scene": 0, "scenes": [{"nodes": )" + scene_nodes + "}], " + top_extra;
        auto member = [&](const char* name, const std::vector<std::string>& v) {
            if (!v.empty()) s += std::string("\"") + name + "\": " + join(v) + ", ";
        };
        member("nodes", nodes), member("meshes", meshes), member("materials", materials), member("textures", textures);
        member("images", images), member("samplers", samplers), member("cameras", cameras);
        member("accessors", accessors), member("bufferViews", views);
        s += "\"buffers\": [" + buffer + "]}";
        return s;
    }
    // As a .gltf with the buffer embedded (base64).
    void write_embedded(const std::filesystem::path& p) const { write_text(p, json(embedded_buffer(bin.data))); }
    // As a .gltf beside its .bin.
    void write_external(const std::filesystem::path& p, const std::string& bin_name) const {
        write_text(p,
                   json(R"({"byteLength": )" + std::to_string(bin.data.size()) + R"(, "uri": ")" + bin_name + "\"}"));
        write_bytes(p.parent_path() / bin_name, bin.data.data(), bin.data.size());
    }
    void write_binary(const std::filesystem::path& p) const {
        std::vector<uint8_t> b = bin.data;
        while (b.size() % 4) b.push_back(0);
        write_glb(p, json(R"({"byteLength": )" + std::to_string(b.size()) + "}"), b);
    }
};

}  // namespace smash::asset_test

namespace smash::asset_test {

// A baseline JPEG of one 8x8 grey block of value 200: quantisation all 1, so the only
// coefficient is DC = 8 (200 - 128) = 576 (category 10), coded with one-symbol Huffman tables
// (DC: category 10 as "0"; AC: end-of-block as "0").
inline std::vector<uint8_t> jpeg_grey8x8_200() {
    std::vector<uint8_t> j = {0xff, 0xd8, 0xff, 0xdb, 0x00, 67, 0x00};
    j.insert(j.end(), 64, 1);
    j.insert(j.end(), {0xff, 0xc0, 0x00, 11, 8, 0x00, 8, 0x00, 8, 1, 1, 0x11, 0});
    const uint8_t dc[] = {0xff, 0xc4, 0x00, 20, 0x00, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 10};
    const uint8_t ac[] = {0xff, 0xc4, 0x00, 20, 0x10, 1, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x00};
    j.insert(j.end(), dc, dc + sizeof dc);
    j.insert(j.end(), ac, ac + sizeof ac);
    j.insert(j.end(), {0xff, 0xda, 0x00, 8, 1, 1, 0x00, 0, 63, 0});
    // "0" (DC category 10), "1001000000" (576), "0" (end of block), padded with ones.
    j.insert(j.end(), {0x48, 0x0f, 0xff, 0xd9});
    return j;
}

}  // namespace smash::asset_test
