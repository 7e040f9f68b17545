// glTF animations: assets::pose() at chosen times (translation, rotation by shortest-arc slerp,
// scale STEP, CUBICSPLINE, morph weights), an animated frame against the reference,
// smash-render --animation, and one file per kind of bad input.
#include <cmath>

#include <gtest/gtest.h>
#include <smash/assets/asset.hpp>
#include <smash/error.hpp>

#include "files.hpp"
#include "harness.hpp"
#include "load_error.hpp"
#include "pbr_reference.hpp"

namespace smash {
namespace {

using asset_test::Gltf;
using asset_test::scratch;
namespace fs = std::filesystem;
using asset_test::error_of;
using asset_test::expect_error;

// nodes[0]: a triangle (1, 0, 0) (0, 1, 0) (-1, -1, 0.5); nodes[1]: a triangle with two morph
// targets (vertex 2 up by 1 in z; vertex 1 by 1 in x). Animations (accessor indices as built):
//   0: nodes[0] translation LINEAR (0, 0, 0) -> (2, 0, 0) over [0, 1], rotation LINEAR from the
//      identity to -q(90 degrees about z) (the same rotation as +q: the short way is 90 degrees);
//   1: nodes[0] scale STEP 1 -> 3 at t = 1, translation CUBICSPLINE x 0 -> 1 with zero tangents;
//   2: nodes[1] weights LINEAR (0, 0) -> (1, 0.5) over [0, 2].
struct AnimatedFile {
    Gltf g;
    std::string animations;
};
AnimatedFile animated() {
    AnimatedFile f;
    Gltf& g = f.g;
    const int p = g.floats({1, 0, 0, 0, 1, 0, -1, -1, 0.5f}, 3, "VEC3");
    const int q = g.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, 3, "VEC3");
    const int t0 = g.floats({0, 0, 0, 0, 0, 0, 0, 0, 1}, 3, "VEC3");
    const int t1 = g.floats({0, 0, 0, 1, 0, 0, 0, 0, 0}, 3, "VEC3");
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + "}}]}");
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(q) +
                       R"(}, "targets": [{"POSITION": )" + std::to_string(t0) + R"(}, {"POSITION": )" +
                       std::to_string(t1) + "}]}]}");
    g.nodes.push_back(R"({"mesh": 0})");
    g.nodes.push_back(R"({"mesh": 1, "translation": [0, 0, -3]})");
    g.scene_nodes = "[0, 1]";
    const float h = float(M_SQRT1_2);
    const int times01 = g.floats({0, 1}, 1, "SCALAR");                // 4
    const int trans = g.floats({0, 0, 0, 2, 0, 0}, 3, "VEC3");        // 5
    const int rot = g.floats({0, 0, 0, 1, 0, 0, -h, -h}, 4, "VEC4");  // 6
    const int scale = g.floats({1, 1, 1, 3, 3, 3}, 3, "VEC3");        // 7
    // CUBICSPLINE: per keyframe in-tangent, value, out-tangent.
    const int cubic = g.floats({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0, 0}, 3, "VEC3");  // 8
    const int times02 = g.floats({0, 2}, 1, "SCALAR");                                              // 9
    const int weights = g.floats({0, 0, 1, 0.5f}, 1, "SCALAR");                                     // 10
    auto s = [](int k) { return std::to_string(k); };
    f.animations = R"("animations": [
        {"name": "slide", "samplers": [{"input": )" +
                   s(times01) + R"(, "output": )" + s(trans) + R"(},
                                       {"input": )" +
                   s(times01) + R"(, "output": )" + s(rot) + R"(, "interpolation": "LINEAR"}],
         "channels": [{"sampler": 0, "target": {"node": 0, "path": "translation"}},
                      {"sampler": 1, "target": {"node": 0, "path": "rotation"}}]},
        {"samplers": [{"input": )" +
                   s(times01) + R"(, "output": )" + s(scale) + R"(, "interpolation": "STEP"},
                      {"input": )" +
                   s(times01) + R"(, "output": )" + s(cubic) + R"(, "interpolation": "CUBICSPLINE"}],
         "channels": [{"sampler": 0, "target": {"node": 0, "path": "scale"}},
                      {"sampler": 1, "target": {"node": 0, "path": "translation"}}]},
        {"samplers": [{"input": )" +
                   s(times02) + R"(, "output": )" + s(weights) + R"(}],
         "channels": [{"sampler": 0, "target": {"node": 1, "path": "weights"}}]}],)";
    g.top_extra = f.animations;
    return f;
}

