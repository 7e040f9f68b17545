// The interpreted tier's passes: a prepared program (interpret.hpp) run on 64 lanes at a time,
// each op the same IEEE operations, in the same order, as the JIT's lowering makes of it (the
// comments name the lowering each mirrors), so that the results agree with the compiled kernels'
// bit for bit. Compiled once per instruction set: interpret_v4.cpp (16 lanes' SLEEF build),
// interpret_v3.cpp (8 lanes'), interpret_base.cpp (4 lanes', either 4-lane build), each of which sets
// SMASH_INTERP_ISA and includes this file once. The file must be compiled with
// -ffp-contract=off (no multiply-add is fused unless written as one) and -fno-math-errno.
#pragma once

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#if SMASH_INTERP_ISA != 0
#include <immintrin.h>
#endif

#include "interpret.hpp"
#include "smash/error.hpp"
#include "smash/ir/texture.hpp"

// Only the code below takes the copy's instructions; the headers above keep the library's.
#pragma GCC push_options
#if SMASH_INTERP_ISA == 4
#define SMASH_INTERP_NS v4
#pragma GCC target("arch=x86-64-v4")
#elif SMASH_INTERP_ISA == 3
#define SMASH_INTERP_NS v3
#pragma GCC target("arch=x86-64-v3")
#elif SMASH_INTERP_ISA == 0
#define SMASH_INTERP_NS base
#pragma GCC target("sse4.1")
#else
#error "SMASH_INTERP_ISA is 4, 3 or 0"
#endif

