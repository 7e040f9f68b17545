// assets::load_gltf on files the tests write: geometry, transforms, primitive modes, normals,
// cameras, lights, textures, and one file per kind of bad input.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>
#include <gtest/gtest.h>
#include <smash/assets/asset.hpp>
#include <smash/error.hpp>

#include "files.hpp"
#include "load_error.hpp"

namespace smash {
namespace {

using asset_test::Gltf;
using asset_test::scratch;
namespace fs = std::filesystem;
using asset_test::error_of;
using asset_test::expect_error;

// One triangle (z = 0, counter-clockwise seen from +z) with uvs, in a node at `node`.
Gltf triangle(const std::string& node = R"({"mesh": 0})") {
    Gltf g;
    const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
    const int uv = g.floats({0, 0, 1, 0, 0, 1}, 2, "VEC2");
    const int i = g.indices<uint16_t>({0, 1, 2});
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + R"(, "TEXCOORD_0": )" +
                       std::to_string(uv) + R"(}, "indices": )" + std::to_string(i) + "}]}");
    g.nodes.push_back(node);
    return g;
}

TEST(GltfLoad, ReadsATriangleFromEveryKindOfFile) {
    const fs::path d = scratch("kinds");
    const Gltf g = triangle();
    g.write_embedded(d / "embedded.gltf");
    g.write_external(d / "external.gltf", "external.bin");
    g.write_binary(d / "binary.glb");
    for (const char* name : {"embedded.gltf", "external.gltf", "binary.glb"}) {
        SCOPED_TRACE(name);
        const assets::Asset a = assets::load((d / name).string());
        ASSERT_EQ(a.meshes.size(), 1u);
        const assets::Mesh& m = a.meshes[0];
        EXPECT_EQ(m.positions, (std::vector<float>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
        EXPECT_EQ(m.uvs, (std::vector<float>{0, 0, 1, 0, 0, 1}));
        EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2}));
        EXPECT_TRUE(m.normals_computed);
        EXPECT_EQ(m.normals, (std::vector<float>{0, 0, 1, 0, 0, 1, 0, 0, 1}));
        EXPECT_EQ(m.material, -1);
        EXPECT_EQ(a.triangles(), 1u);
    }
}

TEST(GltfLoad, IndicesOf8_16And32Bits) {
    const fs::path d = scratch("index-widths");
    for (int bits : {8, 16, 32}) {
        Gltf g;
        const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, 3, "VEC3");
        const int i = bits == 8    ? g.indices<uint8_t>({0, 1, 2, 2, 1, 3})
                      : bits == 16 ? g.indices<uint16_t>({0, 1, 2, 2, 1, 3})
                                   : g.indices<uint32_t>({0, 1, 2, 2, 1, 3});
        g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + R"(}, "indices": )" +
                           std::to_string(i) + "}]}");
        g.nodes.push_back(R"({"mesh": 0})");
        const fs::path f = d / ("i" + std::to_string(bits) + ".gltf");
        g.write_embedded(f);
        const assets::Asset a = assets::load(f.string());
        ASSERT_EQ(a.meshes.size(), 1u) << bits;
        EXPECT_EQ(a.meshes[0].indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3})) << bits;
    }
}

TEST(GltfLoad, NodeHierarchyWithTrsAndMatrix) {
    const fs::path d = scratch("nodes");
    // nodes[0]: translate (10, 0, 0), rotate 90 degrees about z, scale 2; its child nodes[1]: a
    // matrix translating by (0, 0, 5), holding the mesh.
    Gltf g = triangle(R"({"translation": [10, 0, 0], "rotation": [0, 0, 0.7071067811865476, 0.7071067811865476],
                          "scale": [2, 2, 2], "children": [1]})");
    g.nodes.push_back(R"({"mesh": 0, "matrix": [1,0,0,0, 0,1,0,0, 0,0,1,0, 0,0,5,1]})");
    g.write_embedded(d / "nodes.gltf");
    const assets::Asset a = assets::load((d / "nodes.gltf").string());
    ASSERT_EQ(a.meshes.size(), 1u);
    const glm::dmat4 parent = glm::scale(
        glm::rotate(glm::translate(glm::dmat4(1), glm::dvec3(10, 0, 0)), M_PI / 2, glm::dvec3(0, 0, 1)), glm::dvec3(2));
    const glm::dmat4 world = parent * glm::translate(glm::dmat4(1), glm::dvec3(0, 0, 5));
    const float model[] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    for (int v = 0; v < 3; ++v) {
        const glm::dvec4 w = world * glm::dvec4(model[3 * v], model[3 * v + 1], model[3 * v + 2], 1);
        for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.meshes[0].positions[size_t(3 * v + k)], w[k], 1e-5) << v << " " << k;
    }
    // The normal +z stays +z under a rotation about z.
    EXPECT_NEAR(a.meshes[0].normals[2], 1.0, 1e-6);
}

