// The texture uploads a context's units load for a draw are held until their next draw, and no
// longer: a texture reloaded between draws frees its earlier uploads.
#include <gtest/gtest.h>

#include "pipeline_helpers.hpp"

using namespace smash;
using namespace smash::pipeline;
using namespace smash::test;

TEST(TextureLifetime, ReloadsBetweenDrawsFreeTheOldUploads) {
    const int n = 256, reloads = 200;
    const size_t base = smash::detail::texture_upload_bytes();
    SmTexture2D<4> tex("reloaded_between_draws", SmSampler::with(Wrap::Clamp, Filter::Nearest, MipFilter::None));
    std::vector<float> texels(size_t(n) * n * 4, 0.0f);
    tex.load(texels.data(), n, n);
    const size_t one = smash::detail::texture_upload_bytes() - base;
    // clang-format off
    SmShader f = SmBeginShader(1, "samples_reloaded_texture"); {
        SmInputTexCoord2f t;
        SmInputParam1f z;
        SmInputParam2us xy;
        SmOutputColor4f c;
        SmOutputParam1f oz;
        SmOutputParam2us oxy;
        c = tex[t];
        oz = z;
        oxy = xy;
    } SmEndShader();
    // clang-format on
    auto ctx = make_context(32, 32, 2, 16);
    ctx.bind(pass_vertex_shader());
    ctx.bind(f);
    const std::vector<V> square = {at_window(0, 0, 0, 0, 0, 0, 0, 32, 32),   at_window(32, 0, 0, 1, 0, 0, 0, 32, 32),
                                   at_window(32, 32, 0, 1, 1, 0, 0, 32, 32), at_window(0, 0, 0, 0, 0, 0, 0, 32, 32),
                                   at_window(32, 32, 0, 1, 1, 0, 0, 32, 32), at_window(0, 32, 0, 0, 1, 0, 0, 32, 32)};
    for (int i = 1; i <= reloads; ++i) {
        std::fill(texels.begin(), texels.end(), float(i));
        tex.load(texels.data(), n, n);
        // The current upload and the one the units still hold from the last draw.
        ASSERT_LE(smash::detail::texture_upload_bytes() - base, 2 * one) << "reload " << i;
        draw(ctx, square);
        ASSERT_EQ(ctx.framebuffer().color(20, 11)[0], float(i)) << "draw " << i;
    }
    EXPECT_EQ(smash::detail::texture_upload_bytes() - base, one) << "the units hold the current upload only";
}
