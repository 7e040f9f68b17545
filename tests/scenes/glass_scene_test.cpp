// The glass scene (blending over the marble) against the double-precision reference: the marble
// opaque, then the shell's back and front faces composited over it in submission order.
#include "harness.hpp"
#include "paper_shaders.hpp"
#include "scenes/glass.hpp"

namespace smash {
namespace {

using examples::GlassScene;
using examples::MarbleScene;

reference::Frame glass_reference(const GlassScene& s, const examples::View& view, int samples) {
    const MarbleScene& m = s.marble;
    const int n = MarbleScene::table_size;
    const reference::Vertices mv{m.mesh.vertices.data(), m.mesh.vertex_count(), 8, 0, 3};
    const reference::Vertices sv{s.shell.vertices.data(), s.shell.vertex_count(), 8, 0, 3};
    const int w = view.width, h = view.height;
    return reference::render(
        w, h,
        {reference::solid_texture_draw(m.attrs, m.params, reference::solid_table(m.cd_texels, n),
                                       reference::solid_table(m.cs_texels, n), mv, m.mesh.indices, w, h),
         reference::glass_draw(s.shell_attrs, s.material, sv, s.shell.indices, w, h, true),
         reference::glass_draw(s.shell_attrs, s.material, sv, s.shell.indices, w, h, false)},
        0, samples);
}

TEST(GlassScene, MatchesDoublePrecisionReference) { scene_test::check_scene<GlassScene>("glass", glass_reference); }

// 4x MSAA (tests/scenes/reference.cpp multisamples with the same rule).
TEST(GlassScene, Msaa4xMatchesDoublePrecisionReference) {
    scene_test::check_scene<GlassScene>("glass", glass_reference, 4);
}

}  // namespace
}  // namespace smash