TEST(GltfLoad, MirroringNodeKeepsFrontFacesCounterClockwise) {
    const fs::path d = scratch("mirror");
    triangle(R"({"mesh": 0, "scale": [-1, 1, 1]})").write_embedded(d / "m.gltf");
    const assets::Asset a = assets::load((d / "m.gltf").string());
    EXPECT_EQ(a.meshes[0].indices, (std::vector<uint32_t>{0, 2, 1}));
    EXPECT_NEAR(a.meshes[0].normals[2], 1.0, 1e-6);  // area-weighted from the file's winding, then mirrored
}

TEST(GltfLoad, StripsAndFansBecomeTriangleListsAndPointsAndLinesAreCounted) {
    const fs::path d = scratch("modes");
    Gltf g;
    const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 0, 2, 0}, 3, "VEC3");
    const int i = g.indices<uint32_t>({0, 1, 2, 3, 4});
    auto prim = [&](int mode) {
        return R"({"attributes": {"POSITION": )" + std::to_string(p) + R"(}, "indices": )" + std::to_string(i) +
               R"(, "mode": )" + std::to_string(mode) + "}";
    };
    g.meshes.push_back("{\"primitives\": [" + prim(5) + ", " + prim(6) + ", " + prim(0) + ", " + prim(1) + ", " +
                       prim(3) + "]}");
    g.nodes.push_back(R"({"mesh": 0})");
    g.write_embedded(d / "modes.gltf");
    const assets::Asset a = assets::load((d / "modes.gltf").string());
    ASSERT_EQ(a.meshes.size(), 2u);
    // Strip 0 1 2 3 4: (0 1 2), (2 1 3), (2 3 4), as GL alternates the winding.
    EXPECT_EQ(a.meshes[0].indices, (std::vector<uint32_t>{0, 1, 2, 2, 1, 3, 2, 3, 4}));
    // Fan: (0 1 2), (0 2 3), (0 3 4).
    EXPECT_EQ(a.meshes[1].indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4}));
    EXPECT_EQ(a.points_skipped, 5u);
    EXPECT_EQ(a.lines_skipped, 2u + 4u);  // LINES: 2 of 5 indices' pairs; LINE_STRIP: 4 segments
}

TEST(GltfLoad, MissingNormalsAreAreaWeighted) {
    const fs::path d = scratch("normals");
    // Two triangles sharing vertex 0: a large one in z = 0 (normal +z, area 2) and a small one
    // in x = 0 (normal +x, area 0.5); vertex 0's normal leans 4:1 towards +z.
    Gltf g;
    const int p = g.floats({0, 0, 0, 2, 0, 0, 0, 2, 0, 0, 1, 0, 0, 0, 1}, 3, "VEC3");
    const int i = g.indices<uint16_t>({0, 1, 2, 0, 3, 4});
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + R"(}, "indices": )" +
                       std::to_string(i) + "}]}");
    g.nodes.push_back(R"({"mesh": 0})");
    g.write_embedded(d / "n.gltf");
    const assets::Asset a = assets::load((d / "n.gltf").string());
    const glm::dvec3 expected = glm::normalize(glm::dvec3(1, 0, 4));  // twice the areas: 1 along x, 4 along z
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(a.meshes[0].normals[size_t(k)], expected[k], 1e-6);
    EXPECT_NEAR(a.meshes[0].normals[3 * 1 + 2], 1.0, 1e-6);
    EXPECT_NEAR(a.meshes[0].normals[3 * 3 + 0], 1.0, 1e-6);
}