namespace smash::jit::interp::SMASH_INTERP_NS {

using V = float __attribute__((vector_size(64)));
using VI = int32_t __attribute__((vector_size(64)));
using VU = uint32_t __attribute__((vector_size(64)));
using VD = double __attribute__((vector_size(128)));
constexpr int lanes = 16;               // of a V
constexpr int per_reg = block / lanes;  // V per register

struct alignas(64) Reg {
    V v[per_reg];
};

// ---- SLEEF: the build the JIT's kernels call at this width (math.cpp), W lanes a call: avx512f
// for 16 lanes, avx2 for 8, and for 4 avx2128 (FMA) where the CPU has AVX2 and FMA, sse4 elsewhere.
#if SMASH_INTERP_ISA == 4
constexpr int W = 16;
using S = float __attribute__((vector_size(64)));
#define SMASH_SLEEF_BUILDS(X) X(f16_u10avx512f)
#elif SMASH_INTERP_ISA == 3
constexpr int W = 8;
using S = float __attribute__((vector_size(32)));
#define SMASH_SLEEF_BUILDS(X) X(f8_u10avx2)
#else
constexpr int W = 4;
using S = float __attribute__((vector_size(16)));
#define SMASH_SLEEF_BUILDS(X) X(f4_u10avx2128) X(f4_u10sse4)
#endif
using Unary = S (*)(S);
using Binary = S (*)(S, S);

// One build's entry points.
struct Library {
    Unary exp, exp2, log, log2, sin, cos, tan;
    Binary pow;
};

extern "C" {
#define SMASH_DECLARE(build) \
    S Sleef_exp##build(S);   \
    S Sleef_exp2##build(S);  \
    S Sleef_log##build(S);   \
    S Sleef_log2##build(S);  \
    S Sleef_sin##build(S);   \
    S Sleef_cos##build(S);   \
    S Sleef_tan##build(S);   \
    S Sleef_pow##build(S, S);
SMASH_SLEEF_BUILDS(SMASH_DECLARE)
#undef SMASH_DECLARE
}

// This copy's builds, in SMASH_SLEEF_BUILDS' order.
#define SMASH_LIBRARY(build)                                                          \
    Library{Sleef_exp##build, Sleef_exp2##build, Sleef_log##build, Sleef_log2##build, \
            Sleef_sin##build, Sleef_cos##build,  Sleef_tan##build, Sleef_pow##build},
const Library libraries[] = {SMASH_SLEEF_BUILDS(SMASH_LIBRARY)};
#undef SMASH_LIBRARY
#undef SMASH_SLEEF_BUILDS

inline V sleef(Unary f, V x) {
    V r{};
    for (int g = 0; g < lanes; g += W) {
        S a;
        std::memcpy(&a, reinterpret_cast<const float*>(&x) + g, sizeof a);
        const S y = f(a);
        std::memcpy(reinterpret_cast<float*>(&r) + g, &y, sizeof y);
    }
    return r;
}

inline V sleef(Binary f, V x, V e) {
    V r{};
    for (int g = 0; g < lanes; g += W) {
        S a, b;
        std::memcpy(&a, reinterpret_cast<const float*>(&x) + g, sizeof a);
        std::memcpy(&b, reinterpret_cast<const float*>(&e) + g, sizeof b);
        const S y = f(a, b);
        std::memcpy(reinterpret_cast<float*>(&r) + g, &y, sizeof y);
    }
    return r;
}

// ---- Lane arithmetic as LLVM's instructions do it.
// Every lane v, bits kept (-0, NaN payloads): not V{} + v, which adds.
inline V splat(float v) {
    V r;
    for (int i = 0; i < lanes; ++i) r[i] = v;
    return r;
}
inline VI isplat(int32_t v) { return VI{} + v; }
inline VI bits(V x) { return __builtin_bit_cast(VI, x); }
inline V floats(VI x) { return __builtin_bit_cast(V, x); }
inline V sel(VI c, V a, V b) { return floats((c & bits(a)) | (~c & bits(b))); }
inline VI sel(VI c, VI a, VI b) { return (c & a) | (~c & b); }
inline V fabs(V x) { return floats(bits(x) & 0x7fffffff); }
inline VI isnan(V x) { return x != x; }
inline V floor(V x) {
    V r{};
    for (int i = 0; i < lanes; ++i) r[i] = __builtin_floorf(x[i]);
    return r;
}
inline V sqrt(V x) {
    V r{};
    for (int i = 0; i < lanes; ++i) r[i] = __builtin_sqrtf(x[i]);
    return r;
}
inline V fma(V a, V b, V c) {
    V r{};
    for (int i = 0; i < lanes; ++i) r[i] = __builtin_fmaf(a[i], b[i], c[i]);
    return r;
}
inline VD to_double(V x) { return __builtin_convertvector(x, VD); }
inline V to_float(VD x) { return __builtin_convertvector(x, V); }
inline VD dsqrt(VD x) {
    VD r{};
    for (int i = 0; i < lanes; ++i) r[i] = __builtin_sqrt(x[i]);
    return r;
}
// llvm.maxnum / minnum where neither operand is NaN here (sampling's clamps).
inline V maxnum(V a, V b) { return sel(a > b, a, b); }
inline V minnum(V a, V b) { return sel(a < b, a, b); }
inline VI imin(VI a, VI b) { return sel(a < b, a, b); }
inline VI imax(VI a, VI b) { return sel(a > b, a, b); }
// base[index] per lane (the kernels' gathers: loads, so any way of doing them gives the same bits).
inline VI gather(const int32_t* base, VI index) {
#if SMASH_INTERP_ISA == 4
    // The masked form with a zero source: the plain one starts from an undefined register, which
    // GCC 12 reports as uninitialised.
    return __builtin_bit_cast(VI, _mm512_mask_i32gather_epi32(_mm512_setzero_si512(), __mmask16(0xffff),
                                                              __builtin_bit_cast(__m512i, index), base, 4));
#elif SMASH_INTERP_ISA == 3
    __m256i half[2];
    std::memcpy(half, &index, sizeof half);
    for (__m256i& h : half) h = _mm256_i32gather_epi32(base, h, 4);
    VI r;
    std::memcpy(&r, half, sizeof r);
    return r;
#else
    VI r{};
    for (int i = 0; i < lanes; ++i) r[i] = base[index[i]];
    return r;
#endif
}
inline V gather(const float* base, VI index) {
    return __builtin_bit_cast(V, gather(reinterpret_cast<const int32_t*>(base), index));
}

inline bool any(VI m) {
    int32_t r = 0;
    for (int i = 0; i < lanes; ++i) r |= m[i];
    return r != 0;
}

// Op::Min / Op::Max (MathLowering::min_number / max_number): IEEE minimumNumber / maximumNumber,
// the bits of equal operands combined so that min(-0, +0) = -0 and max(-0, +0) = +0.
inline V min_number(V a, V b) {
    V r = sel(a < b, a, b);
    r = sel(isnan(b), a, r);
    return sel(a == b, floats(bits(a) | bits(b)), r);
}
inline V max_number(V a, V b) {
    V r = sel(a > b, a, b);
    r = sel(isnan(b), a, r);
    return sel(a == b, floats(bits(a) & bits(b)), r);
}

// SLEEF's 1-ULP sin, cos and tan per lane whatever the other lanes hold (MathLowering::sleef_trig):
// where a call mixes |x| < 125 with larger ones, the small lanes are computed again alone.
inline V sleef_trig(Unary f, V x) {
    V r = sleef(f, x);
    const VI small = fabs(x) < splat(125.0f);
    for (int g = 0; g < lanes; g += W) {
        bool some = false, all = true;
        for (int i = g; i < g + W; ++i) some = some || small[i], all = all && small[i];
        if (!some || all) continue;
        V only = sel(small, x, splat(0.0f));
        const V again = sleef(f, only);
        for (int i = g; i < g + W; ++i)
            if (small[i]) r[i] = again[i];
    }
    return r;
}

// pow(x, n), constant integer |n| <= 64 (MathLowering::integer_pow): squaring in double.
inline V integer_pow(V x, int e) {
    int n = e < 0 ? -e : e;
    VD base = to_double(x), r = VD{} + 1.0;
    for (bool first = true; n; n >>= 1) {
        if (n & 1) r = first ? base : r * base, first = false;
        if (n >> 1) base = base * base;
    }
    if (e < 0) r = (VD{} + 1.0) / r;
    return to_float(r);
}

// The fast tier's log2, which the accurate tier's level of detail takes where the CPU has FMA
// (MathLowering::lod_log2, fast_log2 with log_parts' integer path: the AVX-512 path gives the
// same results).
inline V fast_log2(V x) {
    const VI tiny = x < splat(0x1p-126f);
    const V scaled = sel(tiny, x * splat(0x1p23f), x);
    const VI t = bits(scaled) - 0x3f3504f3;
    V e = __builtin_convertvector(t >> 23, V);
    e = sel(tiny, e - splat(23.0f), e);
    const V m = floats((t & 0x7fffff) + 0x3f3504f3);
    const V f = m - splat(1.0f);
    static constexpr float c[] = {-0x1.fffffep-2f, 0x1.555638p-2f, -0x1.000302p-2f, 0x1.990710p-3f,
                                  -0x1.53bb74p-3f, 0x1.2fd102p-3f, -0x1.21fd54p-3f, 0x1.67ed28p-4f};
    V poly = splat(c[7]);
    for (int k = 6; k >= 0; --k) poly = fma(poly, f, splat(c[k]));
    const V p = fma(f, f * poly, f);
    V r = fma(p, splat(0x1.715476p+0f), e);
    const float inf = __builtin_inff();
    r = sel(x == splat(0.0f), splat(-inf), r);
    r = sel(x == splat(inf), splat(inf), r);
    return sel(~(x >= splat(0.0f)), splat(__builtin_nanf("")), r);  // ult: below 0 or NaN
}

// ---- Textures (TextureLowering::sample, sample_level_inline, lod).
struct Sampler {
    const ir::TextureBinding& t;
    const ir::TextureData& d;
    bool fused;  // the JIT's mul_add is an FMA on this host
    const Library& lib;
    V mul_add(V a, V b, V c) const { return fused ? fma(a, b, c) : a * b + c; }
};

inline VI wrap(VI i, VI n, ir::Wrap mode) {
    switch (mode) {
    case ir::Wrap::Repeat: {
        const VI r = sel(i < 0, i + n, i);
        return sel(r >= n, r - n, r);
    }
    case ir::Wrap::Clamp: return imax(imin(i, n - 1), isplat(0));
    case ir::Wrap::Mirror: {
        const VI n2 = n << 1;
        VI r = sel(i < 0, i + n2, i);
        r = sel(r >= n2, r - n2, r);
        return sel(r < n, r, (n2 - 1) - r);
    }
    }
    return i;
}

// One level's filtered lookup; `level` null for level 0 (its descriptor words broadcast).
inline void sample_level(const Sampler& s, const VI* level, const V* u, int dims, const VI* layer,
                         const ir::Wrap* wraps, V* out) {
    const ir::TextureBinding& t = s.t;
    const ir::TextureData& d = s.d;
    const int32_t* size0[3] = {d.width, d.height, d.depth};
    auto per_level = [&](const int32_t* field) {
        if (!level) return isplat(field[0]);
        return gather(field, *level);
    };
    auto level_size = [&](int axis) {
        const VI n0 = isplat(size0[axis][0]);
        if (!level || (t.kind == ir::TextureKind::Cube && axis == 2)) return n0;
        return imax(VI(VU(n0) >> VU(*level)), isplat(1));
    };
    const bool linear = ir::Filter(t.filter) == ir::Filter::Linear;
    VI n[3], i0[3];
    V f[3];
    for (int a = 0; a < dims; ++a) {
        n[a] = level_size(a);
        const V fn = __builtin_convertvector(n[a], V);
        V ua = u[a];
        if (wraps[a] == ir::Wrap::Repeat) ua = ua - floor(ua);
        if (wraps[a] == ir::Wrap::Mirror) {
            const V half = ua * splat(0.5f);
            ua = (half - floor(half)) * splat(2.0f);
        }
        V x = ua * fn;
        if (linear) x = x - splat(0.5f);
        x = sel(fabs(x) < splat(__builtin_inff()), x, splat(0.0f));
        x = minnum(maxnum(x, splat(-16777216.0f)), splat(16777216.0f));
        const V fl = floor(x);
        i0[a] = __builtin_convertvector(fl, VI);
        f[a] = x - fl;
    }
    const VI offset = per_level(d.offset);
    const int corners = linear ? 1 << dims : 1;
    VI idx[3][2];
    for (int a = 0; a < dims; ++a) {
        idx[a][0] = wrap(i0[a], n[a], wraps[a]);
        if (linear) idx[a][1] = wrap(i0[a] + 1, n[a], wraps[a]);
    }
    const bool unorm8 = ir::TexelFormat(t.format) == ir::TexelFormat::Unorm8;
    V wts[3][2];
    for (int a = 0; a < dims && linear; ++a) {
        wts[a][0] = splat(1.0f) - f[a], wts[a][1] = f[a];
        if (a == 0 && unorm8)
            for (V& w : wts[a]) w = w * splat(1.0f / 255.0f);
    }
    bool have[4] = {false, false, false, false};
    for (int k = 0; k < corners; ++k) {
        const VI z = dims == 3 ? idx[2][(k >> 2) & 1] : layer ? *layer : isplat(0);
        const VI y = dims >= 2 ? idx[1][(k >> 1) & 1] : isplat(0);
        const VI h = dims >= 2 ? n[1] : isplat(1);
        const VI texel = offset + (z * h + y) * n[0] + idx[0][k & 1];
        bool weighted = linear || unorm8;
        V w = unorm8 && !linear ? splat(1.0f / 255.0f) : splat(0.0f);
        for (int a = 0; a < dims && linear; ++a) w = a ? w * wts[a][(k >> a) & 1] : wts[a][(k >> a) & 1];
        const VU word = unorm8 ? VU(gather(static_cast<const int32_t*>(d.texels), texel)) : VU{};
        for (int c = 0; c < t.channels; ++c) {
            const V g = unorm8 ? __builtin_convertvector((c ? word >> (VU{} + uint32_t(8 * c)) : word) & 255u, V)
                               : gather(static_cast<const float*>(d.texels), (texel << 2) + c);
            if (!weighted) out[c] = g;
            else if (have[c]) out[c] = s.mul_add(w, g, out[c]);
            else out[c] = w * g, have[c] = true;
        }
    }
}

inline void sample(const Sampler& s, const V* coord, V lod, V* out) {
    const ir::TextureBinding& t = s.t;
    ir::Wrap wraps[3] = {ir::Wrap(t.wrap[0]), ir::Wrap(t.wrap[1]), ir::Wrap(t.wrap[2])};
    V u[3] = {coord[0], splat(0.0f), splat(0.0f)};
    int dims = ir::coordinate_width(t.kind);
    VI face;
    const VI* layer = nullptr;
    if (t.kind == ir::TextureKind::Cube) {
        const V d[3] = {coord[0], coord[1], coord[2]};
        V a[3];
        for (int k = 0; k < 3; ++k) a[k] = fabs(d[k]);
        const VI xmaj = (a[0] >= a[1]) & (a[0] >= a[2]);
        const VI ymaj = ~xmaj & (a[1] >= a[2]);
        VI pos[3];
        for (int k = 0; k < 3; ++k) pos[k] = d[k] >= splat(0.0f);
        const V nx = -d[0], ny = -d[1], nz = -d[2];
        const V sc = sel(xmaj, sel(pos[0], nz, d[2]), sel(ymaj, d[0], sel(pos[2], d[0], nx)));
        const V tc = sel(xmaj, ny, sel(ymaj, sel(pos[1], d[2], nz), ny));
        V ma = sel(xmaj, a[0], sel(ymaj, a[1], a[2]));
        ma = sel(ma > splat(0.0f), ma, splat(1.0f));
        face = sel(xmaj, sel(pos[0], isplat(0), isplat(1)),
                   sel(ymaj, sel(pos[1], isplat(2), isplat(3)), sel(pos[2], isplat(4), isplat(5))));
        u[0] = splat(0.5f) * (sc / ma + splat(1.0f));
        u[1] = splat(0.5f) * (tc / ma + splat(1.0f));
        dims = 2;
        layer = &face;
        wraps[0] = wraps[1] = ir::Wrap::Clamp;
    } else {
        for (int a = 1; a < dims; ++a) u[a] = coord[a];
    }
    const auto mip = ir::MipFilter(t.mip);
    if (mip == ir::MipFilter::None) return sample_level(s, nullptr, u, dims, layer, wraps, out);
    const int32_t top_i = s.d.levels - 1;
    const V top = splat(float(top_i));
    V l = sel(lod == lod, lod, splat(0.0f));
    l = minnum(maxnum(l, splat(0.0f)), top);
    if (mip == ir::MipFilter::Nearest) {
        const VI level = __builtin_convertvector(minnum(floor(l + splat(0.5f)), top), VI);
        return sample_level(s, &level, u, dims, layer, wraps, out);
    }
    const V fl = floor(l);
    const V frac = l - fl;
    const VI l0 = __builtin_convertvector(fl, VI);
    const VI l1 = imin(l0 + 1, isplat(top_i));
    if (any(l0 != 0)) sample_level(s, &l0, u, dims, layer, wraps, out);
    else sample_level(s, nullptr, u, dims, layer, wraps, out);
    const VI blend = frac > splat(0.0f);
    if (!any(blend)) return;
    V c[4];
    sample_level(s, &l1, u, dims, layer, wraps, c);
    for (int k = 0; k < t.channels; ++k) out[k] = sel(blend, s.mul_add(frac, c[k] - out[k], out[k]), out[k]);
}

inline V lod(const Sampler& s, const V* dx, const V* dy, int n) {
    const ir::TextureBinding& t = s.t;
    const int32_t* sizes[3] = {s.d.width, s.d.height, s.d.depth};
    V sx{}, sy{};
    for (int a = 0; a < n; ++a) {
        float size = float((t.kind == ir::TextureKind::Cube ? sizes[0] : sizes[a])[0]);
        if (t.kind == ir::TextureKind::Cube) size = size * 0.5f;
        const V x = dx[a] * splat(size), y = dy[a] * splat(size);
        sx = a ? sx + x * x : x * x;
        sy = a ? sy + y * y : y * y;
    }
    const V rho2 = sel(sx > sy, sx, sy);
    const VI minified = rho2 > splat(1.0f);
    if (!any(minified)) return splat(0.0f);
    V l = splat(0.5f) * (s.fused ? fast_log2(rho2) : sleef(s.lib.log2, rho2));
    l = minnum(maxnum(l, splat(0.0f)), splat(float(s.d.levels - 1)));
    return sel(minified, l, splat(0.0f));
}

// ---- Noise (TextureLowering::noise_lattice, noise_hashes, noise_inline, noise_gradient_inline).

// The lattice cell (wrapped to the period) and the fraction of each axis.
inline void noise_lattice(const V* p, int n, int dims, VI* cell, V* frac) {
    for (int a = 0; a < dims; ++a) {
        V x = a < n ? p[a] : splat(0.0f);
        x = sel(fabs(x) < splat(__builtin_inff()), x, splat(0.0f));
        const V fl = floor(x);
        const V wrapped = fl - floor(fl * splat(1.0f / 256)) * splat(256.0f);
        cell[a] = __builtin_convertvector(wrapped, VI) & 255;
        frac[a] = x - fl;
    }
}

// The permutation hash of every lattice corner (corner k: bit a is the offset on axis a).
inline void noise_hashes(const VI* cell, int dims, VI* hash) {
    const int* perm = ir::perlin_permutation;
    VI level[16] = {cell[0]};
    for (int a = 0, n = 1; a < dims; ++a, n *= 2) {
        VI next[16];
        for (int j = 0; j < n; ++j) {
            VI lo = gather(perm, level[j]), hi = gather(perm, level[j] + 1);
            if (a + 1 < dims) lo += cell[a + 1], hi += cell[a + 1];
            next[j] = lo;
            next[j | n] = hi;
        }
        for (int j = 0; j < 2 * n; ++j) level[j] = next[j];
    }
    for (int k = 0; k < (1 << dims); ++k) hash[k] = level[k];
}

inline V sign_of(VI h, int bit, V v) { return sel((h & bit) == 0, v, -v); }

// grad(h, q) and grad4(h, q) as the reference, in float.
inline V grad(VI hash, const V* q, int dims) {
    if (dims == 3) {
        const VI h = hash & 15;
        const V u = sel(h < 8, q[0], q[1]);
        const V xz = sel((h == 12) | (h == 14), q[0], q[2]);
        const V v = sel(h < 4, q[1], xz);
        return sign_of(h, 1, u) + sign_of(h, 2, v);
    }
    const VI h = hash & 31;
    const V a = sel(h < 24, q[0], q[1]);
    const V b = sel(h < 16, q[1], q[2]);
    const V c = sel(h < 8, q[2], q[3]);
    return (sign_of(h, 1, a) + sign_of(h, 2, b)) + sign_of(h, 4, c);
}

// Perlin's improved noise; the interpolation in double (the accurate tier's).
inline V noise(const V* p, int n) {
    const int dims = n == 4 ? 4 : 3;
    VI cell[4];
    V frac[4];
    noise_lattice(p, n, dims, cell, frac);
    auto fade = [](VD t) { return ((t * t) * t) * (t * (t * 6.0 - 15.0) + 10.0); };
    auto lerp = [](VD t, VD a, VD b) { return a + t * (b - a); };
    VI hash[16];
    noise_hashes(cell, dims, hash);
    VD corner[16];
    for (int k = 0; k < (1 << dims); ++k) {
        V q[4];
        for (int a = 0; a < dims; ++a) q[a] = (k >> a) & 1 ? frac[a] - splat(1.0f) : frac[a];
        corner[k] = to_double(grad(hash[k], q, dims));
    }
    for (int a = 0, m = 1 << dims; a < dims; ++a, m /= 2) {
        const VD t = fade(to_double(frac[a]));
        for (int j = 0; j < m / 2; ++j) corner[j] = lerp(t, corner[2 * j], corner[2 * j + 1]);
    }
    return to_float(dims == 4 ? corner[0] * ir::noise_4d_scale : corner[0]);
}

// Its gradient, as dual numbers, in float.
inline void noise_gradient(const V* p, int n, V* out) {
    const int dims = n == 4 ? 4 : 3;
    VI cell[4];
    V frac[4];
    noise_lattice(p, n, dims, cell, frac);
    const int corners = 1 << dims;
    VI hash[16];
    noise_hashes(cell, dims, hash);
    V v[16], g[16][4];
    for (int k = 0; k < corners; ++k) {
        V q[4];
        for (int a = 0; a < dims; ++a) q[a] = (k >> a) & 1 ? frac[a] - splat(1.0f) : frac[a];
        v[k] = grad(hash[k], q, dims);
        for (int a = 0; a < dims; ++a) {
            V e[4];
            for (int i = 0; i < dims; ++i) e[i] = splat(i == a ? 1.0f : 0.0f);
            g[k][a] = grad(hash[k], e, dims);
        }
    }
    for (int a = 0, m = corners; a < dims; ++a, m /= 2) {
        const V f = frac[a], f1 = f - splat(1.0f);
        const V t = ((f * f) * f) * (f * (f * splat(6.0f) - splat(15.0f)) + splat(10.0f));
        const V dt = splat(30.0f) * ((f * f) * (f1 * f1));
        for (int k = 0; k < m / 2; ++k) {
            const V lo = v[2 * k], hi = v[2 * k + 1];
            for (int i = 0; i < dims; ++i) {
                const V d = g[2 * k][i] + t * (g[2 * k + 1][i] - g[2 * k][i]);
                g[k][i] = i == a ? d + dt * (hi - lo) : d;
            }
            v[k] = lo + t * (hi - lo);
        }
    }
    for (int a = 0; a < n; ++a) {
        const V r = dims == 4 ? g[0][a] * splat(float(ir::noise_4d_scale)) : g[0][a];
        out[a] = sel(fabs(p[a]) < splat(__builtin_inff()), r, splat(0.0f));
    }
}

// ---- The pass.

// Memory of at least the bytes asked for, 64-byte aligned, grown as needed and freed with it.
class Scratch {
public:
    Scratch() = default;
    Scratch(const Scratch&) = delete;
    Scratch& operator=(const Scratch&) = delete;
    ~Scratch() { std::free(p_); }
    void* get(size_t bytes) {
        if (bytes > size_) {
            std::free(p_);
            size_ = (bytes + 63) / 64 * 64;
            p_ = std::aligned_alloc(64, size_);
            if (!p_) throw std::bad_alloc();
        }
        return p_;
    }

private:
    void* p_ = nullptr;
    size_t size_ = 0;
};

struct Frame {
    bool loop = false;
    uint32_t trips = 0;
    VI entry[per_reg], cond[per_reg], alive[per_reg], cont[per_reg];
};

class Pass {
public:
    Pass(const Interpreted& k, Reg* regs, const float* uniforms, Frame* frames)
        : k_(k), lib_(libraries[k.sleef_build]), R_(regs), uniforms_(uniforms), frames_(frames) {}

    // Lanes x octaves not evaluated (KernelCounters::octaves_skipped), over all blocks run.
    uint64_t skipped = 0;

    // One block of lanes: exec and active as masks per V. Returns the lanes forced out of loops.
    uint64_t run(const VI* exec, const VI* active) {
        for (int j = 0; j < per_reg; ++j) exec_[j] = exec[j], active_[j] = active[j];
        hits_ = 0;
        top_ = 0;
        const std::vector<Instr>& code = k_.code;
        for (size_t pc = 0; pc < code.size();) pc = step(code[pc], pc);
        return hits_;
    }

private:
    V& r(int32_t reg, int j) { return R_[reg].v[j]; }
    VI m(int32_t reg, int j) const { return bits(R_[reg].v[j]); }

    // The innermost loop's lanes that may still run this iteration, or all.
    VI loop_active(int j) const {
        for (int f = top_ - 1; f >= 0; --f)
            if (frames_[f].loop) return frames_[f].alive[j] & ~frames_[f].cont[j];
        return isplat(-1);
    }
    Frame& innermost_loop() {
        for (int f = top_ - 1;; --f)
            if (frames_[f].loop) return frames_[f];
    }
    bool any_of(const VI* mask) const {
        VI a{};
        for (int j = 0; j < per_reg; ++j) a |= mask[j];
        return any(a);
    }

    // A loop's header: a new iteration if any lane is alive, else the loop's end.
    size_t header(const Instr& loop, size_t at) {
        Frame& f = frames_[top_ - 1];
        for (int j = 0; j < per_reg; ++j) f.cont[j] = isplat(0);
        if (any_of(f.alive)) {
            for (int j = 0; j < per_reg; ++j) exec_[j] = f.alive[j];
            return at + 1;
        }
        --top_;
        for (int j = 0; j < per_reg; ++j) exec_[j] = f.entry[j] & loop_active(j);
        return size_t(loop.jump) + 1;
    }

    size_t step(const Instr& s, size_t pc);
    void value(const Instr& s);
    void octave(const Instr& s);

    const Interpreted& k_;
    const Library& lib_;
    Reg* R_;
    const float* uniforms_;
    Frame* frames_;
    int top_ = 0;
    VI exec_[per_reg], active_[per_reg];
    uint64_t hits_ = 0;
};

inline size_t Pass::step(const Instr& s, size_t pc) {
    using ir::Op;
    switch (s.op) {
    case Op::If: {
        Frame& f = frames_[top_++];
        f.loop = false;
        VI then[per_reg];
        for (int j = 0; j < per_reg; ++j)
            f.entry[j] = exec_[j], f.cond[j] = m(s.src[0][0], j), then[j] = exec_[j] & f.cond[j];
        if (!any_of(then)) return step(k_.code[size_t(s.jump)], size_t(s.jump));  // its Else or EndIf
        for (int j = 0; j < per_reg; ++j) exec_[j] = then[j];
        return pc + 1;
    }
    case Op::Else: {
        const Frame& f = frames_[top_ - 1];
        VI other[per_reg];
        for (int j = 0; j < per_reg; ++j) other[j] = f.entry[j] & ~f.cond[j] & loop_active(j);
        if (!any_of(other)) return step(k_.code[size_t(s.jump)], size_t(s.jump));
        for (int j = 0; j < per_reg; ++j) exec_[j] = other[j];
        return pc + 1;
    }
    case Op::EndIf: {
        const Frame& f = frames_[--top_];
        for (int j = 0; j < per_reg; ++j) exec_[j] = f.entry[j] & loop_active(j);
        return pc + 1;
    }
    case Op::Loop: {
        Frame& f = frames_[top_++];
        f.loop = true;
        f.trips = 0;
        for (int j = 0; j < per_reg; ++j) f.entry[j] = exec_[j], f.alive[j] = exec_[j];
        return header(s, pc);
    }
    case Op::Break: {
        Frame& f = innermost_loop();
        for (int j = 0; j < per_reg; ++j) {
            const VI leaving = exec_[j] & m(s.src[0][0], j);
            f.alive[j] &= ~leaving;
            exec_[j] &= ~leaving;
        }
        return pc + 1;
    }
    case Op::Continue: {
        Frame& f = innermost_loop();
        for (int j = 0; j < per_reg; ++j) {
            const VI skipping = exec_[j] & m(s.src[0][0], j);
            f.cont[j] |= skipping;
            exec_[j] &= ~skipping;
        }
        return pc + 1;
    }
    case Op::Latch: {
        Frame& f = frames_[top_ - 1];
        for (int j = 0; j < per_reg; ++j) f.cont[j] = isplat(0), exec_[j] = f.alive[j];
        return pc + 1;
    }
    case Op::EndLoop: {
        Frame& f = frames_[top_ - 1];
        if (++f.trips >= k_.loop_limit) {
            // The iteration limit: the lanes still in the loop leave it and are counted (not
            // helper lanes).
            for (int j = 0; j < per_reg; ++j) {
                const VI stuck = f.alive[j] & active_[j];
                for (int i = 0; i < lanes; ++i) hits_ += stuck[i] != 0;
            }
            --top_;
            for (int j = 0; j < per_reg; ++j) exec_[j] = f.entry[j] & loop_active(j);
            return pc + 1;
        }
        const size_t loop = size_t(s.jump);
        return header(k_.code[loop], loop);
    }
    default: value(s); return pc + 1;
    }
}

inline void Pass::value(const Instr& s) {
    using ir::Op;
    const int w = s.width;
    auto a = [&](int c, int j) -> V& { return r(s.src[0][c], j); };
    auto b = [&](int c, int j) -> V& { return r(s.src[1][c], j); };
    auto c3 = [&](int c, int j) -> V& { return r(s.src[2][c], j); };
    auto d = [&](int c, int j) -> V& { return r(s.dst[c], j); };
    auto each = [&](auto f) {
        for (int c = 0; c < w; ++c)
            for (int j = 0; j < per_reg; ++j) d(c, j) = f(c, j);
    };
    switch (s.op) {
    case Op::Input:  // packed: two u16 (MathLowering::unpack_u16)
        for (int j = 0; j < per_reg; ++j) {
            const VU word = VU(bits(a(0, j)));
            d(0, j) = __builtin_convertvector(word & 0xffffu, V);
            d(1, j) = __builtin_convertvector(word >> 16, V);
        }
        return;
    case Op::Output:
        for (int j = 0; j < per_reg; ++j) {
            if (s.packed) {  // MathLowering::pack_u16
                auto to_u16 = [](V x) {
                    V v = sel(x > splat(0.0f), x, splat(0.0f));
                    v = sel(v > splat(65535.0f), splat(65535.0f), v);
                    VU u{};
                    for (int i = 0; i < lanes; ++i) u[i] = uint32_t(__builtin_roundevenf(v[i]));
                    return u;
                };
                d(0, j) = floats(VI(to_u16(a(0, j)) | (to_u16(a(1, j)) << 16)));
                continue;
            }
            // Lowering::output_value: a NaN made by arithmetic is stored as the default quiet NaN.
            for (int c = 0; c < w; ++c)
                d(c, j) = s.kept >> c & 1 ? a(c, j) : sel(isnan(a(c, j)), floats(isplat(0x7fc00000)), a(c, j));
        }
        return;
    case Op::Load: return each([&](int c, int j) { return a(c, j); });
    case Op::Store:  // select(exec, new, old)
        for (int c = 0; c < w; ++c)
            for (int j = 0; j < per_reg; ++j) d(c, j) = sel(exec_[j], a(c, j), d(c, j));
        return;
    case Op::Neg: return each([&](int c, int j) { return -a(c, j); });
    case Op::Add: return each([&](int c, int j) { return a(c, j) + b(c, j); });
    case Op::Sub: return each([&](int c, int j) { return a(c, j) - b(c, j); });
    case Op::Mul: return each([&](int c, int j) { return a(c, j) * b(c, j); });
    case Op::Div: return each([&](int c, int j) { return a(c, j) / b(c, j); });
    case Op::Abs: return each([&](int c, int j) { return fabs(a(c, j)); });
    case Op::Floor: return each([&](int c, int j) { return floor(a(c, j)); });
    case Op::Frac:
        return each([&](int c, int j) {
            const V x = a(c, j) - floor(a(c, j));
            return sel(x >= splat(1.0f), splat(0x1.fffffep-1f), x);
        });
    case Op::Min: return each([&](int c, int j) { return min_number(a(c, j), b(c, j)); });
    case Op::Max: return each([&](int c, int j) { return max_number(a(c, j), b(c, j)); });
    case Op::Clamp: return each([&](int c, int j) { return min_number(max_number(a(c, j), b(c, j)), c3(c, j)); });
    case Op::Lerp: return each([&](int c, int j) { return a(c, j) + c3(c, j) * (b(c, j) - a(c, j)); });
    case Op::Sqrt: return each([&](int c, int j) { return sqrt(a(c, j)); });
    case Op::Rsqrt: return each([&](int c, int j) { return to_float((VD{} + 1.0) / dsqrt(to_double(a(c, j)))); });
    case Op::Exp: return each([&](int c, int j) { return sleef(lib_.exp, a(c, j)); });
    case Op::Exp2: return each([&](int c, int j) { return sleef(lib_.exp2, a(c, j)); });
    case Op::Log: return each([&](int c, int j) { return sleef(lib_.log, a(c, j)); });
    case Op::Log2: return each([&](int c, int j) { return sleef(lib_.log2, a(c, j)); });
    case Op::Sin: return each([&](int c, int j) { return sleef_trig(lib_.sin, a(c, j)); });
    case Op::Cos: return each([&](int c, int j) { return sleef_trig(lib_.cos, a(c, j)); });
    case Op::Tan: return each([&](int c, int j) { return sleef_trig(lib_.tan, a(c, j)); });
    case Op::Pow:
        return each([&](int c, int j) {
            return s.int_pow >> c & 1 ? integer_pow(a(c, j), s.exponent[c]) : sleef(lib_.pow, a(c, j), b(c, j));
        });
    case Op::Dot:
        for (int j = 0; j < per_reg; ++j) {
            const int n = s.arg_width;
            if (s.cosine) {  // MathLowering::cosine
                VD sa{}, sb{}, dd{};
                for (int i = 0; i < n; ++i) {
                    const VD x = to_double(a(i, j)), y = to_double(b(i, j));
                    sa = i ? sa + x * x : x * x;
                    sb = i ? sb + y * y : y * y;
                    dd = i ? dd + x * y : x * y;
                }
                const VD p = sa * sb;
                const VD q = dd / dsqrt(p);
                const VD zero{};
                d(0, j) = to_float(p == zero ? zero : q);
                continue;
            }
            V sum = a(0, j) * b(0, j);  // MathLowering::dot, accurate: in order, no FMA
            for (int i = 1; i < n; ++i) sum = sum + a(i, j) * b(i, j);
            d(0, j) = sum;
        }
        return;
    case Op::Cross:
        for (int j = 0; j < per_reg; ++j) {
            const V x = a(1, j) * b(2, j) - a(2, j) * b(1, j);
            const V y = a(2, j) * b(0, j) - a(0, j) * b(2, j);
            const V z = a(0, j) * b(1, j) - a(1, j) * b(0, j);
            d(0, j) = x, d(1, j) = y, d(2, j) = z;
        }
        return;
    case Op::Length:  // in double, rounded once
        for (int j = 0; j < per_reg; ++j) {
            VD sum{};
            for (int i = 0; i < s.arg_width; ++i) {
                const VD x = to_double(a(i, j));
                sum = i ? sum + x * x : x * x;
            }
            d(0, j) = to_float(dsqrt(sum));
        }
        return;
    case Op::Normalize:  // MathLowering::normalize, accurate
        for (int j = 0; j < per_reg; ++j) {
            VD x[4], sum{};
            for (int i = 0; i < w; ++i) {
                x[i] = to_double(a(i, j));
                sum = i ? sum + x[i] * x[i] : x[i] * x[i];
            }
            const V sf = to_float(sum);
            const V r = sqrt(sf);
            const VI normal = (sf >= 0x1p-126f) & (sf <= 0x1p127f);
            V direct[4];
            for (int i = 0; i < w; ++i) direct[i] = a(i, j) / r;
            bool all = true;
            for (int k = 0; k < lanes; ++k) all = all && normal[k];
            if (all) {
                for (int i = 0; i < w; ++i) d(i, j) = direct[i];
                continue;
            }
            // x / |x| in double, rounded once, the zero vector to itself, where |x|^2 is no normal float.
            const VD zero{};
            const VD inv = (VD{} + 1.0) / dsqrt(sum);
            const auto is_zero = sum == zero;
            for (int i = 0; i < w; ++i) d(i, j) = sel(normal, direct[i], to_float(is_zero ? zero : x[i] * inv));
        }
        return;
    case Op::DerivX:
    case Op::DerivY: {  // TextureLowering::derivative: within each 2x2 quad of lanes
        const int bit = s.op == Op::DerivX ? 1 : 2;
        VI hi, lo;
        for (int i = 0; i < lanes; ++i) hi[i] = i | bit, lo[i] = i & ~bit;
        return each([&](int c, int j) { return __builtin_shuffle(a(c, j), hi) - __builtin_shuffle(a(c, j), lo); });
    }
    case Op::Lod:
    case Op::Sample: {
        const ir::TextureBinding& t = k_.textures[size_t(s.slot)];
        const ir::TextureData* data;
        std::memcpy(&data, uniforms_ + t.offset, sizeof data);
        const Sampler sampler{t, *data, k_.fma, lib_};
        for (int j = 0; j < per_reg; ++j) {
            if (s.op == Op::Lod) {
                V dx[4], dy[4];
                for (int i = 0; i < s.arg_width; ++i) dx[i] = a(i, j), dy[i] = b(i, j);
                d(0, j) = lod(sampler, dx, dy, s.arg_width);
                continue;
            }
            V coord[4], out[4];
            for (int i = 0; i < s.arg_width; ++i) coord[i] = a(i, j);
            sample(sampler, coord, b(0, j), out);
            for (int c = 0; c < w; ++c) d(c, j) = out[c];
        }
        return;
    }
    case Op::Noise:
        for (int j = 0; j < per_reg; ++j) {
            V p[4];
            for (int i = 0; i < s.arg_width; ++i) p[i] = a(i, j);
            d(0, j) = noise(p, s.arg_width);
        }
        return;
    case Op::NoiseGrad:
        for (int j = 0; j < per_reg; ++j) {
            V p[4], g[4];
            for (int i = 0; i < s.arg_width; ++i) p[i] = a(i, j);
            noise_gradient(p, s.arg_width, g);
            for (int c = 0; c < w; ++c) d(c, j) = g[c];
        }
        return;
    case Op::Octave:
    case Op::OctaveGrad: return octave(s);
    case Op::Lt: return each([&](int c, int j) { return floats(a(c, j) < b(c, j)); });
    case Op::Le: return each([&](int c, int j) { return floats(a(c, j) <= b(c, j)); });
    case Op::Gt: return each([&](int c, int j) { return floats(a(c, j) > b(c, j)); });
    case Op::Ge: return each([&](int c, int j) { return floats(a(c, j) >= b(c, j)); });
    case Op::Eq: return each([&](int c, int j) { return floats(a(c, j) == b(c, j)); });
    case Op::Ne: return each([&](int c, int j) { return floats(a(c, j) != b(c, j)); });
    case Op::And: return each([&](int c, int j) { return floats(bits(a(c, j)) & bits(b(c, j))); });
    case Op::Or: return each([&](int c, int j) { return floats(bits(a(c, j)) | bits(b(c, j))); });
    case Op::Not: return each([&](int c, int j) { return floats(~bits(a(c, j))); });
    case Op::Select: return each([&](int c, int j) { return sel(bits(a(c, j)), b(c, j), c3(c, j)); });
    default: SMASH_ASSERT(false, "an op prepare_interpreted() does not pass");
    }
}

// One fractal/turbulence octave or its gradient (Lowering::lower_octave): plain, or band limited,
// the noise skipped in a step of W lanes where no executing lane keeps part of it (counted, for
// an Octave, like the kernels' steps; the values are the same either way).
inline void Pass::octave(const Instr& s) {
    const bool is_grad = s.op == ir::Op::OctaveGrad;
    const int n = s.arg_width;
    const float f = s.imm[0], m = s.imm[2];
    const bool absolute = s.imm[1] != 0, band_limited = s.src[2][0] >= 0;
    for (int j = 0; j < per_reg; ++j) {
        V p[4], q[4];
        for (int c = 0; c < n; ++c) p[c] = r(s.src[0][c], j), q[c] = f == 1.0f ? p[c] : p[c] * splat(f);
        const V alpha = r(s.src[1][0], j);
        V w = splat(1.0f);
        VI drop = isplat(0);
        if (band_limited) {
            const V x = splat(f) * r(s.src[2][0], j);
            const VI keep = ~(x > splat(0.5f));  // ule: also NaN, the plain sum
            drop = x >= splat(1.0f);
            const V t = splat(2.0f) * x - splat(1.0f);
            const V fade = splat(1.0f) - (t * t) * (splat(3.0f) - splat(2.0f) * t);
            w = sel(keep, splat(1.0f), sel(drop, splat(0.0f), fade));
            const VI needed = exec_[j] & ~drop;
            bool any_needed = false;
            for (int g = 0; g < lanes; g += W) {
                bool need = false;
                for (int i = g; i < g + W; ++i) need = need || needed[i];
                any_needed = any_needed || need;
                if (!need && !is_grad)
                    for (int i = g; i < g + W; ++i) skipped += (exec_[j][i] & active_[j][i]) != 0;
            }
            if (!any_needed) {
                if (is_grad)
                    for (int c = 0; c < n; ++c) r(s.dst[c], j) = splat(0.0f);
                else r(s.dst[0], j) = alpha * splat(m);
                continue;
            }
        }
        const V nz = !is_grad || absolute ? noise(q, n) : splat(0.0f);
        if (!is_grad) {
            const V g = absolute ? fabs(nz) : nz;
            r(s.dst[0], j) = band_limited ? alpha * (w * g + (splat(1.0f) - w) * splat(m)) : alpha * g;
            continue;
        }
        V gr[4];
        noise_gradient(q, n, gr);
        V coef = band_limited ? alpha * w : alpha;
        if (absolute) coef = sel(nz < splat(0.0f), -coef, coef);
        coef = coef * splat(f);
        for (int c = 0; c < n; ++c) {
            V x = coef * gr[c];
            if (band_limited) x = sel(drop, splat(0.0f), x);
            r(s.dst[c], j) = x;
        }
    }
}

uint64_t run(const Interpreted& k, const float* const* in, float* const* out, const float* uniforms, uint64_t n,
             const uint32_t* mask, KernelCounters* counters) {
    // The pass's registers and control frames, kept per thread (allocated 64-byte aligned by hand:
    // the standard allocator, instantiated outside this file's target region, may not know that
    // these types need it).
    thread_local Scratch file, frames;
    Reg* R = static_cast<Reg*>(file.get(sizeof(Reg) * size_t(k.registers)));
    Frame* frame_stack = static_cast<Frame*>(frames.get(sizeof(Frame) * size_t(k.max_depth)));
    for (int f = 0; f < k.max_depth; ++f) new (frame_stack + f) Frame();
    auto fill = [&](int32_t reg, float v) {
        for (int j = 0; j < per_reg; ++j) R[reg].v[j] = splat(v);
    };
    for (const auto& [reg, v] : k.constants) fill(reg, v);
    for (const auto& [reg, word] : k.uniforms) fill(reg, uniforms[word]);
    Pass pass(k, R, uniforms, frame_stack);
    uint64_t hits = 0;
    for (uint64_t l0 = 0; l0 < n; l0 += block) {
        const int count = int(n - l0 < uint64_t(block) ? n - l0 : uint64_t(block));
        // Inputs: the block's lanes, zeros past n (the kernels' masked loads).
        for (const auto& [reg, word] : k.inputs) {
            float* to = reinterpret_cast<float*>(&R[reg]);
            std::memcpy(to, in[word] + l0, sizeof(float) * size_t(count));
            if (count < block) std::memset(to + count, 0, sizeof(float) * size_t(block - count));
        }
        VI tail[per_reg], active[per_reg];
        for (int j = 0; j < per_reg; ++j)
            for (int i = 0; i < lanes; ++i) {
                const uint64_t lane = l0 + uint64_t(j * lanes + i);
                const bool in_range = j * lanes + i < count;
                const bool set = !mask || (mask[lane >> 5] >> (lane & 31) & 1);
                tail[j][i] = in_range ? -1 : 0;
                active[j][i] = in_range && set ? -1 : 0;
            }
        for (int32_t reg : k.variables) fill(reg, 0.0f);
        hits += pass.run(k.derivatives ? tail : active, active);
        // Outputs: the active lanes only (the kernels' masked stores).
        for (const auto& [reg, word] : k.outputs) {
            const float* from = reinterpret_cast<const float*>(&R[reg]);
            float* to = out[word] + l0;
            for (int i = 0; i < count; ++i)
                if (active[i / lanes][i % lanes]) to[i] = from[i];
        }
    }
    if (counters) counters->octaves_skipped += pass.skipped;
    return hits;
}

}  // namespace smash::jit::interp::SMASH_INTERP_NS

#pragma GCC pop_options
