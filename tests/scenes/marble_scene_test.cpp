// The marble scene against a double-precision reference built from its public data.
#include "harness.hpp"
#include "paper_shaders.hpp"
#include "scenes/marble.hpp"

namespace smash {
namespace {

using examples::MarbleScene;

reference::Frame marble_reference(const MarbleScene& s, const examples::View& view, int samples) {
    const int n = MarbleScene::table_size;
    const reference::Vertices v{s.mesh.vertices.data(), s.mesh.vertex_count(), 8, 0, 3};
    return reference::render(view.width, view.height,
                             {reference::solid_texture_draw(s.attrs, s.params, reference::solid_table(s.cd_texels, n),
                                                            reference::solid_table(s.cs_texels, n), v, s.mesh.indices,
                                                            view.width, view.height)}, 0, samples);
}

TEST(MarbleScene, MatchesDoublePrecisionReference) { scene_test::check_scene<MarbleScene>("marble", marble_reference); }

// 4x MSAA (tests/scenes/reference.cpp multisamples with the same rule).
TEST(MarbleScene, Msaa4xMatchesDoublePrecisionReference) {
    scene_test::check_scene<MarbleScene>("marble", marble_reference, 4);
}

TEST(MarbleScene, Msaa8xMatchesDoublePrecisionReference) {
    scene_test::check_scene<MarbleScene>("marble", marble_reference, 8);
}

}  // namespace
}  // namespace smash