glm::vec3 vertex(const assets::Mesh& m, size_t v) {
    return {m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]};
}

void expect_near(glm::vec3 got, glm::vec3 want) {
    for (int k = 0; k < 3; ++k)
        EXPECT_NEAR(got[k], want[k], 1e-5)
            << "component " << k << " of (" << got.x << ", " << got.y << ", " << got.z << ")";
}

TEST(GltfAnimation, PosesTranslationRotationScaleCubicAndWeights) {
    const fs::path d = scratch("animation");
    animated().g.write_binary(d / "f.glb");
    assets::Asset a = assets::load((d / "f.glb").string());
    ASSERT_EQ(a.animations.size(), 3u);
    EXPECT_EQ(a.animations[0].name, "animations[0] 'slide'");
    EXPECT_EQ(a.animations[0].channels, 2u);
    EXPECT_EQ(a.animations[2].start, 0);
    EXPECT_EQ(a.animations[2].end, 2);
    // As loaded: the nodes' own transforms.
    expect_near(vertex(a.meshes[0], 0), {1, 0, 0});
    // Animation 0 at 0.5: translation (1, 0, 0), rotation 45 degrees about z (the short arc).
    assets::pose(a, 0, 0.5);
    expect_near(vertex(a.meshes[0], 0), {1 + float(M_SQRT1_2), float(M_SQRT1_2), 0});
    expect_near(vertex(a.meshes[0], 1), {1 - float(M_SQRT1_2), float(M_SQRT1_2), 0});
    // Before the first keyframe and after the last: clamped.
    assets::pose(a, 0, -4);
    expect_near(vertex(a.meshes[0], 0), {1, 0, 0});
    assets::pose(a, 0, 9);
    expect_near(vertex(a.meshes[0], 0), {2, 1, 0});  // (2, 0, 0) + R(90) (1, 0, 0)
    // Animation 1: STEP keeps the first scale until t = 1; the cubic's zero tangents give
    // x = 3 s^2 - 2 s^3 (0.15625 at s = 0.25, where LINEAR would give 0.25).
    assets::pose(a, 1, 0.25);
    expect_near(vertex(a.meshes[0], 0), {1.15625f, 0, 0});
    assets::pose(a, 1, 1);
    expect_near(vertex(a.meshes[0], 0), {4, 0, 0});
    expect_near(vertex(a.meshes[0], 2), {-2, -3, 1.5f});
    // Animation 2 at t = 1: weights (0.5, 0.25) on nodes[1]; nodes[0] back to its own transform.
    assets::pose(a, 2, 1);
    expect_near(vertex(a.meshes[0], 0), {1, 0, 0});
    expect_near(vertex(a.meshes[1], 1), {1.25f, 0, -3});
    expect_near(vertex(a.meshes[1], 2), {0, 1, -2.5f});
    EXPECT_TRUE(a.meshes[1].morphed);
    EXPECT_THROW(assets::pose(a, 3, 0), Error);
    // A file without animations keeps no source and cannot be posed.
    Gltf still = animated().g;
    still.top_extra.clear();
    still.write_binary(d / "still.glb");
    assets::Asset b = assets::load((d / "still.glb").string());
    EXPECT_TRUE(b.animations.empty());
    EXPECT_FALSE(b.source);
    EXPECT_THROW(assets::pose(b, 0, 0), Error);
}

