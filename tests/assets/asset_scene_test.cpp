// Asset files drawn by AssetScene against the double-precision reference: glTF metallic-roughness
// (factors, base colour / metallic-roughness / occlusion / emissive maps, file lights and the
// default rig) and OBJ/MTL on the paper's Phong shaders, both tiers, two views each, and the
// --shader overrides. The files are written by the tests.
#include <cmath>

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

// A UV sphere: (stacks + 1) x (slices + 1) vertices with positions, normals and uvs.
struct Sphere {
    std::vector<float> p, n, uv;
    std::vector<uint32_t> idx;
};
Sphere sphere(int stacks, int slices, float r, glm::vec3 c) {
    Sphere s;
    for (int i = 0; i <= stacks; ++i)
        for (int j = 0; j <= slices; ++j) {
            const double th = M_PI * i / stacks, ph = 2 * M_PI * j / slices;
            const glm::dvec3 n(std::sin(th) * std::sin(ph), std::cos(th), std::sin(th) * std::cos(ph));
            s.n.insert(s.n.end(), {float(n.x), float(n.y), float(n.z)});
            s.p.insert(s.p.end(), {float(c.x + r * n.x), float(c.y + r * n.y), float(c.z + r * n.z)});
            s.uv.insert(s.uv.end(), {float(2.0 * j / slices), float(double(i) / stacks)});
        }
    for (int i = 0; i < stacks; ++i)
        for (int j = 0; j < slices; ++j) {
            const uint32_t a = uint32_t(i * (slices + 1) + j), b = a + uint32_t(slices + 1);
            s.idx.insert(s.idx.end(), {a, b, a + 1, a + 1, b, b + 1});
        }
    return s;
}

std::vector<uint8_t> checker(int size, int cell, std::initializer_list<uint8_t> a, std::initializer_list<uint8_t> b) {
    std::vector<uint8_t> t;
    for (int y = 0; y < size; ++y)
        for (int x = 0; x < size; ++x) {
            const auto& c = ((x / cell) ^ (y / cell)) & 1 ? a : b;
            t.insert(t.end(), c.begin(), c.end());
        }
    return t;
}

