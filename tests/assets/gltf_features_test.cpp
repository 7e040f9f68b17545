// assets::load_gltf on COLOR_0, TEXCOORD_1, morph targets and skins (files the tests write), and
// one file per kind of bad input in them.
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

// One triangle's primitive with POSITION and the extra attributes `more` (", \"NAME\": index").
std::string primitive(int position, const std::string& more, const std::string& rest = "") {
    return R"({"attributes": {"POSITION": )" + std::to_string(position) + more + "}" + rest + "}";
}

void expect_near(const std::vector<float>& got, const std::vector<float>& want, double tolerance = 1e-6) {
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], tolerance) << "[" << i << "]";
}

TEST(GltfLoad, VertexColoursOfFloatsBytesAndShorts) {
    const fs::path d = scratch("colors");
    Gltf g;
    const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
    const int rgb = g.floats({1, 0.5f, 0.25f, 0, 1, 0, 0.2f, 0.4f, 0.6f}, 3, "VEC3");
    const int rgba8 = g.integers<uint8_t>({255, 0, 51, 255, 0, 255, 0, 102, 255, 255, 255, 0}, 4, "VEC4", true);
    const int rgba16 =
        g.integers<uint16_t>({65535, 0, 0, 65535, 0, 65535, 0, 13107, 0, 0, 65535, 65535}, 4, "VEC4", true);
    for (int c : {rgb, rgba8, rgba16}) {
        g.meshes.push_back(R"({"primitives": [)" + primitive(p, R"(, "COLOR_0": )" + std::to_string(c)) + "]}");
        g.nodes.push_back(R"({"mesh": )" + std::to_string(g.meshes.size() - 1) + "}");
    }
    g.scene_nodes = "[0, 1, 2]";
    g.write_binary(d / "f.glb");
    const assets::Asset a = assets::load((d / "f.glb").string());
    ASSERT_EQ(a.meshes.size(), 3u);
    expect_near(a.meshes[0].colors, {1, 0.5f, 0.25f, 1, 0, 1, 0, 1, 0.2f, 0.4f, 0.6f, 1});  // VEC3: alpha 1
    expect_near(a.meshes[1].colors, {1, 0, 0.2f, 1, 0, 1, 0, 0.4f, 1, 1, 1, 0});
    expect_near(a.meshes[2].colors, {1, 0, 0, 1, 0, 1, 0, 0.2f, 0, 0, 1, 1});
    // No COLOR_0: no colours.
    Gltf plain;
    const int q = plain.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
    plain.meshes.push_back(R"({"primitives": [)" + primitive(q, "") + "]}");
    plain.nodes.push_back(R"({"mesh": 0})");
    plain.write_binary(d / "plain.glb");
    EXPECT_TRUE(assets::load((d / "plain.glb").string()).meshes[0].colors.empty());
}

// A triangle with TEXCOORD_0 and TEXCOORD_1 and a material whose maps read the sets given
// (base colour, occlusion), each a 1x1 PNG.
Gltf two_uv_sets(const fs::path& d, int base_set, int occlusion_set, bool with_uv1 = true) {
    Gltf g;
    const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
    const int uv0 = g.floats({0, 0, 1, 0, 0, 1}, 2, "VEC2");
    const int uv1 = g.floats({0.5f, 0.5f, 0.75f, 0.5f, 0.5f, 0.75f}, 2, "VEC2");
    g.meshes.push_back(R"({"primitives": [)" +
                       primitive(p,
                                 R"(, "TEXCOORD_0": )" + std::to_string(uv0) +
                                     (with_uv1 ? R"(, "TEXCOORD_1": )" + std::to_string(uv1) : std::string()),
                                 R"(, "material": 0)") +
                       "]}");
    g.nodes.push_back(R"({"mesh": 0})");
    const std::vector<uint8_t> png = asset_test::png_rgba8(1, 1, {200, 100, 50, 255});
    asset_test::write_bytes(d / "t.png", png.data(), png.size());
    g.images.push_back(R"({"uri": "t.png"})");
    g.textures.push_back(R"({"source": 0})");
    g.materials.push_back(R"({"pbrMetallicRoughness": {"baseColorTexture": {"index": 0, "texCoord": )" +
                          std::to_string(base_set) + R"(}}, "occlusionTexture": {"index": 0, "texCoord": )" +
                          std::to_string(occlusion_set) + "}}");
    return g;
}

