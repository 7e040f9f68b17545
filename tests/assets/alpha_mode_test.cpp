// glTF alpha modes drawn by AssetScene: an opaque wall, a MASK quad whose texture's alpha is below
// the cutoff on its left half, and two BLEND quads over the wall, against the double-precision
// reference (which discards below the cutoff and composites the blended quads "over", back to
// front); masked pixels keep what was under them bit for bit; 1 and 2 threads give the same bits;
// the blended quads' order does not depend on the file's node order. The files are written here.
#include <cstring>

#include <gtest/gtest.h>
#include <smash/assets/asset.hpp>

#include "files.hpp"
#include "harness.hpp"
#include "pbr_reference.hpp"

namespace smash {
namespace {

using asset_test::Gltf;
using asset_test::scratch;
namespace fs = std::filesystem;
using Alpha = assets::Material::Alpha;

// Materials: 0 the opaque wall, 1 the MASK quad (texture alpha 40/255 left, 230/255 right, the
// default cutoff 0.5), 2 and 3 BLEND quads (alpha 0.45 behind, 0.6 in front). `swap_blended`
// lists the two blended quads' nodes the other way round.
fs::path write_alpha_file(const fs::path& dir, bool swap_blended) {
    Gltf g;
    const int p = g.floats({-0.5f, -0.5f, 0, 0.5f, -0.5f, 0, 0.5f, 0.5f, 0, -0.5f, 0.5f, 0}, 3, "VEC3");
    const int n = g.floats({0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1}, 3, "VEC3");
    const int uv = g.floats({0, 1, 1, 1, 1, 0, 0, 0}, 2, "VEC2");
    const int idx = g.indices<uint16_t>({0, 1, 2, 0, 2, 3});
    for (int m = 0; m < 4; ++m)
        g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(p) + R"(, "NORMAL": )" +
                           std::to_string(n) + R"(, "TEXCOORD_0": )" + std::to_string(uv) + R"(}, "indices": )" +
                           std::to_string(idx) + R"(, "material": )" + std::to_string(m) + "}]}");
    g.nodes.push_back(swap_blended ? R"({"children": [1, 2, 4, 3]})" : R"({"children": [1, 2, 3, 4]})");
    g.nodes.push_back(R"({"mesh": 0, "scale": [2.4, 2.0, 1]})");
    g.nodes.push_back(R"({"mesh": 1, "translation": [-0.7, -0.2, 0.3], "scale": [1.3, 1.3, 1]})");
    g.nodes.push_back(R"({"mesh": 2, "translation": [0.45, 0.25, 0.45], "scale": [1.2, 1.2, 1]})");
    g.nodes.push_back(R"({"mesh": 3, "translation": [0.85, -0.15, 0.8]})");
    std::vector<uint8_t> leaf;
    for (int y = 0; y < 8; ++y)
        for (int x = 0; x < 8; ++x) leaf.insert(leaf.end(), {90, uint8_t(150 + 10 * y), 80, uint8_t(x < 4 ? 40 : 230)});
    const std::vector<uint8_t> png = asset_test::png_rgba8(8, 8, leaf);
    asset_test::write_bytes(dir / "leaf.png", png.data(), png.size());
    g.images.push_back(R"({"uri": "leaf.png"})");
    g.textures.push_back(R"({"source": 0})");
    g.materials.push_back(R"({"name": "wall", "pbrMetallicRoughness": {"baseColorFactor": [0.8, 0.35, 0.25, 1],
        "metallicFactor": 0, "roughnessFactor": 0.7}})");
    g.materials.push_back(
        R"({"name": "leaf", "alphaMode": "MASK", "pbrMetallicRoughness": {"baseColorTexture": {"index": 0},
        "metallicFactor": 0, "roughnessFactor": 0.5}})");
    g.materials.push_back(R"({"name": "far glass", "alphaMode": "BLEND", "pbrMetallicRoughness": {
        "baseColorFactor": [0.2, 0.4, 0.9, 0.45], "metallicFactor": 0, "roughnessFactor": 0.3}})");
    g.materials.push_back(R"({"name": "near glass", "alphaMode": "BLEND", "pbrMetallicRoughness": {
        "baseColorFactor": [0.95, 0.85, 0.2, 0.6], "metallicFactor": 0.2, "roughnessFactor": 0.4}})");
    const fs::path f = dir / (swap_blended ? "alpha_swapped.glb" : "alpha.glb");
    g.write_binary(f);
    return f;
}