// Two spheres: a plain metal one (normals in the file) and a textured dielectric (normals
// computed), lit by a point and a directional light from the file unless `rig`.
fs::path write_pbr_file(const fs::path& dir, bool file_lights) {
    Gltf g;
    const Sphere a = sphere(24, 32, 0.6f, {-0.55f, 0, 0}), b = sphere(24, 32, 0.5f, {0.6f, 0.1f, -0.2f});
    const int pa = g.floats(a.p, 3, "VEC3"), na = g.floats(a.n, 3, "VEC3"), ia = g.indices<uint32_t>(a.idx);
    const int pb = g.floats(b.p, 3, "VEC3"), ub = g.floats(b.uv, 2, "VEC2"),
              ib = g.indices<uint16_t>(std::vector<uint16_t>(b.idx.begin(), b.idx.end()));
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(pa) + R"(, "NORMAL": )" +
                       std::to_string(na) + R"(}, "indices": )" + std::to_string(ia) + R"(, "material": 0}]})");
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(pb) + R"(, "TEXCOORD_0": )" +
                       std::to_string(ub) + R"(}, "indices": )" + std::to_string(ib) + R"(, "material": 1}]})");
    g.nodes.push_back(R"({"children": [1, 2, 3, 4, 5]})");
    g.nodes.push_back(R"({"mesh": 0})");
    g.nodes.push_back(R"({"mesh": 1, "rotation": [0, 0.2588190451, 0, 0.9659258263]})");
    g.nodes.push_back(R"({"translation": [1.5, 2.0, 2.5], "extensions": {"KHR_lights_punctual": {"light": 0}}})");
    g.nodes.push_back(
        R"({"rotation": [-0.3826834324, 0, 0, 0.9238795325], "extensions": {"KHR_lights_punctual": {"light": 1}}})");
    // A spot above the painted sphere looking down, its cone's edge across the sphere, its range short.
    g.nodes.push_back(R"({"translation": [0.42, 1.2, -0.2], "rotation": [-0.7071067812, 0, 0, 0.7071067812],
                          "extensions": {"KHR_lights_punctual": {"light": 2}}})");
    if (file_lights)
        g.top_extra = R"("extensionsUsed": ["KHR_lights_punctual"], "extensions": {"KHR_lights_punctual": {"lights": [
            {"type": "point", "color": [1, 0.9, 0.8], "intensity": 14},
            {"type": "directional", "color": [0.6, 0.7, 1], "intensity": 1.5},
            {"type": "spot", "color": [1, 0.3, 0.2], "intensity": 6, "range": 2.2, "spot": {"innerConeAngle": 0.2, "outerConeAngle": 0.45}}]}},)";
    else g.nodes[0] = R"({"children": [1, 2]})";
    const std::vector<uint8_t> base = checker(64, 8, {230, 200, 120, 255}, {60, 110, 170, 255});
    const std::vector<uint8_t> mr = checker(32, 4, {0, 90, 20, 255}, {0, 200, 230, 255});  // g: roughness, b: metallic
    const std::vector<uint8_t> ao = checker(16, 2, {255, 255, 255, 255}, {120, 120, 120, 255});
    const std::vector<uint8_t> em = checker(16, 8, {40, 10, 0, 255}, {0, 0, 0, 255});
    // Normals tilted +-30 degrees along x and y in a checker (encoded 0.5 (n + 1) * 255).
    std::vector<uint8_t> nm;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const double sx = ((x / 4) & 1) ? 0.5 : -0.5, sy = ((y / 4) & 1) ? 0.35 : -0.35;
            const glm::dvec3 n = glm::normalize(glm::dvec3(sx, sy, 1));
            nm.insert(nm.end(), {uint8_t(std::lround(127.5 * (n.x + 1))), uint8_t(std::lround(127.5 * (n.y + 1))),
                                 uint8_t(std::lround(127.5 * (n.z + 1))), 255});
        }
    const std::vector<std::vector<uint8_t>> maps = {base, mr, ao, em, nm};
    const int sizes[] = {64, 32, 16, 16, 16};
    for (int k = 0; k < 5; ++k) {
        const std::vector<uint8_t> png = asset_test::png_rgba8(sizes[k], sizes[k], maps[size_t(k)]);
        const std::string name = "map" + std::to_string(k) + ".png";
        asset_test::write_bytes(dir / name, png.data(), png.size());
        g.images.push_back(R"({"uri": ")" + name + "\"}");
        // The base colour map clamps to its edge (its u runs to 2: the sphere's back half shows the last column).
        g.textures.push_back(R"({"source": )" + std::to_string(k) + (k == 0 ? R"(, "sampler": 0})" : "}"));
    }
    g.samplers.push_back(R"({"wrapS": 33071, "wrapT": 33071, "minFilter": 9987, "magFilter": 9729})");
    g.materials.push_back(R"({"name": "metal", "pbrMetallicRoughness": {"baseColorFactor": [0.95, 0.64, 0.54, 1],
        "metallicFactor": 1, "roughnessFactor": 0.35}})");
    g.materials.push_back(R"({"name": "painted", "pbrMetallicRoughness": {"baseColorFactor": [1, 0.9, 0.9, 1],
        "baseColorTexture": {"index": 0}, "metallicFactor": 0.8, "roughnessFactor": 0.9, "metallicRoughnessTexture": {"index": 1}},
        "occlusionTexture": {"index": 2, "strength": 0.7}, "emissiveTexture": {"index": 3}, "emissiveFactor": [1, 1, 1],
        "normalTexture": {"index": 4, "scale": 0.8}})");
    const fs::path f = dir / "spheres.glb";
    g.write_binary(f);
    return f;
}