TEST(GltfAnimation, SkinsFollowTheirAnimatedJoints) {
    // A triangle skinned to one joint (nodes[1]) whose translation goes (0, 0, 0) -> (0, 2, 0)
    // over [0, 1]; the mesh's node is moved by (5, 5, 5), which the skin ignores.
    const fs::path d = scratch("animation-skin");
    Gltf g;
    const int p = g.floats({1, 0, 0, 0, 1, 0, -1, -1, 0}, 3, "VEC3");
    const int j = g.integers<uint8_t>({0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0}, 4, "VEC4", false);
    const int w = g.floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, 4, "VEC4");
    const int times = g.floats({0, 1}, 1, "SCALAR"), moves = g.floats({0, 0, 0, 0, 2, 0}, 3, "VEC3");
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + R"(, "JOINTS_0": )" +
                       std::to_string(j) + R"(, "WEIGHTS_0": )" + std::to_string(w) + "}}]}");
    g.nodes.push_back(R"({"mesh": 0, "skin": 0, "translation": [5, 5, 5]})");
    g.nodes.push_back(R"({})");
    g.scene_nodes = "[0, 1]";
    g.top_extra = R"("skins": [{"joints": [1]}], "animations": [{"samplers": [{"input": )" + std::to_string(times) +
                  R"(, "output": )" + std::to_string(moves) +
                  R"(}], "channels": [{"sampler": 0, "target": {"node": 1, "path": "translation"}}]}],)";
    g.write_binary(d / "f.glb");
    assets::Asset a = assets::load((d / "f.glb").string());
    ASSERT_EQ(a.meshes.size(), 1u);
    EXPECT_TRUE(a.meshes[0].skinned);
    expect_near(vertex(a.meshes[0], 0), {1, 0, 0});
    assets::pose(a, 0, 0.5);
    expect_near(vertex(a.meshes[0], 0), {1, 1, 0});
    expect_near(vertex(a.meshes[0], 2), {-1, 0, 0});
}

TEST(GltfAnimation, AnimatedFramesMatchReference) {
    const fs::path d = scratch("animation-scene");
    AnimatedFile f = animated();
    f.g.materials.push_back(
        R"({"pbrMetallicRoughness": {"baseColorFactor": [0.7, 0.6, 0.3, 1], "metallicFactor": 0.2}})");
    f.g.meshes[0] = f.g.meshes[0].substr(0, f.g.meshes[0].size() - 3) + R"(, "material": 0}]})";
    f.g.write_binary(d / "f.glb");
    for (ir::Tier tier : {ir::Tier::Accurate, ir::Tier::Fast}) {
        examples::AssetScene scene(assets::load((d / "f.glb").string()), tier, "", -1, 0);
        EXPECT_EQ(scene.animation, 0);
        scene_test::SmashFrames frames(scene);
        // The default camera at t = 0 and 0.7 s (the far view leaves the two triangles too small).
        const examples::Camera cam = scene.default_camera();
        const std::vector<scene_test::NamedView> views = {
            {"default_t0", {scene_test::width, scene_test::height, cam, 0.0}},
            {"default_t0.7", {scene_test::width, scene_test::height, cam, 0.7}}};
        for (const scene_test::NamedView& v : views) {
            const std::vector<float> rgba = frames.frame(v.view);
            scene_test::check("gltf_animation", v, tier,
                              reference::asset_reference(scene, scene_test::width, scene_test::height), rgba);
        }
        // The pose follows t: at 0.7 s the triangle has moved by 1.4 in x.
        EXPECT_NEAR(scene.asset.meshes[0].positions[0], 1.4f + std::cos(0.7f * float(M_PI) / 2), 1e-4);
    }
    EXPECT_THROW(examples::AssetScene(assets::load((d / "f.glb").string()), ir::Tier::Accurate, "", -1, 3), Error);
}

TEST(GltfAnimation, SmashRenderPlaysAnAnimation) {
    const fs::path d = scratch("animation-cli");
    AnimatedFile f = animated();
    f.g.write_binary(d / "f.glb");
    const std::string render = std::string(SMASH_RENDER) + " " + (d / "f.glb").string() + " --width 48 --height 32 ";
    asset_test::CliRun r =
        asset_test::run_command(render + "--animation 0 --frames 2 --dt 0.5 --out " + (d / "out").string());
    ASSERT_EQ(r.rc, 0) << r.out;
    EXPECT_TRUE(fs::exists(d / "out" / "f_0001.exr"));
    r = asset_test::run_command(render + "--out " + (d / "still.exr").string());
    ASSERT_EQ(r.rc, 0) << r.out;
    EXPECT_NE(r.out.find("3 animation(s) in the file; --animation N plays one"), std::string::npos) << r.out;
    r = asset_test::run_command(render + "--animation 3 --out " + (d / "bad").string());
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_NE(r.out.find("--animation 3: " + (d / "f.glb").string() + " has 3 animation(s), numbered from 0"),
              std::string::npos)
        << r.out;
    EXPECT_FALSE(fs::exists(d / "bad"));
}