TEST(GltfLoad, CamerasAndPunctualLights) {
    const fs::path d = scratch("camera-light");
    Gltf g = triangle(R"({"mesh": 0, "children": [1, 2]})");
    g.nodes.push_back(R"({"camera": 0, "translation": [0, 0, 4]})");
    g.nodes.push_back(R"({"extensions": {"KHR_lights_punctual": {"light": 0}}, "translation": [1, 2, 3]})");
    g.cameras.push_back(
        R"({"type": "perspective", "perspective": {"yfov": 0.5, "znear": 0.1, "zfar": 50, "aspectRatio": 1.5}})");
    g.top_extra = R"("extensionsUsed": ["KHR_lights_punctual"], "extensions": {"KHR_lights_punctual": {"lights": [
                     {"type": "point", "color": [1, 0.5, 0.25], "intensity": 20}]}},)";
    g.write_embedded(d / "cl.gltf");
    const assets::Asset a = assets::load((d / "cl.gltf").string());
    ASSERT_EQ(a.cameras.size(), 1u);
    EXPECT_FLOAT_EQ(a.cameras[0].yfov_radians, 0.5f);
    EXPECT_FLOAT_EQ(a.cameras[0].aspect, 1.5f);
    EXPECT_FLOAT_EQ(a.cameras[0].world[3][2], 4.0f);
    ASSERT_EQ(a.lights.size(), 1u);
    EXPECT_EQ(a.lights[0].type, assets::Light::Type::Point);
    EXPECT_EQ(a.lights[0].position, glm::vec3(1, 2, 3));
    EXPECT_EQ(a.lights[0].color, glm::vec3(1, 0.5f, 0.25f));
    EXPECT_FLOAT_EQ(a.lights[0].intensity, 20.0f);
}

TEST(GltfLoad, MaterialWithPngTextureAndSampler) {
    const fs::path d = scratch("texture");
    Gltf g = triangle();
    std::vector<uint8_t> texels;
    for (int i = 0; i < 4 * 3 * 2; ++i) texels.push_back(uint8_t(i * 10));
    asset_test::write_bytes(d / "t.png", asset_test::png_rgba8(3, 2, texels).data(),
                            asset_test::png_rgba8(3, 2, texels).size());
    g.images.push_back(R"({"uri": "t.png"})");
    g.samplers.push_back(R"({"wrapS": 33071, "wrapT": 33648, "minFilter": 9728})");
    g.textures.push_back(R"({"source": 0, "sampler": 0})");
    g.materials.push_back(R"({"name": "m", "pbrMetallicRoughness": {"baseColorFactor": [0.5, 0.25, 1, 1],
        "metallicFactor": 0.3, "roughnessFactor": 0.7, "baseColorTexture": {"index": 0}}, "emissiveFactor": [0.1, 0.2, 0.3],
        "extensions": {"KHR_materials_emissive_strength": {"emissiveStrength": 4}}})");
    g.meshes[0].insert(g.meshes[0].size() - 3, R"(, "material": 0)");
    g.write_embedded(d / "tex.gltf");
    const assets::Asset a = assets::load((d / "tex.gltf").string());
    ASSERT_EQ(a.materials.size(), 1u);
    const assets::Material& m = a.materials[0];
    EXPECT_EQ(m.base_color, glm::vec4(0.5f, 0.25f, 1, 1));
    EXPECT_FLOAT_EQ(m.metallic, 0.3f);
    EXPECT_FLOAT_EQ(m.roughness, 0.7f);
    EXPECT_EQ(m.emissive, glm::vec3(0.1f, 0.2f, 0.3f) * 4.0f);  // KHR_materials_emissive_strength
    ASSERT_EQ(m.base_color_texture, 0);
    const assets::Texture& t = a.textures[0];
    EXPECT_EQ(t.width, 3);
    EXPECT_EQ(t.height, 2);
    EXPECT_EQ(t.rgba8, texels);
    EXPECT_TRUE(t.srgb);
    EXPECT_EQ(t.wrap_s, ir::Wrap::Clamp);
    EXPECT_EQ(t.wrap_t, ir::Wrap::Mirror);
    EXPECT_EQ(t.filter, ir::Filter::Nearest);
    EXPECT_EQ(t.mip, ir::MipFilter::None);
    EXPECT_EQ(a.meshes[0].material, 0);
}

