// The showcase scene (five draws, four shader pairs, over a million triangles) against a
// double-precision reference built from its public data: the draws in the scene's order, each
// with its object's attributes, textures and mesh.
#include "harness.hpp"
#include "paper_shaders.hpp"
#include "scenes/showcase.hpp"

namespace smash {
namespace {

using examples::Mesh;
using examples::ShowcaseScene;

reference::Vertices sphere_vertices(const examples::SphereMesh& m) {
    return {m.vertices.data(), m.vertex_count(), 8, 0, 3, 6};
}
reference::Vertices mesh_vertices(const Mesh& m) {
    return {m.vertices.data(), m.vertex_count(), Mesh::stride,  Mesh::position,
            Mesh::normal,      Mesh::uv,         Mesh::tangent, Mesh::bitangent};
}

reference::Frame showcase_reference(const ShowcaseScene& s, const examples::View& view, int samples) {
    using namespace reference;
    const int w = view.width, h = view.height;
    std::vector<BrdfMaterial> materials;
    for (int m = 0; m < examples::BrdfScene::materials; ++m) {
        const examples::Factorisation& f = s.brdf.factors[m];
        const int n = examples::BrdfScene::map_size;
        materials.push_back({std::make_shared<Texture>(s.brdf.mat_texels[m].data(), n, n, 1, TextureFormat{}),
                             std::make_shared<CubeTexture>(f.p.data(), f.size, 3),
                             std::make_shared<CubeTexture>(f.q.data(), f.size, 3), s.brdf.hf.hf_alpha[m].value()[0]});
    }
    const int table = examples::MarbleScene::table_size, wood_table = examples::WoodScene::table_size;
    const int map = examples::PhongScene::texture_size, ground_map = ShowcaseScene::ground_texture_size;
    // In the scene's order; moved in, not copied (the torus's draw alone is some 60 MB).
    std::vector<Draw> draws;
    draws.push_back(brdf_draw(s.brdf.attrs, materials, mesh_vertices(s.brdf.mesh), s.brdf.mesh.indices, w, h));
    draws.push_back(solid_texture_draw(s.marble.attrs, s.marble.params, solid_table(s.marble.cd_texels, table),
                                       solid_table(s.marble.cs_texels, table), sphere_vertices(s.marble.mesh),
                                       s.marble.mesh.indices, w, h));
    draws.push_back(solid_texture_draw(s.wood.attrs, s.wood.params, solid_table(s.wood.cd_texels, wood_table),
                                       solid_table(s.wood.cs_texels, wood_table), mesh_vertices(s.wood.mesh),
                                       s.wood.mesh.indices, w, h));
    draws.push_back(phong_draw(s.phong.attrs, s.phong.material.phong_exp.value()[0], phong_map(s.phong.kd_texels, map),
                               phong_map(s.phong.ks_texels, map), sphere_vertices(s.phong.mesh), s.phong.mesh.indices,
                               w, h));
    draws.push_back(phong_draw(s.ground_attrs, s.ground_material.phong_exp.value()[0],
                               phong_map(s.ground_kd_texels, ground_map), phong_map(s.ground_ks_texels, ground_map),
                               mesh_vertices(s.ground), s.ground.indices, w, h));
    for (Draw& d : draws) d.cull_back = true;  // the scene culls back faces
    return render(w, h, draws, 0, samples);
}

TEST(ShowcaseScene, MatchesDoublePrecisionReference) {
    scene_test::check_scene<ShowcaseScene>("showcase", showcase_reference);
}

// 4x MSAA (tests/scenes/reference.cpp multisamples with the same rule).
TEST(ShowcaseScene, Msaa4xMatchesDoublePrecisionReference) {
    scene_test::check_scene<ShowcaseScene>("showcase", showcase_reference, 4);
}

}  // namespace
}  // namespace smash