// Both tiers, both views, against the reference (70 dB in the accurate tier, coverage exact).
void check_file(const std::string& name, const fs::path& file, const std::string& shader) {
    std::vector<reference::Frame> refs;
    for (ir::Tier tier : {ir::Tier::Accurate, ir::Tier::Fast}) {
        examples::AssetScene scene(assets::load(file.string()), tier, shader);
        scene_test::SmashFrames frames(scene);
        const std::vector<scene_test::NamedView> vs = scene_test::views(scene);
        for (size_t i = 0; i < vs.size(); ++i) {
            const std::vector<float> rgba = frames.frame(vs[i].view);
            if (refs.size() <= i)
                refs.push_back(reference::asset_reference(scene, scene_test::width, scene_test::height));
            scene_test::check(name, vs[i], tier, refs[i], rgba);
        }
    }
}

TEST(AssetScene, GltfMetallicRoughnessWithFileLightsMatchesReference) {
    const fs::path f = write_pbr_file(scratch("scene-pbr"), true);
    // The painted sphere is normal-mapped, with tangents computed from its uvs.
    const examples::AssetScene scene(assets::load(f.string()), ir::Tier::Accurate);
    ASSERT_EQ(scene.asset.meshes.size(), 2u);
    EXPECT_TRUE(scene.asset.meshes[1].tangents_computed);
    EXPECT_TRUE(scene.passes[1].tangents);
    EXPECT_FALSE(scene.passes[0].tangents);
    check_file("gltf_pbr", f, "");
    // The spot (lights[2]) lights the painted sphere's top: without it some pixels lose over 0.5.
    float most = 0;
    std::vector<float> frame[2];
    for (int k = 0; k < 2; ++k) {
        assets::Asset a = assets::load(f.string());
        ASSERT_EQ(a.lights.size(), 3u);
        if (k == 1) a.lights[2].intensity = 0;
        examples::AssetScene sc(std::move(a), ir::Tier::Accurate);
        ASSERT_TRUE(sc.lights.lights[2].spot && sc.lights.lights[2].ranged);
        scene_test::SmashFrames frames(sc);
        frame[k] = frames.frame(scene_test::views(sc)[0].view);
    }
    for (size_t i = 0; i < frame[0].size(); ++i) most = std::max(most, frame[0][i] - frame[1][i]);
    EXPECT_GT(most, 0.5f);
}

TEST(AssetScene, GltfMetallicRoughnessWithDefaultLightsMatchesReference) {
    check_file("gltf_pbr_rig", write_pbr_file(scratch("scene-pbr-rig"), false), "");
}

TEST(AssetScene, GltfThroughThePapersPhongMatchesReference) {
    check_file("gltf_as_phong", write_pbr_file(scratch("scene-pbr-phong"), true), "phong");
}

// An OBJ with two materials, one with a map_Kd, quads and triangles, normals from the file for
// one group and computed for the other.
fs::path write_obj_file(const fs::path& dir) {
    const std::vector<uint8_t> kd = checker(32, 4, {250, 240, 220, 255}, {170, 40, 30, 255});
    const std::vector<uint8_t> png = asset_test::png_rgba8(32, 32, kd);
    asset_test::write_bytes(dir / "bricks.png", png.data(), png.size());
    asset_test::write_text(dir / "m.mtl", "newmtl bricks\nKd 1 0.9 0.8\nKs 0.3 0.3 0.3\nNs 24\nmap_Kd bricks.png\n"
                                          "newmtl green\nKd 0.2 0.7 0.3\nKs 0.6 0.6 0.6\nNs 60\n");
    const Sphere s = sphere(16, 24, 0.7f, {0, 0, 0});
    std::string obj = "mtllib m.mtl\n";
    for (size_t v = 0; v < s.p.size() / 3; ++v) {
        char line[160];
        std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\nvn %.9g %.9g %.9g\nvt %.9g %.9g\n", s.p[3 * v],
                      s.p[3 * v + 1], s.p[3 * v + 2], s.n[3 * v], s.n[3 * v + 1], s.n[3 * v + 2], s.uv[2 * v],
                      1 - s.uv[2 * v + 1]);
        obj += line;
    }
    // Quads (one f line per sphere quad); the top half bricks with normals, the bottom green without.
    obj += "o ball\nusemtl bricks\n";
    const int slices = 24;
    for (int i = 0; i < 16; ++i) {
        if (i == 8) obj += "usemtl green\n";
        for (int j = 0; j < slices; ++j) {
            const int a = i * (slices + 1) + j + 1, b = a + slices + 1;
            char line[160];
            if (i < 8)
                std::snprintf(line, sizeof line, "f %d/%d/%d %d/%d/%d %d/%d/%d %d/%d/%d\n", a, a, a, b, b, b, b + 1,
                              b + 1, b + 1, a + 1, a + 1, a + 1);
            else
                std::snprintf(line, sizeof line, "f %d/%d %d/%d %d/%d %d/%d\n", a, a, b, b, b + 1, b + 1, a + 1, a + 1);
            obj += line;
        }
    }
    asset_test::write_text(dir / "ball.obj", obj);
    return dir / "ball.obj";
}

