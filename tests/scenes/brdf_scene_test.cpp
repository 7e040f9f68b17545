// The brdf scene against a double-precision reference built from its public data.
#include "harness.hpp"
#include "paper_shaders.hpp"
#include "scenes/brdf.hpp"

namespace smash {
namespace {

using examples::BrdfScene;
using examples::Mesh;

// BrdfMaterials' textures: the material map trilinear with repeat (the default sampler), the
// factors' cube maps at level 0, from the float texels the scene loaded.
std::vector<reference::BrdfMaterial> brdf_materials(const BrdfScene& s) {
    std::vector<reference::BrdfMaterial> out;
    for (int m = 0; m < BrdfScene::materials; ++m) {
        const examples::Factorisation& f = s.factors[m];
        out.push_back({std::make_shared<reference::Texture>(s.mat_texels[m].data(), BrdfScene::map_size,
                                                            BrdfScene::map_size, 1, reference::TextureFormat{}),
                       std::make_shared<reference::CubeTexture>(f.p.data(), f.size, 3),
                       std::make_shared<reference::CubeTexture>(f.q.data(), f.size, 3), s.hf.hf_alpha[m].value()[0]});
    }
    return out;
}

reference::Frame brdf_reference(const BrdfScene& s, const examples::View& view, int samples) {
    const reference::Vertices v{s.mesh.vertices.data(), s.mesh.vertex_count(), Mesh::stride,
                                Mesh::position,         Mesh::normal,          Mesh::uv,
                                Mesh::tangent,          Mesh::bitangent};
    return reference::render(
        view.width, view.height,
        {reference::brdf_draw(s.attrs, brdf_materials(s), v, s.mesh.indices, view.width, view.height)}, 0, samples);
}

TEST(BrdfScene, MatchesDoublePrecisionReference) { scene_test::check_scene<BrdfScene>("brdf", brdf_reference); }

// 4x MSAA (tests/scenes/reference.cpp multisamples with the same rule).
TEST(BrdfScene, Msaa4xMatchesDoublePrecisionReference) {
    scene_test::check_scene<BrdfScene>("brdf", brdf_reference, 4);
}

}  // namespace
}  // namespace smash
