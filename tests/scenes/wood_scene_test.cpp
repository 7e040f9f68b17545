// The wood scene against a double-precision reference built from its public data.
#include "harness.hpp"
#include "paper_shaders.hpp"
#include "scenes/wood.hpp"

namespace smash {
namespace {

using examples::Mesh;
using examples::WoodScene;

reference::Frame wood_reference(const WoodScene& s, const examples::View& view, int samples) {
    const int n = WoodScene::table_size;
    const reference::Vertices v{s.mesh.vertices.data(), s.mesh.vertex_count(), Mesh::stride, Mesh::position,
                                Mesh::normal};
    return reference::render(view.width, view.height,
                             {reference::solid_texture_draw(s.attrs, s.params, reference::solid_table(s.cd_texels, n),
                                                            reference::solid_table(s.cs_texels, n), v, s.mesh.indices,
                                                            view.width, view.height)},
                             0, samples);
}

TEST(WoodScene, MatchesDoublePrecisionReference) { scene_test::check_scene<WoodScene>("wood", wood_reference); }

// 4x MSAA (tests/scenes/reference.cpp multisamples with the same rule).
TEST(WoodScene, Msaa4xMatchesDoublePrecisionReference) {
    scene_test::check_scene<WoodScene>("wood", wood_reference, 4);
}

}  // namespace
}  // namespace smash