// ---- Bad input: one file per case, each an Error naming the file and the element. -----------

TEST(GltfBadInput, IndexOutOfRange) {
    const fs::path d = scratch("bad-index");
    Gltf g;
    const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
    const int i = g.indices<uint16_t>({0, 1, 2, 2, 1, 9001});
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + R"(}, "indices": )" +
                       std::to_string(i) + "}]}");
    g.nodes.push_back(R"({"mesh": 0})");
    g.write_embedded(d / "f.gltf");
    expect_error(d / "f.gltf", "meshes[0].primitives[0].indices[5]: 9001 is not below the 3 vertices");
}

TEST(GltfBadInput, AccessorPastItsBufferView) {
    const fs::path d = scratch("bad-accessor");
    Gltf g = triangle();
    g.accessors[0] = R"({"bufferView": 0, "byteOffset": 4, "componentType": 5126, "count": 3, "type": "VEC3"})";
    g.write_embedded(d / "f.gltf");
    expect_error(d / "f.gltf",
                 "accessors[0] (meshes[0].primitives[0].attributes.POSITION): 3 elements of 12 bytes, 12 apart "
                 "from byte 4, run past the 36 bytes of bufferViews[0]");
}

TEST(GltfBadInput, BillionElementAccessorInASmallFile) {
    const fs::path d = scratch("bad-huge");
    Gltf g = triangle();
    g.accessors[0] = R"({"bufferView": 0, "componentType": 5126, "count": 1000000000, "type": "VEC3"})";
    g.write_binary(d / "f.glb");
    EXPECT_LT(fs::file_size(d / "f.glb"), 1024u);
    expect_error(d / "f.glb",
                 "accessors[0] (meshes[0].primitives[0].attributes.POSITION): 1000000000 elements of 12 bytes");
}

TEST(GltfBadInput, MissingBufferFile) {
    const fs::path d = scratch("bad-missing-bin");
    triangle().write_external(d / "f.gltf", "f.bin");
    fs::remove(d / "f.bin");
    expect_error(d / "f.gltf", "f.bin");
}

TEST(GltfBadInput, ShortBufferFile) {
    const fs::path d = scratch("bad-short-bin");
    const Gltf g = triangle();
    g.write_external(d / "f.gltf", "f.bin");
    fs::resize_file(d / "f.bin", g.bin.data.size() - 8);
    const std::string e = error_of(d / "f.gltf");
    EXPECT_NE(e.find((d / "f.gltf").string()), std::string::npos) << e;
    EXPECT_NE(e.find("f.bin"), std::string::npos) << e;
}

TEST(GltfBadInput, NonFinitePosition) {
    const fs::path d = scratch("bad-nan");
    Gltf g;
    const int p = g.floats({0, 0, 0, 1, 0, 0, 0, NAN, 0}, 3, "VEC3");
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + "}}]}");
    g.nodes.push_back(R"({"mesh": 0})");
    g.write_binary(d / "f.glb");
    expect_error(d / "f.glb", "meshes[0].primitives[0].attributes.POSITION[2]: (0, nan, 0) is not finite");
}

// A material whose alphaMode is none of glTF's three, or whose alphaCutoff is negative.
TEST(GltfBadInput, AlphaModeOrCutoffOutsideTheSpec) {
    const char* cases[][2] = {
        {R"("alphaMode": "CUTOUT")", "materials[0].alphaMode: 'CUTOUT' is not one of OPAQUE, MASK and BLEND"},
        {R"("alphaMode": "MASK", "alphaCutoff": -0.25)", "materials[0].alphaCutoff: -0.25 is not a finite value >= 0"}};
    for (const auto& c : cases) {
        const fs::path d = scratch("bad-alpha");
        Gltf g;
        const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
        g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) +
                           R"(}, "material": 0}]})");
        g.nodes.push_back(R"({"mesh": 0})");
        g.materials.push_back(std::string("{") + c[0] + "}");
        g.write_binary(d / "f.glb");
        expect_error(d / "f.glb", c[1]);
    }
}

