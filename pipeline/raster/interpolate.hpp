// Perspective-correct interpolation of a triangle's words, and their analytic derivatives, for
// a run of staged lanes into the batch's input arrays.
#pragma once

#include <cstddef>
#include <cstring>

#include "context_impl.hpp"
#include "simd.hpp"
#include "tile_job.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// Interpolation passes are 8 lanes (one AVX2 register, half an AVX-512 one): a triangle gives a
// batch about 5 lanes here, so wider passes would mostly compute lanes later ones overwrite.
constexpr int pass_lanes = 8;
static_assert(block_lanes % pass_lanes == 0 && sizeof(f32x8) == pass_lanes * sizeof(float));

// The perspective-correct weights and the interpolated words of stage lanes [a, b), all from one
// triangle, into batch lanes [a - base, b - base), in whole passes of pass_lanes (the arrays have a
// block of slack past their ends; later lanes overwrite it).
void TileJob::interpolate(const TriangleWeights& w, int a, int b, int base) {
    if (a >= b) return;
    const float* const lam0 = s.lam[0].data() + base;
    const float* const lam1 = s.lam[1].data() + base;
    const float* const lam2 = s.lam[2].data() + base;
    b -= base, a -= base;
    const int e = a + ((b - a + pass_lanes - 1) & ~(pass_lanes - 1));
    float* const g0 = s.g[0].data();
    float* const g1 = s.g[1].data();
    float* const g2 = s.g[2].data();
    float* const g3 = s.g[3].data();
    const float q0 = w.q[0], q1 = w.q[1], q2 = w.q[2];
    for (int i = a; i < e; i += pass_lanes) {
        const f32x8 f0 = load8(lam0 + i) * q0, f1 = load8(lam1 + i) * q1, f2 = load8(lam2 + i) * q2;
        const f32x8 den = f0 + f1 + f2;
        // No division by a non-positive sum: weights 0 there.
        const i32x8 inside = den > 0;
        const f32x8 r = inside ? 1.0f / (inside ? den : splat8(1.0f)) : f32x8{};
        store8(g0 + i, f0 * r), store8(g1 + i, f1 * r), store8(g2 + i, f2 * r), store8(g3 + i, r);
    }
    // The triangle's words 8 at a time (the vertex stores keep attr_slack floats past the last).
    // As for depth, a0 + g1 (a1 - a0) + g2 (a2 - a0) is exact where the word is constant over the
    // triangle; infinite words (inf - inf) take the weighted sum, which carries the infinity.
    const size_t na = l.interp.size();
    float* const ta0 = s.tri_a0.data();
    float* const td1 = s.tri_d1.data();
    float* const td2 = s.tri_d2.data();
    int32_t* const tfin = s.tri_finite.data();
    static_assert(attr_slack >= sizeof(f32x8) / sizeof(float) - 1, "a triangle's last 8 words stay readable");
    for (size_t j0 = 0; j0 < na; j0 += 8) {
        const f32x8 v0 = load8(w.attr[0] + j0), d1 = load8(w.attr[1] + j0) - v0, d2 = load8(w.attr[2] + j0) - v0;
        const i32x8 finite = (d1 - d1 == 0) & (d2 - d2 == 0);
        store8(ta0 + j0, v0), store8(td1 + j0, d1), store8(td2 + j0, d2);
        std::memcpy(tfin + j0, &finite, sizeof finite);
    }
    for (size_t j = 0; j < na; ++j) {
        const float a0 = ta0[j], d1 = td1[j], d2 = td2[j];
        float* const dst = interp_dst[j];
        if (tfin[j]) {
            for (int i = a; i < e; i += pass_lanes) store8(dst + i, a0 + load8(g1 + i) * d1 + load8(g2 + i) * d2);
        } else {
            const float a1 = w.attr[1][j], a2 = w.attr[2][j];
            for (int i = a; i < e; i += pass_lanes)
                store8(dst + i, load8(g0 + i) * a0 + load8(g1 + i) * a1 + load8(g2 + i) * a2);
        }
    }
    // Derivatives: dg_k = (df_k - g_k sum df) / sum f, so d(attr) = sum_k dg_k attr_k.
    for (size_t j = 0; j < l.derivatives.size(); ++j) {
        const Link::Derivative& d = l.derivatives[j];
        const float a0 = ta0[d.attr], d1 = td1[d.attr], d2 = td2[d.attr];
        const float* df = d.axis ? w.dfy : w.dfx;
        const float sd = df[0] + df[1] + df[2];
        float* const dst = deriv_dst[j];
        if (tfin[d.attr]) {
            // sum_k (df_k - g_k sd) r attr_k with attr_k - a0 (the weights' derivatives sum to 0)
            const float c1 = df[1] * d1 + df[2] * d2;
            for (int i = a; i < e; i += pass_lanes)
                store8(dst + i, (c1 - sd * (load8(g1 + i) * d1 + load8(g2 + i) * d2)) * load8(g3 + i));
        } else {
            const float a1 = w.attr[1][d.attr], a2 = w.attr[2][d.attr];
            const float c = df[0] * a0 + df[1] * a1 + df[2] * a2;
            for (int i = a; i < e; i += pass_lanes)
                store8(dst + i,
                       (c - sd * (load8(g0 + i) * a0 + load8(g1 + i) * a1 + load8(g2 + i) * a2)) * load8(g3 + i));
        }
    }
}

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