TEST(AssetScene, ObjMtlOnThePapersPhongMatchesReference) {
    const fs::path f = write_obj_file(scratch("scene-obj"));
    const assets::Asset a = assets::load(f.string());
    ASSERT_EQ(a.meshes.size(), 2u);
    EXPECT_EQ(a.triangles(), 2u * 16 * 24);
    EXPECT_FALSE(a.meshes[0].normals_computed);
    EXPECT_TRUE(a.meshes[1].normals_computed);
    check_file("obj_phong", f, "");
}

TEST(AssetScene, ObjThroughPbrMatchesReference) {
    check_file("obj_as_pbr", write_obj_file(scratch("scene-obj-pbr")), "pbr");
}

TEST(AssetScene, GltfThroughThePapersMarbleMatchesReference) {
    check_file("gltf_as_marble", write_pbr_file(scratch("scene-marble"), true), "marble");
}

TEST(AssetScene, ObjThroughThePapersWoodMatchesReference) {
    check_file("obj_as_wood", write_obj_file(scratch("scene-wood")), "wood");
}

// A sphere with vertex colours (COLOR_0, normalized unsigned bytes, a gradient over its height)
// and a material whose base colour map reads TEXCOORD_0 and whose occlusion and emissive maps read
// TEXCOORD_1 (a second mapping, three times as fine in u), beside a sphere of a second material
// with the same maps and sets and other factors, and a third with every map on set 0.
fs::path write_colour_uv1_file(const fs::path& dir) {
    Gltf g;
    const Sphere a = sphere(20, 28, 0.55f, {-0.6f, 0, 0}), b = sphere(20, 28, 0.45f, {0.55f, 0.15f, -0.1f}),
                 c = sphere(12, 16, 0.3f, {0.1f, -0.55f, 0.4f});
    std::vector<uint8_t> rgba;
    std::vector<float> uv1;
    for (size_t v = 0; v < a.p.size() / 3; ++v) {
        const double h = 0.5 + 0.5 * a.n[3 * v + 1];  // 0 at the bottom, 1 at the top
        rgba.insert(rgba.end(), {uint8_t(std::lround(255 * h)), uint8_t(std::lround(255 * (1 - h))), 128, 255});
        uv1.insert(uv1.end(), {3 * a.uv[2 * v], 1.5f * a.uv[2 * v + 1]});
    }
    const int pa = g.floats(a.p, 3, "VEC3"), na = g.floats(a.n, 3, "VEC3"), ua = g.floats(a.uv, 2, "VEC2"),
              u1a = g.floats(uv1, 2, "VEC2"), ca = g.integers<uint8_t>(rgba, 4, "VEC4", true),
              ia = g.indices<uint32_t>(a.idx);
    const int pb = g.floats(b.p, 3, "VEC3"), ub = g.floats(b.uv, 2, "VEC2"), ib = g.indices<uint32_t>(b.idx);
    const int pc = g.floats(c.p, 3, "VEC3"), uc = g.floats(c.uv, 2, "VEC2"), ic = g.indices<uint32_t>(c.idx);
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(pa) + R"(, "NORMAL": )" +
                       std::to_string(na) + R"(, "TEXCOORD_0": )" + std::to_string(ua) + R"(, "TEXCOORD_1": )" +
                       std::to_string(u1a) + R"(, "COLOR_0": )" + std::to_string(ca) + R"(}, "indices": )" +
                       std::to_string(ia) + R"(, "material": 0}]})");
    // Sphere b's material reads set 1 too: its TEXCOORD_1 is its TEXCOORD_0 (one accessor for both).
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(pb) + R"(, "TEXCOORD_0": )" +
                       std::to_string(ub) + R"(, "TEXCOORD_1": )" + std::to_string(ub) + R"(}, "indices": )" +
                       std::to_string(ib) + R"(, "material": 1}]})");
    g.meshes.push_back(R"({"primitives": [{"attributes": {"POSITION": )" + std::to_string(pc) + R"(, "TEXCOORD_0": )" +
                       std::to_string(uc) + R"(}, "indices": )" + std::to_string(ic) + R"(, "material": 2}]})");
    g.nodes.push_back(R"({"mesh": 0})");
    g.nodes.push_back(R"({"mesh": 1})");
    g.nodes.push_back(R"({"mesh": 2})");
    g.scene_nodes = "[0, 1, 2]";
    const std::vector<uint8_t> base = checker(32, 8, {240, 240, 240, 255}, {150, 160, 200, 255});
    const std::vector<uint8_t> ao = checker(32, 4, {255, 255, 255, 255}, {40, 40, 40, 255});
    const std::vector<uint8_t> em = checker(16, 8, {60, 30, 0, 255}, {0, 0, 0, 255});
    const std::vector<std::vector<uint8_t>> maps = {base, ao, em};
    const int sizes[] = {32, 32, 16};
    for (int k = 0; k < 3; ++k) {
        const std::vector<uint8_t> png = asset_test::png_rgba8(sizes[k], sizes[k], maps[size_t(k)]);
        const std::string name = "uvmap" + std::to_string(k) + ".png";
        asset_test::write_bytes(dir / name, png.data(), png.size());
        g.images.push_back(R"({"uri": ")" + name + "\"}");
        g.textures.push_back(R"({"source": )" + std::to_string(k) + "}");
    }
    auto material = [](const char* factor, int ao_set, int em_set) {
        return std::string(R"({"pbrMetallicRoughness": {"baseColorFactor": )") + factor +
               R"(, "baseColorTexture": {"index": 0}, "metallicFactor": 0.1, "roughnessFactor": 0.6},
                  "occlusionTexture": {"index": 1, "texCoord": )" +
               std::to_string(ao_set) + R"(}, "emissiveTexture": {"index": 2, "texCoord": )" + std::to_string(em_set) +
               R"(}, "emissiveFactor": [1, 1, 1]})";
    };
    g.materials.push_back(material("[1, 1, 1, 1]", 1, 1));
    g.materials.push_back(material("[0.6, 0.9, 0.5, 1]", 1, 1));
    g.materials.push_back(material("[0.9, 0.5, 0.5, 1]", 0, 0));
    const fs::path f = dir / "colours.glb";
    g.write_binary(f);
    return f;
}