// A frame of `scene` in view v through a context of `threads` threads.
std::vector<float> frame(examples::AssetScene& scene, const examples::View& v, int threads) {
    pipeline::ContextOptions o;
    o.width = scene_test::width, o.height = scene_test::height, o.threads = threads;
    pipeline::Context ctx(o);
    scene.bind(ctx);
    scene.prepare(v);
    scene.frame(ctx);
    std::vector<float> rgba(size_t(4) * o.width * o.height);
    ctx.read_color(rgba.data());
    return rgba;
}

bool same_pixel(const std::vector<float>& a, const std::vector<float>& b, size_t i) {
    return std::memcmp(&a[4 * i], &b[4 * i], 4 * sizeof(float)) == 0;
}

TEST(AlphaMode, LoadsModesAndCutoffs) {
    const assets::Asset a = assets::load(write_alpha_file(scratch("alpha-load"), false).string());
    ASSERT_EQ(a.materials.size(), 4u);
    EXPECT_EQ(a.materials[0].alpha_mode, Alpha::Opaque);
    EXPECT_EQ(a.materials[1].alpha_mode, Alpha::Mask);
    EXPECT_EQ(a.materials[1].alpha_cutoff, 0.5f);  // the default
    EXPECT_EQ(a.materials[2].alpha_mode, Alpha::Blend);
    EXPECT_EQ(a.materials[3].base_color.a, 0.6f);
    for (const std::string& note : a.notes) EXPECT_EQ(note.find("alphaMode"), std::string::npos) << note;
}

// Both tiers, both views: coverage exact (the masked half of the leaf leaves the wall or the
// background), blended pixels the premultiplied "over" of the reference's colours (70 dB).
TEST(AlphaMode, MaskAndBlendMatchTheReference) {
    const fs::path f = write_alpha_file(scratch("alpha-ref"), false);
    std::vector<reference::Frame> refs;
    for (ir::Tier tier : {ir::Tier::Accurate, ir::Tier::Fast}) {
        examples::AssetScene scene(assets::load(f.string()), tier);
        scene_test::SmashFrames frames(scene);
        const std::vector<scene_test::NamedView> vs = scene_test::views(scene);
        for (size_t i = 0; i < vs.size(); ++i) {
            const std::vector<float> rgba = frames.frame(vs[i].view);
            if (refs.size() <= i)
                refs.push_back(reference::asset_reference(scene, scene_test::width, scene_test::height));
            scene_test::check("gltf_alpha", vs[i], tier, refs[i], rgba);
            // Some pixels show each blended quad over the wall, some over the background only.
            size_t over_wall = 0, over_nothing = 0;
            for (size_t p = 0; p < refs[i].color.size(); ++p) {
                const float a = rgba[4 * p + 3];
                over_wall += a == 1.0f && refs[i].draw[p] >= 2;
                over_nothing += a > 0.0f && a < 1.0f;
            }
            EXPECT_GT(over_wall, 100u) << vs[i].name;
            EXPECT_GT(over_nothing, 20u) << vs[i].name;
        }
    }
}

