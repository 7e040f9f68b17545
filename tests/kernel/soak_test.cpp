// Memory that must not grow: texture uploads that no snapshot can use any more are freed, and
// kernels compiled and dropped leave the process with their code. Counted bytes are checked in
// every build; resident memory too where no sanitizer keeps freed memory in quarantine.
#include <gtest/gtest.h>

#include <malloc.h>
#include <unistd.h>

#include <algorithm>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include <smash/jit/cache.hpp>
#include <smash/smash.hpp>

using namespace smash;

namespace {

#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
constexpr bool sanitized = true;  // freed memory stays in the sanitizer's quarantine
#else
constexpr bool sanitized = false;
#endif

// Resident bytes of this process, after handing free heap pages back to the system.
size_t resident_bytes() {
    malloc_trim(0);
    long pages = 0, resident = 0;
    FILE* f = std::fopen("/proc/self/statm", "r");
    if (!f) return 0;
    const int n = std::fscanf(f, "%ld %ld", &pages, &resident);
    std::fclose(f);
    return n == 2 ? size_t(resident) * size_t(sysconf(_SC_PAGESIZE)) : 0;
}

int env_count(const char* name, int fallback) {
    const char* v = std::getenv(name);
    return v && *v ? std::atoi(v) : fallback;
}

SmShader sample_shader(const SmTexture2D<4>& tex, const char* name) {
    SmShader s = SmBeginShader(0, name);
    {
        SmInputTexCoord2f uv;
        SmOutputColor4f c;
        c = tex[uv];
    }
    SmEndShader();
    return s;
}

// Runs `k` with `u` on a few lanes and returns the red channel of the first.
float sample(const ShaderKernel& k, const UniformSnapshot& u) {
    std::vector<float> x(16, 0.3f), y(16, 0.7f), r(16), g(16), b(16), a(16);
    const float* in[] = {x.data(), y.data()};
    float* out[] = {r.data(), g.data(), b.data(), a.data()};
    k.run(in, out, 16, u.data());
    return r[0];
}

}  // namespace

// 10^3 reloads of a 512^2 RGBA texture, a snapshot taken and run after each: the live uploads
// are the texture's current one, the one the previous snapshot still held and the one a snapshot
// kept from the start, never more (the old registry kept every upload: +5.4 MB per reload).
TEST(MemorySoak, TextureReloadsFreeUploadsNoSnapshotHolds) {
    // Under a sanitizer each reload's MIP chain takes ~90 ms: fewer reloads, the same bound.
    const int n = 512, reloads = env_count("SMASH_SOAK_RELOADS", sanitized ? 150 : 1000);
    const size_t base = detail::texture_upload_bytes();
    SmTexture2D<4> tex("reloaded");
    std::vector<float> texels(size_t(n) * n * 4, 0.0f);
    tex.load(texels.data(), n, n);
    const size_t one = detail::texture_upload_bytes() - base;
    ASSERT_GT(one, size_t(n) * n * 16);
    const ShaderKernel k = sample_shader(tex, "samples_reloaded").compile();
    const UniformSnapshot first = k.uniforms();
    UniformSnapshot u = first;
    size_t resident_early = 0;
    for (int i = 1; i <= reloads; ++i) {
        std::fill(texels.begin(), texels.end(), float(i % 997));
        tex.load(texels.data(), n, n);
        u = k.uniforms();
        ASSERT_NEAR(sample(k, u), float(i % 997), 1e-3) << "reload " << i;  // linear filtering's weights
        ASSERT_LE(detail::texture_upload_bytes() - base, 3 * one) << "reload " << i << " kept earlier uploads";
        if (i == 10) resident_early = resident_bytes();
    }
    EXPECT_EQ(sample(k, first), 0.0f) << "the first snapshot still samples the texels it was taken with";
    EXPECT_EQ(detail::texture_upload_bytes() - base, 2 * one);
    if (!sanitized && reloads >= 100) {
        const size_t resident_late = resident_bytes();
        EXPECT_LT(double(resident_late) - double(resident_early), 64.0 * (1 << 20))
            << "resident memory grew from " << resident_early << " to " << resident_late << " bytes";
    }
    u = UniformSnapshot();
    EXPECT_EQ(detail::texture_upload_bytes() - base, 2 * one) << "`first` and the current upload";
}