TEST(AssetScene, VertexColoursAndASecondTexCoordSetMatchReference) {
    const fs::path f = write_colour_uv1_file(scratch("scene-colour-uv1"));
    examples::AssetScene scene(assets::load(f.string()), ir::Tier::Accurate);
    ASSERT_EQ(scene.asset.meshes.size(), 3u);
    EXPECT_EQ(scene.asset.meshes[0].colors.size(), 4 * scene.asset.meshes[0].vertex_count());
    EXPECT_TRUE(scene.passes[0].colored && scene.passes[0].uv1);
    EXPECT_FALSE(scene.passes[1].colored);
    EXPECT_TRUE(scene.passes[1].uv1);
    EXPECT_FALSE(scene.passes[2].uv1);
    // Materials 0 and 1 differ in their factors and vertex colours; 1 and 2 only in the sets
    // their maps read. The set is part of the kernel, the factors are not.
    const std::string f1 = scene.passes[1].fragment_shader.dump(), f2 = scene.passes[2].fragment_shader.dump();
    EXPECT_NE(f1, f2);
    {
        assets::Asset a = assets::load(f.string());
        a.materials[1].base_color = glm::vec4(0.1f, 0.2f, 0.3f, 1);  // other factors, same maps and sets
        a.materials[1].metallic = 0.9f;
        examples::AssetScene other(std::move(a), ir::Tier::Accurate);
        EXPECT_EQ(other.passes[1].fragment_shader.dump(), f1);
        EXPECT_EQ(other.passes[1].vertex_shader.dump(), scene.passes[1].vertex_shader.dump());
    }
    check_file("gltf_colour_uv1", f, "");
    // The colours and the second set show: without the colours (white) the frame changes by over
    // 0.1 somewhere, with set 1 replaced by set 0 by over 0.02 (the occlusion and emissive maps
    // change the ambient term and the emission, 0.03 and 0.045 at most).
    assets::Asset plain = assets::load(f.string());
    plain.meshes[0].colors.assign(plain.meshes[0].colors.size(), 1.0f);
    examples::AssetScene white(std::move(plain), ir::Tier::Accurate);
    assets::Asset one_set = assets::load(f.string());
    one_set.meshes[0].uvs1 = one_set.meshes[0].uvs;
    examples::AssetScene single(std::move(one_set), ir::Tier::Accurate);
    scene_test::SmashFrames fa(scene), fb(white), fc(single);
    const examples::View v = scene_test::views(scene)[0].view;
    const std::vector<float> ra = fa.frame(v), rb = fb.frame(v), rc = fc.frame(v);
    float colour_change = 0, set_change = 0;
    for (size_t i = 0; i < ra.size(); ++i)
        colour_change = std::max(colour_change, std::abs(ra[i] - rb[i])),
        set_change = std::max(set_change, std::abs(ra[i] - rc[i]));
    EXPECT_GT(colour_change, 0.1f);
    EXPECT_GT(set_change, 0.02f);
}