TEST(GltfLoad, TexCoord1IsReadForTheMapsThatNameIt) {
    const fs::path d = scratch("uv1");
    two_uv_sets(d, 0, 1).write_embedded(d / "f.gltf");
    const assets::Asset a = assets::load((d / "f.gltf").string());
    ASSERT_EQ(a.meshes.size(), 1u);
    EXPECT_EQ(a.materials[0].base_color_uv, 0);
    EXPECT_EQ(a.materials[0].occlusion_uv, 1);
    EXPECT_TRUE(a.materials[0].uses_texcoord_set(0));
    EXPECT_TRUE(a.materials[0].uses_texcoord_set(1));
    EXPECT_EQ(a.meshes[0].uvs, (std::vector<float>{0, 0, 1, 0, 0, 1}));
    EXPECT_EQ(a.meshes[0].uvs1, (std::vector<float>{0.5f, 0.5f, 0.75f, 0.5f, 0.5f, 0.75f}));
    for (const std::string& n : a.notes) EXPECT_EQ(n.find("TEXCOORD"), std::string::npos) << n;
    // No map on set 1: the file's TEXCOORD_1 is not read.
    const fs::path d0 = scratch("uv1-unused");
    two_uv_sets(d0, 0, 0).write_embedded(d0 / "f.gltf");
    const assets::Asset b = assets::load((d0 / "f.gltf").string());
    EXPECT_FALSE(b.materials[0].uses_texcoord_set(1));
    EXPECT_TRUE(b.meshes[0].uvs1.empty());
}

TEST(GltfBadInput, TexCoordSetsSmashDoesNotReadOrTheFileLacks) {
    {
        const fs::path d = scratch("bad-uv-set");
        two_uv_sets(d, 2, 0).write_embedded(d / "f.gltf");
        expect_error(d / "f.gltf",
                     "materials[0].pbrMetallicRoughness.baseColorTexture.texCoord: 2 names TEXCOORD_2; smash reads "
                     "TEXCOORD_0 and TEXCOORD_1");
    }
    {
        const fs::path d = scratch("bad-no-uv1");
        two_uv_sets(d, 0, 1, false).write_embedded(d / "f.gltf");
        expect_error(d / "f.gltf",
                     "meshes[0].primitives[0] has no TEXCOORD_1, but its material materials[0] reads a texture "
                     "with texCoord 1");
    }
}

TEST(GltfBadInput, VertexColoursOfTheWrongTypeCountOrEncoding) {
    struct Case {
        const char* name;
        std::string expected;
    };
    const Case cases[] = {
        {"vec2", "COLOR_0) is VEC2; meshes[0].primitives[0].attributes.COLOR_0 needs VEC3 or VEC4"},
        {"count", "meshes[0].primitives[0].attributes.COLOR_0 has 2 elements, POSITION 3"},
        {"unnormalized",
         "accessors[1] (meshes[0].primitives[0].attributes.COLOR_0) holds unsigned integers that are not normalized"},
        {"nan", "meshes[0].primitives[0].attributes.COLOR_0[1]: (0, nan, 0) is not finite"}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const fs::path d = scratch(std::string("bad-color-") + c.name);
        Gltf g;
        const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
        const std::string n = c.name;
        const int col = n == "vec2"    ? g.floats({1, 1, 1, 1, 1, 1}, 2, "VEC2")
                        : n == "count" ? g.floats({1, 1, 1, 1, 1, 1}, 3, "VEC3")
                        : n == "unnormalized"
                            ? g.integers<uint8_t>({255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255}, 4, "VEC4", false)
                            : g.floats({1, 1, 1, 0, NAN, 0, 1, 1, 1}, 3, "VEC3");
        g.meshes.push_back(R"({"primitives": [)" + primitive(p, R"(, "COLOR_0": )" + std::to_string(col)) + "]}");
        g.nodes.push_back(R"({"mesh": 0})");
        g.write_binary(d / "f.glb");
        expect_error(d / "f.glb", c.expected);
    }
}