TEST(GltfBadInput, CycleInTheNodeGraph) {
    const fs::path d = scratch("bad-cycle");
    Gltf g = triangle(R"({"mesh": 0, "children": [1]})");
    g.nodes.push_back(R"({"children": [2]})");
    g.nodes.push_back(R"({"children": [1]})");
    g.write_embedded(d / "f.gltf");
    expect_error(d / "f.gltf", "the node graph has a cycle: nodes[1] -> nodes[2] -> nodes[1]");
}

TEST(GltfBadInput, UnsupportedRequiredExtension) {
    const fs::path d = scratch("bad-extension");
    Gltf g = triangle();
    g.top_extra =
        R"("extensionsUsed": ["KHR_draco_mesh_compression"], "extensionsRequired": ["KHR_draco_mesh_compression"],)";
    g.write_embedded(d / "f.gltf");
    expect_error(
        d / "f.gltf",
        "extensionsRequired: 'KHR_draco_mesh_compression' is required by the file and smash does not implement it");
}

TEST(GltfBadInput, TextureThatFailsToDecode) {
    const fs::path d = scratch("bad-image");
    Gltf g = triangle();
    std::vector<uint8_t> png = asset_test::png_rgba8(4, 4, std::vector<uint8_t>(64, 200));
    png.resize(png.size() - 30);  // cut inside the pixel data
    asset_test::write_bytes(d / "cut.png", png.data(), png.size());
    g.images.push_back(R"({"uri": "cut.png"})");
    g.textures.push_back(R"({"source": 0})");
    g.materials.push_back(R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})");
    g.meshes[0].insert(g.meshes[0].size() - 3, R"(, "material": 0)");
    g.write_embedded(d / "f.gltf");
    expect_error(d / "f.gltf", "images[0] 'cut.png': the PNG image (4x4) fails to decode");
}

TEST(GltfBadInput, ImageLargerThanTheLimitIsRefusedFromItsHeader) {
    const fs::path d = scratch("bad-image-size");
    Gltf g = triangle();
    // A 20-byte-data PNG whose header declares 60000 x 60000 pixels.
    std::vector<uint8_t> png = asset_test::png_rgba8(1, 1, {1, 2, 3, 4});
    for (int k : {16, 20})
        png[size_t(k)] = 0, png[size_t(k + 1)] = 0, png[size_t(k + 2)] = 0xea, png[size_t(k + 3)] = 0x60;
    asset_test::write_bytes(d / "big.png", png.data(), png.size());
    g.images.push_back(R"({"uri": "big.png"})");
    g.write_embedded(d / "f.gltf");
    expect_error(d / "f.gltf", "images[0] 'big.png': the PNG header declares 60000x60000 pixels, over the limit");
}

TEST(GltfBadInput, MissingTexCoordsWhereATextureNeedsThem) {
    const fs::path d = scratch("bad-no-uv");
    Gltf g;
    const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) +
                       R"(}, "material": 0}]})");
    g.nodes.push_back(R"({"mesh": 0})");
    asset_test::write_bytes(d / "t.png", asset_test::png_rgba8(1, 1, {1, 2, 3, 4}).data(),
                            asset_test::png_rgba8(1, 1, {1, 2, 3, 4}).size());
    g.images.push_back(R"({"uri": "t.png"})");
    g.textures.push_back(R"({"source": 0})");
    g.materials.push_back(R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})");
    g.write_embedded(d / "f.gltf");
    expect_error(d / "f.gltf",
                 "meshes[0].primitives[0] has no TEXCOORD_0, but its material materials[0] reads a texture");
}

TEST(GltfBadInput, TooManyInstancedTrianglesAreRefusedBeforeAllocating) {
    const fs::path d = scratch("bad-instances");
    Gltf g = triangle(R"({"children": [1, 2, 3]})");
    for (int k = 0; k < 3; ++k) g.nodes.push_back(R"({"mesh": 0})");
    g.write_embedded(d / "f.gltf");
    assets::LoadOptions o;
    o.max_triangles = 2;
    try {
        assets::load((d / "f.gltf").string(), o);
        FAIL() << "no error";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("the scene instances over 2 triangles (at meshes[0] in nodes[3])"),
                  std::string::npos)
            << e.what();
    }
}