// An OBJ sphere whose MTL material has a tangent-space normal map (`norm`) and a map_Ks, beside
// one with `map_Bump -bm 0.5` of a colour image (taken as a normal map), as two groups.
fs::path write_obj_normal_map_file(const fs::path& dir) {
    std::vector<uint8_t> nm;
    for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
            const double sx = ((x / 4) & 1) ? 0.45 : -0.45, sy = ((y / 4) & 1) ? 0.3 : -0.3;
            const glm::dvec3 n = glm::normalize(glm::dvec3(sx, sy, 1));
            nm.insert(nm.end(), {uint8_t(std::lround(127.5 * (n.x + 1))), uint8_t(std::lround(127.5 * (n.y + 1))),
                                 uint8_t(std::lround(127.5 * (n.z + 1))), 255});
        }
    const std::vector<uint8_t> png = asset_test::png_rgba8(16, 16, nm);
    asset_test::write_bytes(dir / "normals.png", png.data(), png.size());
    const std::vector<uint8_t> ks = asset_test::png_rgba8(8, 8, checker(8, 2, {255, 255, 255, 255}, {30, 30, 30, 255}));
    asset_test::write_bytes(dir / "spec.png", ks.data(), ks.size());
    asset_test::write_text(dir / "m.mtl",
                           "newmtl bumpy\nKd 0.8 0.5 0.3\nKs 0.4 0.4 0.4\nNs 40\nnorm normals.png\n"
                           "newmtl blender\nKd 0.3 0.6 0.8\nKs 0.2 0.2 0.2\nNs 20\nmap_Bump -bm 0.5 normals.png\n"
                           "newmtl shiny\nKd 0.5 0.5 0.5\nKs 0.7 0.7 0.7\nNs 30\nmap_Ks spec.png\n");
    std::string obj = "mtllib m.mtl\n";
    const Sphere s = sphere(16, 24, 0.7f, {0, 0, 0});
    const int slices = 24;
    for (int k = 0; k < 3; ++k) {
        const float dx = 1.6f * float(k - 1);
        for (size_t v = 0; v < s.p.size() / 3; ++v) {
            char line[160];
            std::snprintf(line, sizeof line, "v %.9g %.9g %.9g\nvn %.9g %.9g %.9g\nvt %.9g %.9g\n",
                          s.p[3 * v] * 0.7 + dx, s.p[3 * v + 1] * 0.7, s.p[3 * v + 2] * 0.7, s.n[3 * v], s.n[3 * v + 1],
                          s.n[3 * v + 2], s.uv[2 * v], 1 - s.uv[2 * v + 1]);
            obj += line;
        }
        obj += std::string("usemtl ") + (k == 0 ? "bumpy" : k == 1 ? "blender" : "shiny") + "\n";
        const int base = k * int(s.p.size() / 3);
        for (int i = 0; i < 16; ++i)
            for (int j = 0; j < slices; ++j) {
                const int a = base + i * (slices + 1) + j + 1, b = a + slices + 1;
                char line[160];
                std::snprintf(line, sizeof line, "f %d/%d/%d %d/%d/%d %d/%d/%d %d/%d/%d\n", a, a, a, b, b, b, b + 1,
                              b + 1, b + 1, a + 1, a + 1, a + 1);
                obj += line;
            }
    }
    asset_test::write_text(dir / "balls.obj", obj);
    return dir / "balls.obj";
}

