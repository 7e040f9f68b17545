// JIT transcendental ops (exp, exp2, log, log2, pow, sin, cos, tan) against the interpreter, at every
// width and tier, under docs/precision.md's bounds.
#include <numbers>

#include "op_harness.hpp"

namespace smash::test {
namespace {

using ir::Op;

class JitMath : public JitTest {};
SMASH_JIT_CONFIGS(JitMath);

constexpr int random_lanes = 10007;

// exp, exp2: <= 1 ULP accurate, <= 3 + 2|x| ULP fast.
BoundFn exp_bound(bool fast) {
    return [=](const float* a, int, double) { return within_ulps(fast ? 3 + 2 * std::fabs(a[0]) : 1); };
}

// `scale` maps the exp2 domain onto the op's (1 for exp2, ln 2 for exp): the whole range from
// underflow through denormal results to overflow, arguments near 0 (results near 1), and integers.
Lanes exp_lanes(double scale, uint64_t seed) {
    Random rng(seed);
    Lanes lanes = grid(edge_values(), 1);
    for (int i = 0; i < random_lanes; ++i) {
        double x = 0;
        switch (i % 7) {
        case 0: x = rng.uniform(-155, 130); break;
        case 1: x = rng.uniform(-1, 1); break;
        case 2: x = rng.log_uniform(-149, -8); break;
        case 3: x = rng.uniform(120, 128.5); break;
        case 4: x = rng.uniform(-151, -120); break;                                       // denormal results
        case 5: x = rng.chance(0.5) ? rng.bits_in(0, 130) : -rng.bits_in(0, 155); break;  // random bit patterns
        default: x = rng.integer(-152, 130);
        }
        lanes.add({static_cast<float>(x * scale)});
    }
    return lanes;
}

TEST_P(JitMath, Exp) {
    check_program(elementwise_program(Op::Exp), config(), exp_lanes(std::numbers::ln2, 31), exp_bound(fast()));
}

TEST_P(JitMath, Exp2) { check_program(elementwise_program(Op::Exp2), config(), exp_lanes(1, 32), exp_bound(fast())); }

// log, log2: <= 1 ULP accurate; fast < 2^-21 absolute on [0.5, 2], <= 3 ULP outside.
BoundFn log_bound(bool fast) {
    return [=](const float* a, int, double) {
        if (!fast) return within_ulps(1);
        return a[0] >= 0.5f && a[0] <= 2.0f ? within_abs(0x1p-21) : within_ulps(3);
    };
}

// Positive values over every binade (denormals included), values near 1 where the result is tiny,
// [0.5, 2], and negatives (NaN).
Lanes log_lanes(uint64_t seed) {
    Random rng(seed);
    Lanes lanes = grid(edge_values(), 1);
    for (int i = 0; i < random_lanes; ++i) {
        switch (i % 6) {
        case 0: lanes.add({std::fabs(rng.any_finite())}); break;
        case 1: lanes.add({rng.log_uniform(-149, 127, true)}); break;
        case 2: lanes.add({static_cast<float>(1 + std::ldexp(rng.uniform(-1, 1), -rng.integer(1, 24)))}); break;
        case 3: lanes.add({static_cast<float>(rng.uniform(0.5, 2))}); break;
        case 4: lanes.add({-rng.log_uniform(-149, 127, true)}); break;
        default: lanes.add({rng.any_bits()});
        }
    }
    return lanes;
}

TEST_P(JitMath, Log) { check_program(elementwise_program(Op::Log), config(), log_lanes(33), log_bound(fast())); }
TEST_P(JitMath, Log2) { check_program(elementwise_program(Op::Log2), config(), log_lanes(34), log_bound(fast())); }

// pow: <= 1 ULP accurate. Fast: "as exp2(y * log2 x)" with the fast exp2 and log2, so for finite
// x != 0 and finite y, with t = y * log2|x|: the log2 error L (2^-21 absolute on [0.5, 2], else 3 ULP
// of log2|x|) times |y|, plus the rounding of the product (u |t|), perturbs t by dt, which exp2
// turns into a relative error expm1(ln 2 * dt) (< 2^24 times that in ULP), on top of the fast
// exp2's own 3 + 2|t| ULP. Special values follow the accurate tier in both.
BoundFn pow_bound(bool fast) {
    return [=](const float* a, int, double) {
        const double x = std::fabs(a[0]), y = a[1];
        if (!fast || !std::isfinite(x) || x == 0 || !std::isfinite(y)) return within_ulps(1);
        const double l = std::log2(x), t = y * l;
        const double log_error = x >= 0.5 && x <= 2 ? 0x1p-21 : 3 * ulp_of(static_cast<float>(l));
        const double dt = std::fabs(y) * log_error + std::fabs(t) * unit_roundoff;
        return within_ulps(3 + 2 * std::fabs(t) + std::expm1(std::numbers::ln2 * dt) * 0x1p24);
    };
}

// Lanes sweep bases of random bit patterns with exponents that put t = y log2|x| anywhere from
// total underflow through denormal results (t in [-149, -126), where SLEEF's pow measured 0.78 ULP
// of the denormal spacing against 0.58 for normal results) to overflow.
Lanes pow_lanes(uint64_t seed) {
    Random rng(seed);
    Lanes lanes =
        grid({0.0f,  -0.0f, 1.0f,   -1.0f, 2.0f,   -2.0f,  0.5f,  -0.5f,  3.0f,   -3.0f,  0.1f,    10.0f,     2.5f,
              -2.5f, inf_f, -inf_f, nan_f, 1e-40f, 1e-30f, 1e30f, -1e30f, 127.0f, 128.0f, -149.0f, 1.0000001f},
             2);
    for (int i = 0; i < random_lanes;) {
        double x = 0, y = 0;
        switch (i % 7) {
        case 0: x = rng.uniform(0, 100), y = rng.uniform(-40, 40); break;
        case 1: x = rng.log_uniform(-40, 6, true), y = rng.uniform(-40, 40); break;
        case 2: x = 1 + rng.uniform(-1e-2, 1e-2), y = rng.uniform(-5000, 5000); break;
        case 3: x = -rng.uniform(0, 100), y = rng.integer(-40, 40); break;
        case 4: {  // denormal results
            x = rng.bits_in(0x1p-149f, max_f);
            y = rng.uniform(-149.5, -126) / std::log2(x);
            break;
        }
        case 5: x = rng.bits_in(0x1p-149f, max_f), y = rng.uniform(-149.5, 128) / std::log2(x); break;
        default: x = rng.uniform(0, 100), y = rng.integer(-40, 40); break;
        }
        const float xf = static_cast<float>(x), yf = static_cast<float>(y);
        const double t = yf * std::log2(std::fabs(xf));
        if (xf == 0 || !(t > -149 && t < 127.99)) continue;  // no overflow, no total underflow
        lanes.add({xf, yf});
        ++i;
    }
    // Negative bases with non-integer exponents: NaN.
    for (int i = 0; i < 200; ++i) lanes.add({-static_cast<float>(rng.uniform(0.01, 100)), 0.5f + rng.integer(-20, 20)});
    return lanes;
}

TEST_P(JitMath, Pow) { check_program(elementwise_program(Op::Pow), config(), pow_lanes(35), pow_bound(fast())); }

// pow(x, n) with a constant integer n (a Phong exponent) takes repeated squaring in double: within
// 1 ULP in both tiers, C99's special values included.
TEST_P(JitMath, PowConstantIntegerExponent) {
    for (float n : {0.0f, 1.0f, 2.0f, 3.0f, 5.0f, 40.0f, 64.0f, -1.0f, -2.0f, -7.0f, -64.0f, -0.0f}) {
        SCOPED_TRACE("exponent " + std::to_string(n));
        ir::Program p = make_program("pow_const", {1}, {1});
        ir::Builder b(p);
        b.output(0, b.binary(Op::Pow, b.input(0), b.constant(n)));
        Random rng(36);
        Lanes lanes = grid({0.0f,  -0.0f,  1.0f,    -1.0f,  2.0f,  -2.0f,  0.5f,  -0.5f,     inf_f,      -inf_f,
                            nan_f, 1e-40f, -1e-40f, 1e-30f, 1e30f, -1e30f, max_f, 0x1p-149f, 1.0000001f, 0.9999999f},
                           1);
        for (int i = 0; i < random_lanes; ++i)
            lanes.add({i % 2 ? static_cast<float>(rng.uniform(-1.5, 1.5)) : rng.log_uniform(-60, 60)});
        check_program(p, config(), lanes, [](const float*, int, double) { return within_ulps(1); });
    }
}

// sin, cos: <= 1 ULP for any |x| accurate; fast <= 2^-11 absolute on [-pi, pi], |x| * 2^-12
// outside. Both: |result| <= 1.
BoundFn trig_bound(bool fast) {
    return [=](const float* a, int, double) {
        if (!fast) return within_ulps(1);
        const double x = std::fabs(a[0]);
        return within_abs(x <= std::numbers::pi ? 0x1p-11 : x * 0x1p-12);
    };
}

// [-pi, pi], [-1e4, 1e4], huge arguments up to FLT_MAX, floats next to multiples of pi/2 (where
// the result is tiny and range reduction must be exact enough to get it to 1 ULP), and random bit
// patterns of every finite float (SLEEF's sin and cos measured 0.85 ULP there).
Lanes trig_lanes(uint64_t seed) {
    Random rng(seed);
    Lanes lanes = grid(edge_values(), 1);
    for (int i = 0; i < random_lanes; ++i) {
        switch (i % 5) {
        case 4: lanes.add({rng.any_finite()}); break;
        case 0: lanes.add({static_cast<float>(rng.uniform(-std::numbers::pi, std::numbers::pi))}); break;
        case 1: lanes.add({static_cast<float>(rng.uniform(-1e4, 1e4))}); break;
        case 2: lanes.add({rng.log_uniform(14, 127)}); break;
        default: {
            const float x = static_cast<float>(rng.integer(1, 20000) * std::numbers::pi / 2);
            lanes.add({rng.chance(0.5) ? x : std::nextafter(x, rng.chance(0.5) ? inf_f : 0.0f)});
        }
        }
    }
    return lanes;
}

void check_trig(Op op, const Config& c, bool fast, uint64_t seed) {
    const Checked r = check_program(elementwise_program(op), c, trig_lanes(seed), trig_bound(fast));
    for (float f : r.got[0])
        if (!std::isnan(f)) {
            ASSERT_LE(std::fabs(f), 1.0f) << ir::op_name(op) << " out of [-1, 1]";
        }
}

TEST_P(JitMath, Sin) { check_trig(Op::Sin, config(), fast(), 36); }
TEST_P(JitMath, Cos) { check_trig(Op::Cos, config(), fast(), 37); }

// tan: <= 1 ULP for any |x| accurate; fast max(4 ULP, 2^-48 |x| (1 + tan^2 x) absolute) for
// |x| < 2^22 (beyond, the fast reduction ends: ops_fast_test.cpp checks what it gives there).
BoundFn tan_bound(bool fast) {
    return [=](const float* a, int, double ref) {
        if (!fast) return within_ulps(1);
        if (!std::isfinite(a[0])) return exact();
        const double x = std::fabs(a[0]);
        if (x >= 0x1p22) return unchecked();
        return Allowed{Allowed::Bounded, 4, 0x1p-48 * x * (1 + ref * ref)};
    };
}

// sin's and cos's lanes (whole ranges, huge arguments, floats next to multiples of pi/2), and the
// floats nearest the poles (k + 1/2) pi for k up to 2^21 and up to 3 floats either side, where
// the result is largest (|tan| up to 2.3e7 next to pi/2) and the reduction must be exact to keep
// it within 1 ULP.
Lanes tan_lanes(uint64_t seed) {
    Lanes lanes = trig_lanes(seed);
    Random rng(seed + 1);
    for (int i = 0; i < random_lanes; ++i) {
        const double k = std::floor(std::ldexp(rng.uniform(0, 1), rng.integer(0, 21)));
        float x = static_cast<float>((k + 0.5) * std::numbers::pi);
        for (int step = rng.integer(0, 3); step > 0; --step) x = std::nextafter(x, rng.chance(0.5) ? inf_f : 0.0f);
        lanes.add({rng.chance(0.5) ? x : -x});
    }
    return lanes;
}

TEST_P(JitMath, Tan) {
    const Checked r = check_program(elementwise_program(Op::Tan), config(), tan_lanes(38), tan_bound(fast()));
    // A float is never a pole: every finite argument's tangent is finite (the fast tier's below 2^22).
    const Lanes lanes = tan_lanes(38);
    for (size_t i = 0; i < lanes.size(); ++i) {
        const float x = lanes.word(0)[i];
        if (std::isfinite(x) && (!fast() || std::fabs(x) < 0x1p22f)) {
            ASSERT_TRUE(std::isfinite(r.got[0][i])) << "tan(" << describe(x) << ") = " << describe(r.got[0][i]);
        }
    }
}

}  // namespace
}  // namespace smash::test
