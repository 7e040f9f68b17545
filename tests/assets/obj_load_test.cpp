// assets::load_obj on files the tests write: faces to fans, vertex sharing, MTL materials with
// map_Kd, points and lines counted, and one file per kind of bad input.
#include <gtest/gtest.h>
#include <smash/assets/asset.hpp>
#include <smash/error.hpp>

#include "files.hpp"
#include "load_error.hpp"

namespace smash {
namespace {

using asset_test::scratch;
using asset_test::write_text;
namespace fs = std::filesystem;
using asset_test::error_of;
using asset_test::expect_error;

TEST(ObjLoad, PolygonsBecomeFansAndCornersAreShared) {
    const fs::path d = scratch("obj-fan");
    write_text(d / "f.obj", "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0.5 1.5 0\nvt 0 0\nvt 1 1\n"
                            "f 1 2 3 4 5\nf 1/1 2/2 3/2\np 1\nl 1 2 3\n");
    const assets::Asset a = assets::load((d / "f.obj").string());
    ASSERT_EQ(a.meshes.size(), 1u);
    const assets::Mesh& m = a.meshes[0];
    // The pentagon: (1 2 3) (1 3 4) (1 4 5) over 5 vertices; then a triangle with uvs: 3 more
    // vertices (a corner with a vt is not the same vertex as one without).
    EXPECT_EQ(m.indices, (std::vector<uint32_t>{0, 1, 2, 0, 2, 3, 0, 3, 4, 5, 6, 7}));
    EXPECT_EQ(m.vertex_count(), 8u);
    // vt (1, 1) becomes uv (1, 0): OBJ's v runs up the image, smash's texture rows down.
    EXPECT_EQ(m.uvs[2 * 6 + 0], 1.0f);
    EXPECT_EQ(m.uvs[2 * 6 + 1], 0.0f);
    EXPECT_TRUE(m.normals_computed);
    EXPECT_NEAR(m.normals[2], 1.0f, 1e-6);
    EXPECT_EQ(a.points_skipped, 1u);
    EXPECT_EQ(a.lines_skipped, 2u);
}

TEST(ObjLoad, NormalMapsFromNormOrMapBumpAndMapKs) {
    const fs::path d = scratch("obj-normal-maps");
    const std::vector<uint8_t> normal = asset_test::png_rgba8(2, 1, {128, 128, 255, 255, 160, 128, 240, 255});
    const std::vector<uint8_t> grey = asset_test::png_rgba8(2, 1, {10, 10, 10, 255, 200, 200, 200, 255});
    asset_test::write_bytes(d / "n.png", normal.data(), normal.size());
    asset_test::write_bytes(d / "h.png", grey.data(), grey.size());
    write_text(d / "m.mtl",
               "newmtl norm\nKd 1 1 1\nnorm n.png\nmap_Bump h.png\n"             // norm wins over map_Bump
               "newmtl bump\nKd 1 1 1\nmap_Bump -bm 0.25 n.png\nmap_Ks n.png\n"  // a colour map_Bump: a normal map
               "newmtl height\nKd 1 1 1\nbump h.png\nmap_d h.png\n");            // a grey one: a height map, left out
    write_text(d / "f.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\n"
                            "usemtl norm\nf 1/1 2/2 3/3\nusemtl bump\nf 1/1 2/2 3/3\nusemtl height\nf 1/1 2/2 3/3\n");
    const assets::Asset a = assets::load((d / "f.obj").string());
    ASSERT_EQ(a.materials.size(), 3u);
    ASSERT_GE(a.materials[0].normal_texture, 0);
    EXPECT_EQ(a.textures[size_t(a.materials[0].normal_texture)].name, "norm 'n.png'");
    EXPECT_FALSE(a.textures[size_t(a.materials[0].normal_texture)].srgb);
    EXPECT_FLOAT_EQ(a.materials[0].normal_scale, 1.0f);
    ASSERT_GE(a.materials[1].normal_texture, 0);
    EXPECT_EQ(a.textures[size_t(a.materials[1].normal_texture)].name, "map_Bump 'n.png'");
    EXPECT_FLOAT_EQ(a.materials[1].normal_scale, 0.25f);
    ASSERT_GE(a.materials[1].ks_texture, 0);
    EXPECT_TRUE(a.textures[size_t(a.materials[1].ks_texture)].srgb);
    EXPECT_EQ(a.materials[2].normal_texture, -1);
    bool height_noted = false, map_d_noted = false;
    for (const std::string& n : a.notes) {
        height_noted |= n.find("map_Bump 'h.png' is grey, a height map") != std::string::npos;
        map_d_noted |= n.find("map_d 'h.png' left out") != std::string::npos;
    }
    EXPECT_TRUE(height_noted);
    EXPECT_TRUE(map_d_noted);
    // Tangents for the normal-mapped meshes, from the uvs: +x along u, w = -1 (v runs down the image).
    ASSERT_EQ(a.meshes.size(), 3u);
    for (int k = 0; k < 2; ++k) {
        ASSERT_EQ(a.meshes[size_t(k)].tangents.size(), 12u) << k;
        EXPECT_TRUE(a.meshes[size_t(k)].tangents_computed);
        EXPECT_NEAR(a.meshes[size_t(k)].tangents[0], 1.0f, 1e-6);
    }
    EXPECT_TRUE(a.meshes[2].tangents.empty());
}

TEST(ObjBadInput, MissingNormalMapFile) {
    const fs::path d = scratch("obj-bad-norm");
    write_text(d / "m.mtl", "newmtl a\nKd 1 1 1\nnorm gone.png\n");
    write_text(d / "f.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n");
    expect_error(d / "f.obj", "material 'a' norm 'gone.png': cannot open");
}

TEST(ObjLoad, MtlMaterialsAndMapKd) {
    const fs::path d = scratch("obj-mtl");
    const std::vector<uint8_t> texels = {255, 0, 0, 255, 0, 255, 0, 255};
    const std::vector<uint8_t> png = asset_test::png_rgba8(2, 1, texels);
    asset_test::write_bytes(d / "t.png", png.data(), png.size());
    write_text(d / "m.mtl", "newmtl a\nKd 0.5 0.25 1\nKs 0.1 0.2 0.3\nNs 33\nmap_Kd t.png\nnewmtl b\nKd 1 1 1\n");
    write_text(d / "f.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 0 1\nvn 0 0 1\n"
                            "usemtl a\nf 1/1/1 2/2/1 3/3/1\nusemtl b\nf 1//1 3//1 2//1\n");
    const assets::Asset a = assets::load((d / "f.obj").string());
    ASSERT_EQ(a.materials.size(), 2u);
    EXPECT_EQ(a.materials[0].model, assets::Material::Model::Phong);
    EXPECT_EQ(a.materials[0].kd, glm::vec3(0.5f, 0.25f, 1));
    EXPECT_EQ(a.materials[0].ks, glm::vec3(0.1f, 0.2f, 0.3f));
    EXPECT_EQ(a.materials[0].ns, 33.0f);
    ASSERT_EQ(a.materials[0].kd_texture, 0);
    EXPECT_EQ(a.textures[0].rgba8, texels);
    EXPECT_EQ(a.materials[1].kd_texture, -1);
    ASSERT_EQ(a.meshes.size(), 2u);
    EXPECT_EQ(a.meshes[0].material, 0);
    EXPECT_EQ(a.meshes[1].material, 1);
    EXPECT_FALSE(a.meshes[0].normals_computed);
}

TEST(ObjBadInput, PositionIndexOutOfRange) {
    const fs::path d = scratch("obj-bad-index");
    write_text(d / "f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\no body\nf 1 2 3\nf 1 2 9001\n");
    expect_error(d / "f.obj", "shape 'body' face 2 corner 3: position 9001 is not one of the 3 positions");
}

TEST(ObjBadInput, NormalIndexOutOfRange) {
    const fs::path d = scratch("obj-bad-normal");
    write_text(d / "f.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//7\n");
    expect_error(d / "f.obj", "face 1 corner 3: normal 7 is not one of the 1 vn lines");
}

TEST(ObjBadInput, NonFinitePosition) {
    const fs::path d = scratch("obj-bad-inf");
    write_text(d / "f.obj", "v 0 0 0\nv 1e999 0 0\nv 0 1 0\nf 1 2 3\n");
    expect_error(d / "f.obj", "v 2: (inf, 0, 0) is not finite");
}

TEST(ObjBadInput, MissingMapKd) {
    const fs::path d = scratch("obj-bad-map");
    write_text(d / "m.mtl", "newmtl a\nmap_Kd nowhere.png\n");
    write_text(d / "f.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nusemtl a\nf 1 2 3\n");
    expect_error(d / "f.obj", "material 'a' map_Kd 'nowhere.png': cannot open");
}

TEST(ObjBadInput, MapKdThatFailsToDecode) {
    const fs::path d = scratch("obj-bad-png");
    write_text(d / "t.png", "this is not a picture");
    write_text(d / "m.mtl", "newmtl a\nmap_Kd t.png\n");
    write_text(d / "f.obj", "mtllib m.mtl\nv 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nusemtl a\nf 1/1 2/1 3/1\n");
    expect_error(d / "f.obj", "material 'a' map_Kd 't.png': not a PNG or JPEG image");
}

TEST(ObjBadInput, MissingFile) { expect_error(scratch("obj-missing") / "nothing.obj", "no such file"); }

TEST(ObjBadInput, UnknownExtension) {
    const fs::path d = scratch("obj-ext");
    write_text(d / "f.ply", "ply\n");
    expect_error(d / "f.ply", "not an asset smash reads: give a .gltf, .glb or .obj file");
}

}  // namespace
}  // namespace smash