TEST(AssetScene, ObjNormalMapsAndSpecularMapsMatchReference) {
    const fs::path f = write_obj_normal_map_file(scratch("scene-obj-normal-map"));
    examples::AssetScene scene(assets::load(f.string()), ir::Tier::Accurate);
    ASSERT_EQ(scene.asset.meshes.size(), 3u);
    // norm and map_Bump: normal maps, drawn by the PBR shaders with tangents from the uvs;
    // map_Ks: the Phong pass's specular map.
    EXPECT_EQ(scene.passes[0].shading, examples::AssetScene::Shading::Pbr);
    EXPECT_TRUE(scene.passes[0].tangents && scene.asset.meshes[0].tangents_computed);
    EXPECT_EQ(scene.passes[1].shading, examples::AssetScene::Shading::Pbr);
    EXPECT_FLOAT_EQ(scene.asset.materials[1].normal_scale, 0.5f);
    EXPECT_EQ(scene.passes[2].shading, examples::AssetScene::Shading::Phong);
    EXPECT_EQ(scene.passes[2].ks_width, 8);
    check_file("obj_normal_map", f, "");
    check_file("obj_normal_map_as_pbr", f, "pbr");
}

TEST(AssetScene, DefaultCameraFramesTheBoundingSphere) {
    const assets::Asset a = assets::load(write_pbr_file(scratch("scene-camera"), true).string());
    examples::AssetScene scene(assets::load(a.path), ir::Tier::Accurate);
    glm::vec3 c;
    float r;
    a.bounding_sphere(c, r);
    const examples::Camera cam = scene.default_camera();
    EXPECT_EQ(cam.target, c);
    // At distance 1.15 r / sin(fov / 2): the sine of the sphere's angular radius is that of the
    // half field of view over 1.15.
    const double sine = r / glm::length(cam.eye - cam.target);
    EXPECT_NEAR(sine, std::sin(glm::radians(double(cam.fov_y_degrees)) / 2) / 1.15, 1e-6);
    EXPECT_THROW(examples::AssetScene(assets::load(a.path), ir::Tier::Accurate, "", 0),
                 Error);  // no camera in the file
    EXPECT_THROW(examples::AssetScene(assets::load(a.path), ir::Tier::Accurate, "marble-ish"), Error);
}

}  // namespace
}  // namespace smash
