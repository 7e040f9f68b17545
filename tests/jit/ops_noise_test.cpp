// Noise (Op::Noise) and its gradient (Op::NoiseGrad, which analytic derivatives of noise use)
// against the interpreter, at every width and tier, for 1- to 4-component points.
#include "op_harness.hpp"

namespace smash::test {
namespace {

using ir::Op;

class JitNoise : public JitTest {};
SMASH_JIT_CONFIGS(JitNoise);

ir::Program gradient_program(int n) {
    ir::Program p = make_program("noise_grad" + std::to_string(n), {n}, {n});
    ir::Builder b(p);
    b.output(0, b.unary(Op::NoiseGrad, b.input(0)));
    return p;
}

// Points across the period (256) and its negative side, points near lattice planes (where the
// fade derivative vanishes), huge points (no fraction left) and edge components.
Lanes point_lanes(int n, uint64_t seed) {
    Random rng(seed);
    Lanes lanes(n);
    const std::vector<float> edges = {0.0f, -0.0f, inf_f,    -inf_f, nan_f,   1e-40f,
                                      1.0f, -1.0f, 255.999f, 256.0f, 0x1p23f, 1e30f};
    for (int i = 0; i < 10007; ++i) {
        std::vector<float> v(n);
        for (float& x : v) {
            switch (i % 3) {
            case 0: x = static_cast<float>(rng.uniform(-300, 300)); break;
            case 1: x = static_cast<float>(rng.integer(-40, 40) + rng.uniform(-1e-3, 1e-3)); break;
            default: x = rng.chance(0.5) ? rng.pick(edges) : static_cast<float>(rng.uniform(-4, 4));
            }
        }
        lanes.add(v);
    }
    return lanes;
}

ir::Program noise_program(int n) {
    ir::Program p = make_program("noise" + std::to_string(n), {n}, {1});
    ir::Builder b(p);
    b.output(0, b.unary(Op::Noise, b.input(0)));
    return p;
}

// docs/precision.md: <= 2^-20 absolute accurate, <= 2^-11 fast, against the double-precision run of
// the same algorithm. The documented figures (frontend/texture.hpp) are tighter: 2^-23 accurate
// (the corner dot products are rounded in float before the double interpolation: 1.44 * 2^-24
// measured), 2^-18 fast (2.1e-6 measured).
TEST_P(JitNoise, MatchesTheReference) {
    for (int n = 1; n <= 4; ++n) {
        SCOPED_TRACE("noise of width " + std::to_string(n));
        Lanes lanes = point_lanes(n, 80 + n);
        Random rng(90 + n);
        for (int i = 0; i < 10007; ++i) {  // random bit patterns below 2^23, where fractions end
            std::vector<float> v(n);
            for (float& x : v) x = rng.bits_in(0, 0x1p23f, false);
            lanes.add(v);
        }
        const bool fast_tier = fast();
        check_program(noise_program(n), config(), lanes,
                      [=](const float*, int, double) { return within_abs(fast_tier ? 0x1p-11 : 0x1p-20); });
        check_program(noise_program(n), config(), lanes,
                      [=](const float*, int, double) { return within_abs(fast_tier ? 0x1p-18 : 0x1p-23); });
    }
}

// Float evaluation of the same interpolation: corner values are exact to an ulp of 2, the
// gradient is at most ~10 in size, so 2e-5 absolute covers the rounding of every tier.
TEST_P(JitNoise, GradientMatchesTheReference) {
    for (int n = 1; n <= 4; ++n) {
        SCOPED_TRACE("noise_grad of width " + std::to_string(n));
        check_program(gradient_program(n), config(), point_lanes(n, 70 + n),
                      [](const float*, int, double) { return within_abs(2e-5); });
    }
}

}  // namespace
}  // namespace smash::test