// A triangle with NORMAL, one morph target moving vertex 2 by +1 in z and tilting its normal,
// and a second target moving vertex 1 by +1 in x; `weights` on the mesh, `node_weights` on the node.
Gltf morphed(const std::string& weights, const std::string& node_weights) {
    Gltf g;
    const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
    const int n = g.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, 3, "VEC3");
    const int t0 = g.floats({0, 0, 0, 0, 0, 0, 0, 0, 1}, 3, "VEC3");
    const int tn = g.floats({0, 0, 0, 0, 0, 0, 1, 0, -1}, 3, "VEC3");
    const int t1 = g.floats({0, 0, 0, 1, 0, 0, 0, 0, 0}, 3, "VEC3");
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + R"(, "NORMAL": )" +
                       std::to_string(n) + R"(}, "targets": [{"POSITION": )" + std::to_string(t0) + R"(, "NORMAL": )" +
                       std::to_string(tn) + R"(}, {"POSITION": )" + std::to_string(t1) + "}]}]" +
                       (weights.empty() ? "" : R"(, "weights": )" + weights) + "}");
    g.nodes.push_back(R"({"mesh": 0)" + (node_weights.empty() ? std::string() : R"(, "weights": )" + node_weights) +
                      "}");
    return g;
}

TEST(GltfLoad, MorphTargetsWithTheMeshsOrTheNodesWeights) {
    const fs::path d = scratch("morph");
    morphed("[0.5, 0.25]", "").write_binary(d / "mesh.glb");
    const assets::Asset a = assets::load((d / "mesh.glb").string());
    ASSERT_EQ(a.meshes.size(), 1u);
    EXPECT_TRUE(a.meshes[0].morphed);
    expect_near(a.meshes[0].positions, {0, 0, 0, 1.25f, 0, 0, 0, 1, 0.5f});
    // Vertex 2's normal: (0, 0, 1) + 0.5 (1, 0, -1) = (0.5, 0, 0.5), made unit.
    expect_near(a.meshes[0].normals, {0, 0, 1, 0, 0, 1, float(M_SQRT1_2), 0, float(M_SQRT1_2)});
    // The node's weights win over the mesh's.
    morphed("[0.5, 0.25]", "[0, 1]").write_binary(d / "node.glb");
    expect_near(assets::load((d / "node.glb").string()).meshes[0].positions, {0, 0, 0, 2, 0, 0, 0, 1, 0});
    // No weights: every weight 0, the base shape.
    morphed("", "").write_binary(d / "none.glb");
    const assets::Asset c = assets::load((d / "none.glb").string());
    EXPECT_FALSE(c.meshes[0].morphed);
    expect_near(c.meshes[0].positions, {0, 0, 0, 1, 0, 0, 0, 1, 0});
}

