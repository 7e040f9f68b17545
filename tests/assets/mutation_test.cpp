// Damaged files never crash the readers: every byte of a small .glb and .obj changed, random
// bytes overwritten and every truncation; each load either succeeds or throws smash::Error.
#include <random>

#include <gtest/gtest.h>
#include <smash/assets/asset.hpp>
#include <smash/error.hpp>

#include "files.hpp"

namespace smash {
namespace {

using asset_test::Gltf;
namespace fs = std::filesystem;

// Loads `bytes` as `name`; false if something other than a smash::Error escaped.
bool loads_or_refuses(const fs::path& dir, const std::string& name, const std::vector<uint8_t>& bytes, int& refused) {
    asset_test::write_bytes(dir / name, bytes.data(), bytes.size());
    try {
        assets::load((dir / name).string());
    } catch (const Error&) {
        ++refused;
    } catch (const std::exception& e) {
        ADD_FAILURE() << name << ": " << e.what();
        return false;
    }
    return true;
}

std::vector<uint8_t> read_all(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), {});
}

TEST(AssetMutation, DamagedGlbFilesLoadOrRefuse) {
    const fs::path d = asset_test::scratch("mutation-glb");
    Gltf g;
    const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, 3, "VEC3");
    const int uv = g.floats({0, 0, 1, 0, 0, 1, 1, 1}, 2, "VEC2");
    const int i = g.indices<uint16_t>({0, 1, 2, 2, 1, 3});
    const std::vector<uint8_t> png = asset_test::png_rgba8(2, 2, std::vector<uint8_t>(16, 100));
    g.bin.align();
    const size_t at = g.bin.data.size();
    g.bin.data.insert(g.bin.data.end(), png.begin(), png.end());
    const int view = g.view(at, png.size());
    g.images.push_back(R"({"bufferView": )" + std::to_string(view) + R"(, "mimeType": "image/png"})");
    g.textures.push_back(R"({"source": 0})");
    g.materials.push_back(R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})");
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + R"(, "TEXCOORD_0": )" +
                       std::to_string(uv) + R"(}, "indices": )" + std::to_string(i) +
                       R"(, "material": 0, "mode": 4}]})");
    g.nodes.push_back(R"({"mesh": 0, "children": [1]})");
    g.nodes.push_back(R"({"translation": [1, 2, 3]})");
    g.write_binary(d / "good.glb");
    const std::vector<uint8_t> good = read_all(d / "good.glb");
    ASSERT_EQ(assets::load((d / "good.glb").string()).triangles(), 2u);
    int refused = 0, runs = 0;
    // Every byte set to 0xff and to 0, every truncation.
    for (size_t k = 0; k < good.size(); ++k) {
        for (uint8_t v : {uint8_t(0xff), uint8_t(0)}) {
            std::vector<uint8_t> b = good;
            b[k] = v;
            ASSERT_TRUE(loads_or_refuses(d, "m.glb", b, refused)) << "byte " << k;
            ++runs;
        }
        ASSERT_TRUE(loads_or_refuses(d, "t.glb", std::vector<uint8_t>(good.begin(), good.begin() + k), refused))
            << "length " << k;
        ++runs;
    }
    // Random overwrites of 1 to 8 bytes.
    std::mt19937 rng(18);
    for (int r = 0; r < 1000; ++r, ++runs) {
        std::vector<uint8_t> b = good;
        for (int n = 1 + int(rng() % 8); n-- > 0;) b[rng() % b.size()] = uint8_t(rng());
        ASSERT_TRUE(loads_or_refuses(d, "r.glb", b, refused)) << "round " << r;
    }
    std::printf("%d damaged .glb files: %d refused with smash::Error, %d loaded\n", runs, refused, runs - refused);
    EXPECT_GT(refused, runs / 2);
}

TEST(AssetMutation, DamagedObjFilesLoadOrRefuse) {
    const fs::path d = asset_test::scratch("mutation-obj");
    const std::string good = "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nvt 0 0\nvt 1 1\nvn 0 0 1\n"
                             "usemtl a\nf 1/1/1 2/2/1 3/1/1\nf 3/2/1 2/1/1 4/2/1 1/1/1\nl 1 2\np 3\n";
    asset_test::write_text(d / "m.mtl", "newmtl a\nKd 0.5 0.5 0.5\nNs 10\n");
    asset_test::write_text(d / "good.obj", good);
    ASSERT_EQ(assets::load((d / "good.obj").string()).triangles(), 3u);
    int refused = 0, runs = 0;
    const char replacements[] = {'9', '-', '/', ' ', '\n', 'e', '0', 'x'};
    for (size_t k = 0; k < good.size(); ++k)
        for (char c : replacements) {
            std::string b = good;
            b[k] = c;
            ASSERT_TRUE(loads_or_refuses(d, "m.obj", std::vector<uint8_t>(b.begin(), b.end()), refused))
                << "byte " << k << " " << c;
            ++runs;
        }
    std::printf("%d damaged .obj files: %d refused with smash::Error, %d loaded\n", runs, refused, runs - refused);
    EXPECT_GT(refused, 0);
}

}  // namespace
}  // namespace smash
