// The phong scene against a double-precision reference built from its public data.
#include "harness.hpp"
#include "paper_shaders.hpp"
#include "scenes/phong.hpp"

namespace smash {
namespace {

using examples::PhongScene;

reference::Frame phong_reference(const PhongScene& s, const examples::View& view, int samples) {
    const int n = PhongScene::texture_size;
    const reference::Vertices v{s.mesh.vertices.data(), s.mesh.vertex_count(), 8, 0, 3, 6};
    return reference::render(
        view.width, view.height,
        {reference::phong_draw(s.attrs, s.material.phong_exp.value()[0], reference::phong_map(s.kd_texels, n),
                               reference::phong_map(s.ks_texels, n), v, s.mesh.indices, view.width, view.height)},
        0, samples);
}

TEST(PhongScene, MatchesDoublePrecisionReference) { scene_test::check_scene<PhongScene>("phong", phong_reference); }

// 4x MSAA (tests/scenes/reference.cpp multisamples with the same rule).
TEST(PhongScene, Msaa4xMatchesDoublePrecisionReference) {
    scene_test::check_scene<PhongScene>("phong", phong_reference, 4);
}

TEST(PhongScene, Msaa8xMatchesDoublePrecisionReference) {
    scene_test::check_scene<PhongScene>("phong", phong_reference, 8);
}

}  // namespace
}  // namespace smash