TEST(GltfBadInput, MorphWeightsOrTargetsThatDoNotFit) {
    {
        const fs::path d = scratch("bad-morph-weights");
        morphed("[0.5]", "").write_binary(d / "f.glb");
        expect_error(d / "f.glb", "meshes[0].weights has 1 values, but meshes[0].primitives[0] has 2 morph targets");
    }
    {
        const fs::path d = scratch("bad-morph-node-weights");
        morphed("[0.5, 0.25]", "[1, 2, 3]").write_binary(d / "f.glb");
        expect_error(d / "f.glb", "nodes[0].weights has 3 values, but meshes[0].primitives[0] has 2 morph targets");
    }
    {
        const fs::path d = scratch("bad-morph-count");
        Gltf g = morphed("[0.5, 0.25]", "");
        g.accessors[4] = R"({"bufferView": 4, "componentType": 5126, "count": 2, "type": "VEC3"})";
        g.write_binary(d / "f.glb");
        expect_error(d / "f.glb", "meshes[0].primitives[0].targets[1].POSITION has 2 elements, POSITION 3");
    }
    {
        const fs::path d = scratch("bad-morph-nan");
        Gltf g;
        const int p = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
        const int t = g.floats({0, 0, 0, 0, 0, NAN, 0, 0, 0}, 3, "VEC3");
        g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) +
                           R"(}, "targets": [{"POSITION": )" + std::to_string(t) + R"(}]}], "weights": [1]})");
        g.nodes.push_back(R"({"mesh": 0})");
        g.write_binary(d / "f.glb");
        expect_error(d / "f.glb", "meshes[0].primitives[0].targets[0].POSITION[1]: (0, 0, nan) is not finite");
    }
}

