// How many filtered texture lookups per second does a kernel do? 2D textures of 256x256 RGB (fp32
// or RGBA8 storage), lanes in quad-major order (as the rasterizer emits fragments), at several
// footprints.
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <vector>

#include <smash/smash.hpp>

using namespace smash;

namespace {

constexpr int lanes = 1 << 14;

struct Setup {
    SmTexture2D<3> tex;
    SmShader shader;
    std::vector<float> u, v, r, g, b;

    Setup(MipFilter mip, Filter filter, int depth, float footprint, TexelFormat format)
        : tex("bench", SmSampler::with(Wrap::Repeat, filter, mip, format)), u(lanes), v(lanes), r(lanes), g(lanes),
          b(lanes) {
        std::vector<float> texels(256 * 256 * 3);
        for (int i = 0; i < 256 * 256; ++i)
            for (int c = 0; c < 3; ++c) texels[3 * i + c] = static_cast<float>(((i * 7 + c * 11) % 97) / 97.0);
        tex.load(texels.data(), 256, 256);
        shader = SmBeginShader(depth, "lookup");
        {
            SmInputTexCoord2f uv;
            SmOutputColor3f c;
            c = tex[uv];
        }
        SmEndShader();
        // Quad q covers pixels (2qx..2qx+1, 2qy..2qy+1) of a 128-pixel-wide screen; `footprint`
        // texels per pixel (so LOD log2(footprint) for trilinear).
        for (int l = 0; l < lanes; ++l) {
            const int q = l / 4, x = 2 * (q % 64) + (l & 1), y = 2 * (q / 64) + ((l >> 1) & 1);
            u[l] = (x * footprint + 0.3f) / 256.0f;
            v[l] = (y * footprint * 0.7f + 0.1f) / 256.0f;
        }
    }
};

void lookups(benchmark::State& state, MipFilter mip, Filter filter, int depth, float footprint,
             TexelFormat format = TexelFormat::Float32) {
    Setup s(mip, filter, depth, footprint, format);
    ShaderKernel k = s.shader.compile();
    const UniformSnapshot uniforms = k.uniforms();
    const float* in[] = {s.u.data(), s.v.data()};
    float* out[] = {s.r.data(), s.g.data(), s.b.data()};
    for (auto _ : state) {
        k.run(in, out, lanes, uniforms.data());
        benchmark::DoNotOptimize(s.r.data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations()) * lanes);
}

}  // namespace

BENCHMARK_CAPTURE(lookups, trilinear_fragment_footprint_1, MipFilter::Linear, Filter::Linear, 1, 1.0f)->MinTime(0.3);
BENCHMARK_CAPTURE(lookups, trilinear_fragment_footprint_3, MipFilter::Linear, Filter::Linear, 1, 3.0f)->MinTime(0.3);
BENCHMARK_CAPTURE(lookups, trilinear_fragment_unorm8, MipFilter::Linear, Filter::Linear, 1, 1.0f, TexelFormat::Unorm8)
    ->MinTime(0.3);
BENCHMARK_CAPTURE(lookups, bilinear_level0, MipFilter::None, Filter::Linear, 0, 1.0f)->MinTime(0.3);
BENCHMARK_CAPTURE(lookups, nearest_level0, MipFilter::None, Filter::Nearest, 0, 1.0f)->MinTime(0.3);
BENCHMARK_CAPTURE(lookups, nearest_mip_nearest_fragment, MipFilter::Nearest, Filter::Nearest, 1, 2.0f)->MinTime(0.3);

BENCHMARK_MAIN();