// Where the MASK quad's alpha is below the cutoff, the pixel is the frame without the quad's
// pixel, bit for bit: the quad drawn opaque covers F, drawn MASK changes only part of F (about
// its right half), and every pixel outside what it changed is untouched.
TEST(AlphaMode, MaskedPixelsKeepWhatWasUnderThem) {
    const fs::path f = write_alpha_file(scratch("alpha-mask"), false);
    // One camera for the three (the default one frames the bounding sphere, which loses the leaf).
    const examples::View view = [&] {
        examples::AssetScene scene(assets::load(f.string()), ir::Tier::Accurate);
        return scene_test::views(scene)[0].view;
    }();
    const auto draw = [&](int variant) {  // 0: as in the file, 1: the leaf opaque, 2: no leaf
        assets::Asset a = assets::load(f.string());
        if (variant == 1) a.materials[1].alpha_mode = Alpha::Opaque;
        if (variant == 2)
            for (size_t m = 0; m < a.meshes.size(); ++m)
                if (a.meshes[m].material == 1) a.meshes.erase(a.meshes.begin() + std::ptrdiff_t(m--));
        examples::AssetScene scene(std::move(a), ir::Tier::Accurate);
        return frame(scene, view, 2);
    };
    const std::vector<float> mask = draw(0), opaque = draw(1), none = draw(2);
    size_t footprint = 0, changed = 0;
    for (size_t p = 0; p < mask.size() / 4; ++p) {
        const bool in_f = !same_pixel(opaque, none, p), in_d = !same_pixel(mask, none, p);
        footprint += in_f, changed += in_d;
        if (in_d) {
            EXPECT_TRUE(in_f) << "pixel " << p << " changed outside the quad";
        }
    }
    EXPECT_GT(footprint, 400u);
    EXPECT_GT(changed, footprint * 3 / 10);
    EXPECT_LT(changed, footprint * 7 / 10);
}

TEST(AlphaMode, FramesAreTheSameForOneAndTwoThreads) {
    const fs::path f = write_alpha_file(scratch("alpha-threads"), false);
    examples::AssetScene scene(assets::load(f.string()), ir::Tier::Accurate);
    for (const scene_test::NamedView& v : scene_test::views(scene)) {
        const std::vector<float> one = frame(scene, v.view, 1), two = frame(scene, v.view, 2);
        EXPECT_EQ(std::memcmp(one.data(), two.data(), one.size() * sizeof(float)), 0) << v.name;
    }
}

// The blended quads are drawn farthest first whatever their nodes' order: both files give the
// same bits. The order matters: the reference drawn nearest first differs from smash's frame.
TEST(AlphaMode, BlendedMeshesAreSortedBackToFrontWhateverTheNodeOrder) {
    const fs::path dir = scratch("alpha-sort");
    const fs::path files[2] = {write_alpha_file(dir, false), write_alpha_file(dir, true)};
    for (size_t k = 0; k < 2; ++k) {  // each view
        std::vector<float> rgba[2];
        std::vector<size_t> order[2];
        for (int swap = 0; swap < 2; ++swap) {
            examples::AssetScene scene(assets::load(files[swap].string()), ir::Tier::Accurate);
            const scene_test::NamedView v = scene_test::views(scene)[k];
            rgba[swap] = frame(scene, v.view, 2);
            order[swap] = scene.draw_order;
            // Opaque and MASK first, then the blended ones in the order the reference computes in
            // double; from the default camera (in front, above), material 2 (behind) first.
            std::vector<int> materials;
            for (size_t m : scene.draw_order) materials.push_back(scene.asset.meshes[m].material);
            ASSERT_EQ(materials.size(), 4u);
            EXPECT_EQ(materials[0], 0);
            EXPECT_EQ(materials[1], 1);
            if (k == 0) {
                EXPECT_EQ(materials, (std::vector<int>{0, 1, 2, 3}));
            }
            EXPECT_EQ(reference::asset_draw_order(scene), scene.draw_order) << v.name;
            if (swap) continue;
            // The reference in the wrong order (nearest first) differs from smash's frame.
            std::vector<reference::Draw> draws;
            for (size_t m : {order[0][0], order[0][1], order[0][3], order[0][2]})
                draws.push_back(reference::pbr_draw(scene, m, scene_test::width, scene_test::height));
            const reference::Frame wrong = reference::render(scene_test::width, scene_test::height, draws);
            size_t differ = 0;
            for (size_t p = 0; p < wrong.color.size(); ++p)
                differ +=
                    std::abs(wrong.color[p].r - rgba[0][4 * p]) + std::abs(wrong.color[p].b - rgba[0][4 * p + 2]) >
                    0.02;
            EXPECT_GT(differ, 50u) << v.name;
        }
        EXPECT_NE(order[0], order[1]);  // the files list the blended meshes the other way round
        EXPECT_EQ(std::memcmp(rgba[0].data(), rgba[1].data(), rgba[0].size() * sizeof(float)), 0) << "view " << k;
    }
}

}  // namespace
}  // namespace smash
