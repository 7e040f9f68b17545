// The marble scene against a double-precision reference built from its public data.
#include "harness.hpp"
#include "paper_shaders.hpp"
#include "scenes/marble.hpp"

namespace smash {
namespace {

using examples::MarbleScene;

reference::Frame marble_reference(const MarbleScene& s, const examples::View& view, int samples = 1,
                                  bool band_limit = true) {
    const int n = MarbleScene::table_size;
    const reference::Vertices v{s.mesh.vertices.data(), s.mesh.vertex_count(), 8, 0, 3};
    return reference::render(view.width, view.height,
                             {reference::solid_texture_draw(s.attrs, s.params, reference::solid_table(s.cd_texels, n),
                                                            reference::solid_table(s.cs_texels, n), v, s.mesh.indices,
                                                            view.width, view.height, band_limit)},
                             0, samples);
}

TEST(MarbleScene, MatchesDoublePrecisionReference) {
    scene_test::check_scene<MarbleScene>("marble", [](const MarbleScene& s, const examples::View& v, int samples) {
        return marble_reference(s, v, samples);
    });
}

// The fade is not vacuous here: in the far view smash's frame is far closer to the band-limited
// reference than to the plain one.
TEST(MarbleScene, FollowsTheBandLimitedReference) {
    MarbleScene scene(ir::Tier::Accurate);
    scene_test::SmashFrames frames(scene);
    const scene_test::NamedView far = scene_test::views(scene)[1];
    const std::vector<float> rgba = frames.frame(far.view);
    const double limited = reference::compare(marble_reference(scene, far.view, 1, true), rgba).psnr;
    const double plain = reference::compare(marble_reference(scene, far.view, 1, false), rgba).psnr;
    std::printf("marble far view: PSNR %.2f dB against the band-limited reference, %.2f against the plain one\n",
                limited, plain);
    EXPECT_GE(limited, 70.0);
    EXPECT_LT(plain, limited - 20.0);
}

// 4x MSAA (tests/scenes/reference.cpp multisamples with the same rule).
TEST(MarbleScene, Msaa4xMatchesDoublePrecisionReference) {
    scene_test::check_scene<MarbleScene>(
        "marble",
        [](const MarbleScene& s, const examples::View& v, int samples) { return marble_reference(s, v, samples); }, 4);
}

TEST(MarbleScene, Msaa8xMatchesDoublePrecisionReference) {
    scene_test::check_scene<MarbleScene>(
        "marble",
        [](const MarbleScene& s, const examples::View& v, int samples) { return marble_reference(s, v, samples); }, 8);
}

}  // namespace
}  // namespace smash