TEST(GltfBadInput, NotAGltfFile) {
    const fs::path d = scratch("bad-json");
    asset_test::write_text(d / "f.gltf", "{\"asset\": ");
    expect_error(d / "f.gltf", "read as glTF JSON");
    asset_test::write_text(d / "g.glb", "glTF");
    expect_error(d / "g.glb", "read as binary glTF");
}

}  // namespace
}  // namespace smash

namespace smash {
namespace {

TEST(GltfLoad, JpegTexture) {
    const fs::path d = asset_test::scratch("jpeg");
    Gltf g = triangle();
    const std::vector<uint8_t> jpeg = asset_test::jpeg_grey8x8_200();
    asset_test::write_bytes(d / "grey.jpg", jpeg.data(), jpeg.size());
    g.images.push_back(R"({"uri": "grey.jpg"})");
    g.textures.push_back(R"({"source": 0})");
    g.materials.push_back(R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}})");
    g.meshes[0].insert(g.meshes[0].size() - 3, R"(, "material": 0)");
    g.write_embedded(d / "f.gltf");
    const assets::Asset a = assets::load((d / "f.gltf").string());
    ASSERT_EQ(a.textures.size(), 1u);
    const assets::Texture& t = a.textures[0];
    ASSERT_EQ(t.width, 8);
    ASSERT_EQ(t.height, 8);
    for (size_t i = 0; i < t.rgba8.size(); ++i) EXPECT_NEAR(int(t.rgba8[i]), i % 4 == 3 ? 255 : 200, 1) << i;
}

}  // namespace
}  // namespace smash

namespace smash {
namespace {

// A triangle with uv = (x, y) and a normal map: dP/du = +x, dP/dv = +y, normal +z. The tangent
// is +x; up the image is decreasing v, so the bitangent cross(n, t) * w = +y * w must be -y.
Gltf normal_mapped(bool with_tangents) {
    Gltf g = triangle();
    if (with_tangents) {
        const int t = g.floats({0, 1, 0, 1, 0, 1, 0, 1, 0, 1, 0, 1}, 4, "VEC4");
        g.meshes[0].insert(g.meshes[0].find("\"TEXCOORD_0\""), "\"TANGENT\": " + std::to_string(t) + ", ");
    }
    g.images.push_back(R"({"uri": "n.png"})");
    g.textures.push_back(R"({"source": 0})");
    g.materials.push_back(R"({"normalTexture": {"index": 0, "scale": 0.5}})");
    g.meshes[0].insert(g.meshes[0].size() - 3, R"(, "material": 0)");
    return g;
}

TEST(GltfLoad, TangentsForNormalMapsComputedOrRead) {
    const fs::path d = asset_test::scratch("tangents");
    const std::vector<uint8_t> png = asset_test::png_rgba8(1, 1, {128, 128, 255, 255});
    asset_test::write_bytes(d / "n.png", png.data(), png.size());
    normal_mapped(false).write_embedded(d / "computed.gltf");
    normal_mapped(true).write_embedded(d / "read.gltf");
    const assets::Asset a = assets::load((d / "computed.gltf").string());
    ASSERT_EQ(a.materials[0].normal_texture, 0);
    EXPECT_FLOAT_EQ(a.materials[0].normal_scale, 0.5f);
    ASSERT_EQ(a.meshes[0].tangents.size(), 12u);
    EXPECT_TRUE(a.meshes[0].tangents_computed);
    for (int v = 0; v < 3; ++v)
        EXPECT_EQ(std::vector<float>(a.meshes[0].tangents.begin() + 4 * v, a.meshes[0].tangents.begin() + 4 * v + 4),
                  (std::vector<float>{1, 0, 0, -1}))
            << v;
    const assets::Asset b = assets::load((d / "read.gltf").string());
    EXPECT_FALSE(b.meshes[0].tangents_computed);
    EXPECT_EQ(std::vector<float>(b.meshes[0].tangents.begin(), b.meshes[0].tangents.begin() + 4),
              (std::vector<float>{0, 1, 0, 1}));
    // A mirroring node flips the handedness.
    Gltf m = normal_mapped(false);
    m.nodes[0] = R"({"mesh": 0, "scale": [1, 1, -1]})";
    m.write_embedded(d / "mirrored.gltf");
    EXPECT_EQ(assets::load((d / "mirrored.gltf").string()).meshes[0].tangents[3], 1.0f);
}

}  // namespace
}  // namespace smash