// A skinned strip along x: vertices at x = 0, 1.5 and 2 (and y = 1 above the last), joint 0 at
// the origin, joint 1 (its child) at x = 1, bent by 90 degrees about z. Vertex 0 follows joint 0,
// vertex 1 both half and half, vertices 2 and 3 joint 1. The mesh's node is moved, which the
// skin ignores.
struct Skinned {
    Gltf g;
    int joints = -1, weights = -1;
};
Skinned skinned(const std::vector<uint8_t>& joints, const std::vector<float>& weights,
                const std::string& skin_json = "") {
    Skinned s;
    Gltf& g = s.g;
    const int p = g.floats({0, 0, 0, 1.5f, 0, 0, 2, 0, 0, 2, 1, 0}, 3, "VEC3");
    const int n = g.floats({0, 0, 1, 0, 0, 1, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
    s.joints = g.integers<uint8_t>(joints, 4, "VEC4", false);
    s.weights = g.floats(weights, 4, "VEC4");
    // Inverse bind matrices: joint 0's is the identity, joint 1's a translation by -1 in x.
    const int ibm = g.floats(
        {1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, -1, 0, 0, 1}, 16, "MAT4");
    const int idx = g.indices<uint16_t>({0, 1, 3, 1, 2, 3});
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + R"(, "NORMAL": )" +
                       std::to_string(n) + R"(, "JOINTS_0": )" + std::to_string(s.joints) + R"(, "WEIGHTS_0": )" +
                       std::to_string(s.weights) + R"(}, "indices": )" + std::to_string(idx) + "}]}");
    g.nodes.push_back(R"({"mesh": 0, "skin": 0, "translation": [5, 5, 5]})");
    g.nodes.push_back(R"({"children": [2]})");
    g.nodes.push_back(R"({"translation": [1, 0, 0], "rotation": [0, 0, 0.7071067812, 0.7071067812]})");
    g.scene_nodes = "[0, 1]";
    g.top_extra = skin_json.empty()
                      ? R"("skins": [{"joints": [1, 2], "inverseBindMatrices": )" + std::to_string(ibm) + "}],"
                      : skin_json;
    return s;
}

TEST(GltfLoad, SkinPosedByItsJointsNodeTransforms) {
    const fs::path d = scratch("skin");
    skinned({0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0})
        .g.write_binary(d / "f.glb");
    const assets::Asset a = assets::load((d / "f.glb").string());
    ASSERT_EQ(a.meshes.size(), 1u);
    const assets::Mesh& m = a.meshes[0];
    EXPECT_TRUE(m.skinned);
    // Joint 1's matrix: T(1, 0, 0) R(90 about z) T(-1, 0, 0). (1.5, 0, 0) goes half to (1.5, 0, 0),
    // half to (1, 0.5, 0); (2, 0, 0) to (1, 1, 0); (2, 1, 0) to (0, 1, 0). The node's (5, 5, 5) is ignored.
    expect_near(m.positions, {0, 0, 0, 1.25f, 0.25f, 0, 1, 1, 0, 0, 1, 0}, 1e-6);
    // Normals turn with the joints: +x on joint 1 becomes +y, +y becomes -x; +z stays.
    expect_near(m.normals, {0, 0, 1, 0, 0, 1, 0, 1, 0, -1, 0, 0}, 1e-6);
    for (const std::string& n : a.notes) EXPECT_EQ(n.find("skin"), std::string::npos) << n;
}

TEST(GltfBadInput, SkinsWithJointsOrWeightsOutOfRange) {
    const std::vector<uint8_t> joints = {0, 0, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    const std::vector<float> weights = {1, 0, 0, 0, 0.5f, 0.5f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0};
    struct Case {
        const char* name;
        std::vector<uint8_t> joints;
        std::vector<float> weights;
        std::string skin, expected;
    };
    const Case cases[] = {
        {"joint-index",
         {0, 0, 0, 0, 0, 7, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0},
         weights,
         "",
         "meshes[0].primitives[0].attributes.JOINTS_0[1]: joint 7 is not below the 2 joints of skins[0]"},
        {"negative-weight",
         joints,
         {1, 0, 0, 0, 1.5f, -0.5f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0},
         "",
         "meshes[0].primitives[0].attributes.WEIGHTS_0[1]: weight -0.5 is negative"},
        {"zero-weights",
         joints,
         {1, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0},
         "",
         "meshes[0].primitives[0].attributes.WEIGHTS_0[1]: the vertex's weights sum to 0"},
        {"nan-weight",
         joints,
         {1, 0, 0, 0, NAN, 0.5f, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0},
         "",
         "meshes[0].primitives[0].attributes.WEIGHTS_0[1]: (nan, 0.5, 0, 0) is not finite"},
        {"joint-node", joints, weights, R"("skins": [{"joints": [1, 99]}],)",
         "skins[0].joints[1]: 99 is not below the 3 nodes"},
        {"matrices-of-the-wrong-type", joints, weights, R"("skins": [{"joints": [1, 2], "inverseBindMatrices": 2}],)",
         "accessors[2] (skins[0].inverseBindMatrices) is VEC4; skins[0].inverseBindMatrices needs MAT4"},
        {"no-skin", joints, weights, R"("skins": [],)", "nodes[0].skin: 0 is not below the 0 skins"},
        {"no-joints", joints, weights, R"("skins": [{"joints": []}],)", "skins[0] has no joints"}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const fs::path d = scratch(std::string("bad-skin-") + c.name);
        skinned(c.joints, c.weights, c.skin).g.write_binary(d / "f.glb");
        expect_error(d / "f.glb", c.expected);
    }
    {  // a joint outside the drawn scene
        const fs::path d = scratch("bad-skin-joint-not-drawn");
        Skinned s = skinned(joints, weights);
        s.g.scene_nodes = "[0]";
        s.g.write_binary(d / "f.glb");
        expect_error(d / "f.glb", "skins[0].joints[0]: nodes[1] is not in the drawn scene");
    }
    {  // fewer inverse bind matrices than joints
        const fs::path d = scratch("bad-skin-ibm-count");
        Skinned s = skinned(joints, weights);
        s.g.top_extra = R"("skins": [{"joints": [1, 2, 2], "inverseBindMatrices": 4}],)";
        s.g.write_binary(d / "f.glb");
        expect_error(d / "f.glb", "skins[0].inverseBindMatrices has 2 matrices for 3 joints");
    }
    {  // a skinned mesh without JOINTS_0 / WEIGHTS_0
        const fs::path d = scratch("bad-skin-no-attributes");
        Skinned s = skinned(joints, weights);
        s.g.meshes[0] = R"({"primitives": [{"attributes": {"POSITION": 0}}]})";
        s.g.write_binary(d / "f.glb");
        expect_error(d / "f.glb",
                     "meshes[0].primitives[0] is drawn by nodes[0] with skins[0], but has no JOINTS_0 and WEIGHTS_0");
    }
}

}  // namespace
}  // namespace smash