TEST(GltfBadInput, AnimationsThatDoNotFit) {
    struct Case {
        const char* name;
        std::string from, to, expected;  // `from` replaced by `to` in the animations' JSON
    };
    const Case cases[] = {
        {"node", R"("node": 1, "path": "weights")", R"("node": 7, "path": "weights")",
         "animations[2].channels[0].target.node: 7 is not below the 2 nodes"},
        {"path", R"("node": 0, "path": "scale")", R"("node": 0, "path": "skew")",
         "animations[1].channels[0].target.path: 'skew' is not translation, rotation, scale or weights"},
        {"sampler", R"("sampler": 1, "target": {"node": 0, "path": "rotation"})",
         R"("sampler": 5, "target": {"node": 0, "path": "rotation"})",
         "animations[0].channels[1].sampler: 5 is not below the 2 samplers of animations[0]"},
        {"interpolation", R"("interpolation": "STEP")", R"("interpolation": "QUADRATIC")",
         "animations[1].samplers[0].interpolation: 'QUADRATIC' is not LINEAR, STEP or CUBICSPLINE"},
        {"output-type", R"("output": 6)", R"("output": 5)",
         "accessors[5] (animations[0].samplers[1].output (rotation)) is VEC3; animations[0].samplers[1].output "
         "(rotation) needs VEC4"},
        {"output-count", R"("output": 8)", R"("output": 7)",
         "animations[1].samplers[1].output has 2 elements for 2 keyframes; translation with CUBICSPLINE needs 6"},
        {"weights-without-targets", R"("node": 1, "path": "weights")", R"("node": 0, "path": "weights")",
         "animations[2].channels[0] animates the morph weights of nodes[0], whose mesh has no morph targets"},
        {"weights-count", R"({"input": 9, "output": 10})", R"({"input": 9, "output": 4})",
         "animations[2].samplers[0].output has 2 elements for 2 keyframes; weights with LINEAR of 2 targets needs 4"}};
    for (const Case& c : cases) {
        SCOPED_TRACE(c.name);
        const fs::path d = scratch(std::string("bad-animation-") + c.name);
        AnimatedFile f = animated();
        const size_t at = f.animations.find(c.from);
        ASSERT_NE(at, std::string::npos);
        f.g.top_extra = f.animations.replace(at, c.from.size(), c.to);
        f.g.write_binary(d / "f.glb");
        expect_error(d / "f.glb", c.expected);
    }
    {  // keyframe times that do not increase
        const fs::path d = scratch("bad-animation-times");
        AnimatedFile f = animated();
        Gltf& g = f.g;
        const int back = g.floats({1, 0.5f}, 1, "SCALAR");
        const std::string from = R"({"input": 4, "output": 7)";
        f.animations.replace(f.animations.find(from), from.size(),
                             R"({"input": )" + std::to_string(back) + R"(, "output": 7)");
        g.top_extra = f.animations;
        g.write_binary(d / "f.glb");
        expect_error(d / "f.glb",
                     "animations[1].samplers[0].input[1]: 0.5 is not after 1; keyframe times increase strictly");
    }
    {  // a non-finite keyframe value
        const fs::path d = scratch("bad-animation-nan");
        AnimatedFile f = animated();
        const int nan = f.g.floats({0, 0, 0, NAN, 0, 0}, 3, "VEC3");
        const std::string from = R"("output": 5)";
        f.animations.replace(f.animations.find(from), from.size(), R"("output": )" + std::to_string(nan));
        f.g.top_extra = f.animations;
        f.g.write_binary(d / "f.glb");
        expect_error(d / "f.glb", "animations[0].samplers[0].output[1]: (nan, 0, 0) is not finite");
    }
    {  // an animated node that has a matrix
        const fs::path d = scratch("bad-animation-matrix");
        AnimatedFile f = animated();
        f.g.nodes[0] = R"({"mesh": 0, "matrix": [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]})";
        f.g.write_binary(d / "f.glb");
        expect_error(d / "f.glb", "animations[0].channels[0] animates the translation of nodes[0], which has a matrix");
    }
}

}  // namespace
}  // namespace smash