// A destroyed texture's uploads live exactly as long as the snapshots that hold them.
TEST(MemorySoak, DestroyedTextureIsFreedWithItsLastSnapshot) {
    const size_t base = detail::texture_upload_bytes();
    auto tex = std::make_unique<SmTexture2D<4>>("destroyed");
    std::vector<float> texels(64 * 64 * 4, 0.25f);
    tex->load(texels.data(), 64, 64);
    const ShaderKernel k = sample_shader(*tex, "samples_destroyed").compile();
    auto u = std::make_unique<UniformSnapshot>(k.uniforms());
    auto copy = std::make_unique<UniformSnapshot>(*u);
    const size_t one = detail::texture_upload_bytes() - base;
    ASSERT_GT(one, 0u);
    tex.reset();
    EXPECT_EQ(detail::texture_upload_bytes() - base, one) << "the snapshots hold the destroyed texture's upload";
    EXPECT_EQ(sample(k, *u), 0.25f);
    u.reset();
    EXPECT_EQ(sample(k, *copy), 0.25f) << "a copy of a snapshot holds the upload too";
    EXPECT_EQ(detail::texture_upload_bytes() - base, one);
    copy.reset();
    EXPECT_EQ(detail::texture_upload_bytes(), base) << "no holder left: the upload must be freed";
}

// Distinct shaders compiled and dropped, with the disk cache off and a small process cache: the
// kernels' code leaves with them and resident memory stays flat. The suite runs 600; set
// SMASH_SOAK_SHADERS=10000 for a long soak (by hand: about 10 ms a compile).
TEST(MemorySoak, DroppedKernelsStayWithinABound) {
    const int shaders = env_count("SMASH_SOAK_SHADERS", sanitized ? 150 : 600);
    jit::CacheOptions off;
    off.enabled = false;
    jit::set_cache_options(off);
    jit::Options quick;
    quick.optimization = jit::Optimization::Quick;
    size_t code_bytes = 0;
    auto compile_one = [&](int i) {
        SmShader s = SmBeginShader(0, ("soak" + std::to_string(i)).c_str());
        {
            SmInputParam1f x;
            SmOutputParam1f o;
            o = x * (1.0 + i * 0x1p-20) + sqrt(x);
        }
        SmEndShader();
        const ShaderKernel k = s.compile(quick);
        code_bytes = std::max(code_bytes, k.jit_kernel().code_bytes);
        float in0[] = {4.0f}, out0[1];
        const float* in[] = {in0};
        float* out[] = {out0};
        k.run(in, out, 1, nullptr);
        return std::fabs(out0[0] - (4.0 * (1.0 + i * 0x1p-20) + 2.0)) < 1e-5;
    };
    ASSERT_TRUE(compile_one(-1));
    const uint64_t cap = env_count("SMASH_SOAK_CAP_KERNELS", 20) * code_bytes;
    jit::set_process_cache_cap(cap);
    const int warm = 100;  // fills the process cache to its cap and LLVM's own pools
    for (int i = 0; i < warm; ++i) ASSERT_TRUE(compile_one(i));
    const size_t live_warm = jit::cache_stats().live_code, resident_warm = resident_bytes();
    for (int i = warm; i < warm + shaders; ++i) ASSERT_TRUE(compile_one(i)) << i;
    const jit::CacheStats s = jit::cache_stats();
    const size_t resident_late = resident_bytes();
    jit::set_process_cache_cap(64ull << 20);
    jit::set_cache_options(jit::CacheOptions());
    EXPECT_LE(s.live_code, live_warm + 2) << "dropped kernels nobody holds must free their code";
    EXPECT_LE(s.process_bytes, cap + 2 * code_bytes);
    if (!sanitized) {
        // Per kernel kept, the process spends about 42 KB (its code and ORC's bookkeeping): with
        // no cap, 600 compiles grew resident memory by 25 MB.
        EXPECT_LT(double(resident_late) - double(resident_warm), 8.0 * (1 << 20))
            << shaders << " compiles: resident memory grew from " << resident_warm << " to " << resident_late;
        std::printf("%d compiles: resident %.1f MB -> %.1f MB, %zu kernels' code mapped\n", shaders,
                    resident_warm / 1048576.0, resident_late / 1048576.0, s.live_code);
    }
}
