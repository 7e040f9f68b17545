// smash-render FILE: asset files drawn to EXR (and PNG), --camera and --shader, bad input as exit
// 2 with nothing written, and the 1M-triangle generated .glb loaded and rendered.
#include <cstdio>
#include <fstream>
#include <iterator>

#include <gtest/gtest.h>

#include "files.hpp"

namespace smash {
namespace {

using asset_test::Gltf;
using asset_test::scratch;
namespace fs = std::filesystem;

using asset_test::CliRun;

// smash-render with `args`, after the environment assignments `env` ("NAME=value ...").
CliRun run(const std::string& args, const std::string& env = "") {
    return asset_test::run_command(env + " " + SMASH_RENDER + " " + args);
}

// A quad of two triangles facing +z with a red dielectric material and a camera at z = 3.
fs::path quad_file(const fs::path& dir) {
    Gltf g;
    const int p = g.floats({-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0}, 3, "VEC3");
    const int i = g.indices<uint8_t>({0, 1, 2, 0, 2, 3});
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + R"(}, "indices": )" +
                       std::to_string(i) + R"(, "material": 0}]})");
    g.materials.push_back(R"({"pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.1, 0.1, 1], "metallicFactor": 0}})");
    g.nodes.push_back(R"({"mesh": 0, "children": [1]})");
    g.nodes.push_back(R"({"camera": 0, "translation": [0, 0, 3]})");
    g.cameras.push_back(R"({"type": "perspective", "perspective": {"yfov": 0.9, "znear": 0.1, "zfar": 10}})");
    g.write_embedded(dir / "quad.gltf");
    return dir / "quad.gltf";
}

TEST(SmashRenderAsset, RendersAGltfFile) {
    const fs::path d = scratch("cli-render");
    const fs::path f = quad_file(d);
    const CliRun r =
        run(f.string() + " --width 64 --height 48 --frames 2 --preview --stats --out " + (d / "out").string());
    ASSERT_EQ(r.rc, 0) << r.out;
    EXPECT_NE(r.out.find("1 mesh(es), 2 triangles, 4 vertices, 1 material(s), 0 texture(s), 1 camera(s), 0 light(s)"),
              std::string::npos)
        << r.out;
    for (const char* name : {"quad_0000.exr", "quad_0001.exr", "quad_0000.png"})
        EXPECT_GT(fs::file_size(d / "out" / name), 0u) << name;
    // The default framing sees the whole quad: 1.15 times its bounding sphere fills the height.
    EXPECT_NE(r.out.find("no samples 0"), std::string::npos) << r.out;
}

TEST(SmashRenderAsset, FileCameraAndShaderOverride) {
    const fs::path d = scratch("cli-camera");
    const fs::path f = quad_file(d);
    CliRun r = run(f.string() + " --width 64 --height 48 --camera 0 --shader phong --out " + (d / "a.exr").string());
    ASSERT_EQ(r.rc, 0) << r.out;
    EXPECT_TRUE(fs::exists(d / "a.exr"));
    r = run(f.string() + " --camera 1 --out " + (d / "b.exr").string());
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_NE(r.out.find("--camera 1: " + f.string() + " has 1 camera(s), numbered from 0"), std::string::npos)
        << r.out;
    r = run(f.string() + " --shader velvet --out " + (d / "c.exr").string());
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_NE(r.out.find("--shader: 'velvet' is not a shader an asset can be drawn with (pbr, phong, marble, wood)"),
              std::string::npos)
        << r.out;
    r = run("phong --shader pbr --out " + (d / "d.exr").string());
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_NE(r.out.find("--shader, --camera and --animation are for asset files"), std::string::npos) << r.out;
    for (const char* name : {"b.exr", "c.exr", "d.exr"}) EXPECT_FALSE(fs::exists(d / name)) << name;
}

std::vector<char> file_bytes(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::vector<char>((std::istreambuf_iterator<char>(in)), {});
}

TEST(SmashRenderAsset, ShaderFilesDrawTheSameFrame) {
    const fs::path d = scratch("cli-shader-files");
    const fs::path f = quad_file(d);
    // One capture date for both runs, so that their headers may match.
    const std::string size = " --width 64 --height 48";
    const std::string date = "SOURCE_DATE_EPOCH=1798761600";
    CliRun r =
        run(f.string() + size + " --save-shaders " + (d / "sh").string() + " --out " + (d / "a.exr").string(), date);
    ASSERT_EQ(r.rc, 0) << r.out;
    EXPECT_TRUE(fs::exists(d / "sh" / "quad.0.smsh"));
    r = run(f.string() + size + " --load-shaders " + (d / "sh").string() + " --out " + (d / "b.exr").string(), date);
    ASSERT_EQ(r.rc, 0) << r.out;
    EXPECT_EQ(file_bytes(d / "a.exr"), file_bytes(d / "b.exr"));  // pixels and header, byte for byte
}

TEST(SmashRenderAsset, BadInputExitsTwoAndWritesNothing) {
    const fs::path d = scratch("cli-bad");
    Gltf g;
    const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
    const int i = g.indices<uint16_t>({0, 1, 417});
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + R"(}, "indices": )" +
                       std::to_string(i) + "}]}");
    g.nodes.push_back(R"({"mesh": 0})");
    g.write_binary(d / "bad.glb");
    const CliRun r = run((d / "bad.glb").string() + " --preview --out " + (d / "out").string());
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_NE(
        r.out.find((d / "bad.glb").string() + ": meshes[0].primitives[0].indices[2]: 417 is not below the 3 vertices"),
        std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(d / "out"));
    const CliRun missing = run((d / "none.gltf").string() + " --out " + (d / "out").string());
    EXPECT_EQ(missing.rc, 2) << missing.out;
    EXPECT_NE(missing.out.find("none.gltf"), std::string::npos) << missing.out;
    EXPECT_FALSE(fs::exists(d / "out"));
}

#ifdef SMASH_ASSET_GENERATE
TEST(SmashRenderAsset, MillionTriangleGlbLoadsAndRenders) {
    const fs::path d = scratch("cli-scale");
    const std::string glb = (d / "grid.glb").string();
    ASSERT_EQ(std::system((std::string(SMASH_ASSET_GENERATE) + " " + glb + " > /dev/null").c_str()), 0);
    for (const char* camera : {"", " --camera 0"}) {
        const CliRun r = run(glb + camera + " --width 320 --height 240 --stats --out " + (d / "grid.exr").string());
        ASSERT_EQ(r.rc, 0) << r.out;
        EXPECT_NE(r.out.find("50 mesh(es), 1003522 triangles, 501862 vertices, 50 material(s), 0 texture(s), 1 "
                             "camera(s), 2 light(s)"),
                  std::string::npos)
            << r.out;
        EXPECT_NE(r.out.find("triangles 1003522 (binned"), std::string::npos) << r.out;
        EXPECT_GT(fs::file_size(d / "grid.exr"), 0u);
    }
}
#endif

}  // namespace
}  // namespace smash
