// The fast tier's own math (jit/fast_math.cpp: exp, exp2, log, log2, pow, sin, cos, rsqrt, normalize)
// against the interpreter: docs/precision.md's fast bound on >= 10,000 random operands plus the edges of
// each range reduction, the tighter accuracy fast_math.cpp documents (a regression guard), the results
// the reductions make exact, C99's pow special values in both tiers, and bit-for-bit agreement of
// the AVX-512 (width 16) and generic (widths 4, 8) paths.
#include <numbers>

#include "op_harness.hpp"

namespace smash::test {
namespace {

using ir::Op;

constexpr int random_lanes = 10007;

std::vector<Config> fast_configs() {
    std::vector<Config> configs;
    for (int w : {4, 8, 16}) configs.push_back({ir::Tier::Fast, w});
    return configs;
}

class JitFast : public JitTest {
protected:
    // The documented figures hold where the fast tier inlines its own polynomials, which needs FMA;
    // every host that runs width 8 has it (without, the fast tier calls SLEEF's 3.5-ULP functions).
    static bool own_polynomials() { return jit::width_supported(8); }
};
INSTANTIATE_TEST_SUITE_P(Fast, JitFast, testing::ValuesIn(fast_configs()), config_name);

BoundFn ulps(double n) {
    return [=](const float*, int, double) { return within_ulps(n); };
}

// Lanes whose op result must be bit-exact: checked with `exact()`.
void check_exact(Op op, const Config& c, const std::vector<std::vector<float>>& rows) {
    Lanes lanes(ir::op_arity(op));
    for (const auto& r : rows) lanes.add(r);
    check_program(elementwise_program(op), c, lanes, [](const float*, int, double) { return exact(); });
}

// ---- exp, exp2 ----

// docs/precision.md: <= 3 + 2|x| ULP.
BoundFn exp_fast_bound() {
    return [](const float* a, int, double) { return within_ulps(3 + 2 * std::fabs(a[0])); };
}

// `scale` maps exp2's domain onto the op's (1 for exp2, ln 2 for exp): the whole range from total
// underflow through denormal results to overflow, around 0, and the clamp edges.
Lanes exp_lanes(double scale, uint64_t seed) {
    Random rng(seed);
    Lanes lanes = grid(edge_values(), 1);
    for (int i = 0; i < random_lanes; ++i) {
        double x = 0;
        switch (i % 6) {
        case 0: x = rng.uniform(-152, 130); break;
        case 1: x = rng.uniform(-1, 1); break;
        case 2: x = rng.uniform(-152, -125); break;                                       // denormal results
        case 3: x = rng.uniform(126, 129.5); break;                                       // near overflow
        case 4: x = rng.chance(0.5) ? rng.bits_in(0, 130) : -rng.bits_in(0, 152); break;  // random bit patterns
        default: x = rng.log_uniform(-149, -1);
        }
        lanes.add({static_cast<float>(x * scale)});
    }
    // exp's overflow and underflow thresholds, exp2's, and the clamps of both.
    for (float x : {88.7228241f,  88.7228394f, 88.72284f, 88.7229f,    89.0f,   89.1f,       -87.3365479f, -103.278931f,
                    -103.972084f, -104.0f,     -104.1f,   127.999992f, 128.0f,  128.000015f, 129.0f,       129.5f,
                    -149.0f,      -150.0f,     -150.5f,   -151.0f,     -151.5f, -160.0f})
        lanes.add({x});
    return lanes;
}

TEST_P(JitFast, Exp2) {
    const Lanes lanes = exp_lanes(1, 71);
    check_program(elementwise_program(Op::Exp2), config(), lanes, exp_fast_bound());
    // fast_math.cpp: < 1 ULP (of the denormal spacing for results below 2^-126).
    if (own_polynomials()) check_program(elementwise_program(Op::Exp2), config(), lanes, ulps(1));
    // 2^k is exact, from the smallest denormal to overflow.
    std::vector<std::vector<float>> rows;
    for (int k = -160; k <= 140; ++k) rows.push_back({static_cast<float>(k)});
    check_exact(Op::Exp2, config(), rows);
}

TEST_P(JitFast, Exp) {
    const Lanes lanes = exp_lanes(std::numbers::ln2, 72);
    check_program(elementwise_program(Op::Exp), config(), lanes, exp_fast_bound());
    if (own_polynomials()) check_program(elementwise_program(Op::Exp), config(), lanes, ulps(1));
    check_exact(Op::Exp, config(),
                {{0.0f}, {-0.0f}, {inf_f}, {-inf_f}, {nan_f}, {89.0f}, {1e30f}, {-1e30f}, {-110.0f}});
}

// ---- log, log2 ----

// docs/precision.md: < 2^-21 absolute on [0.5, 2], <= 3 ULP outside.
BoundFn log_fast_bound() {
    return
        [](const float* a, int, double) { return a[0] >= 0.5f && a[0] <= 2.0f ? within_abs(0x1p-21) : within_ulps(3); };
}

// Every binade (denormals included) at the mantissas where the reduction switches between m and m/2
// (around sqrt 2) and at its ends, random positive floats of any exponent, values next to 1, and
// negatives, zeros, infinities and NaN.
Lanes log_lanes(uint64_t seed) {
    Random rng(seed);
    Lanes lanes = grid(edge_values(), 1);
    const float root2 = 0x1.6a09e6p+0f;
    for (int k = -149; k <= 127; ++k)
        for (float m : {1.0f, 0x1.000002p+0f, std::nextafter(root2, 0.0f), root2, std::nextafter(root2, 2.0f), 1.5f,
                        0x1.fffffep+0f}) {
            const float x = std::ldexp(m, k);
            if (x > 0 && std::isfinite(x)) lanes.add({x});
        }
    for (int i = 0; i < random_lanes; ++i) {
        switch (i % 5) {
        case 0: lanes.add({std::fabs(rng.any_finite())}); break;
        case 1: lanes.add({rng.log_uniform(-149, 127, true)}); break;
        case 2: lanes.add({static_cast<float>(1 + std::ldexp(rng.uniform(-1, 1), -rng.integer(1, 24)))}); break;
        case 3: lanes.add({static_cast<float>(rng.uniform(0.5, 2))}); break;
        default: lanes.add({rng.any_bits()});
        }
    }
    return lanes;
}

void check_log(Op op, const Config& c, bool documented, uint64_t seed) {
    const Lanes lanes = log_lanes(seed);
    check_program(elementwise_program(op), c, lanes, log_fast_bound());
    // fast_math.cpp: log 1.06 ULP outside [0.5, 2] and 2^-24.4 absolute inside; log2 0.95 ULP and 2^-23.5.
    if (documented)
        check_program(elementwise_program(op), c, lanes, [](const float* a, int, double) {
            return a[0] >= 0.5f && a[0] <= 2.0f ? within_abs(0x1p-23) : within_ulps(1.1);
        });
}

TEST_P(JitFast, Log) {
    check_log(Op::Log, config(), own_polynomials(), 73);
    check_exact(Op::Log, config(), {{1.0f}, {0.0f}, {-0.0f}, {inf_f}, {-inf_f}, {nan_f}, {-1.0f}, {-1e-40f}});
}

TEST_P(JitFast, Log2) {
    check_log(Op::Log2, config(), own_polynomials(), 74);
    // log2(2^k) = k, denormal powers of two included.
    std::vector<std::vector<float>> rows;
    for (int k = -149; k <= 127; ++k) rows.push_back({std::ldexp(1.0f, k)});
    rows.push_back({0.0f});
    rows.push_back({-2.0f});
    check_exact(Op::Log2, config(), rows);
}

// ---- pow ----

// docs/precision.md: "as exp2(y log2 x)" with the fast log2 and exp2 (the model of ops_math_test.cpp).
// fast_math.cpp's measured figure is tighter: <= 1.85 (1 + |t|) ULP with t = y log2|x|.
BoundFn pow_fast_bound(bool documented) {
    return [=](const float* a, int, double) {
        const double x = std::fabs(a[0]), y = a[1];
        if (!std::isfinite(x) || x == 0 || !std::isfinite(y)) return within_ulps(1);
        const double l = std::log2(x), t = y * l;
        if (documented) return within_ulps(2 * (1 + std::fabs(t)));
        const double log_error = x >= 0.5 && x <= 2 ? 0x1p-21 : 3 * ulp_of(static_cast<float>(l));
        const double dt = std::fabs(y) * log_error + std::fabs(t) * unit_roundoff;
        return within_ulps(3 + 2 * std::fabs(t) + std::expm1(std::numbers::ln2 * dt) * 0x1p24);
    };
}

// Positive bases of any exponent with exponents that keep the result between total underflow and
// overflow, bases next to 1 with large exponents, and negative bases with integer exponents.
Lanes pow_lanes(uint64_t seed) {
    Random rng(seed);
    Lanes lanes(2);
    for (int i = 0; i < 2 * random_lanes;) {
        float x = std::fabs(rng.any_finite()), y = 0;
        const double log2x = std::max(std::fabs(std::log2(static_cast<double>(x))), 1e-3);
        switch (i % 4) {
        case 0: y = static_cast<float>(rng.uniform(-1, 1) * 150 / log2x); break;
        case 1: y = static_cast<float>(rng.uniform(-4, 4)); break;
        case 2:
            x = static_cast<float>(1 + std::ldexp(rng.uniform(-1, 1), -rng.integer(2, 23)));
            y = static_cast<float>(rng.uniform(-1, 1) * 1e6);
            break;
        default: x = -static_cast<float>(rng.uniform(0.01, 100)); y = static_cast<float>(rng.integer(-30, 30));
        }
        const double t = y * std::log2(std::fabs(static_cast<double>(x)));
        if (x == 0 || !(t > -149 && t < 127.99)) continue;
        lanes.add({x, y});
        ++i;
    }
    return lanes;
}

TEST_P(JitFast, Pow) {
    const Lanes lanes = pow_lanes(75);
    check_program(elementwise_program(Op::Pow), config(), lanes, pow_fast_bound(false));
    if (own_polynomials()) check_program(elementwise_program(Op::Pow), config(), lanes, pow_fast_bound(true));
}

// C99's special values of pow (F.9.4.4) and docs/precision.md's stress case 3, in both tiers: every pair
// of special bases and exponents against the interpreter (C's pow), bit-exact wherever the result is
// 0, +-inf, NaN or +-1, or a power of two from a base +-2 or +-0.5 and an integer exponent; within
// the tier's bound elsewhere. Odd integers at 2^24 - 1 and even ones at 2^24 and 1e30 check the
// parity test; denormal bases check the logarithm's denormal path.
class JitPowSpecial : public JitTest {};
SMASH_JIT_CONFIGS(JitPowSpecial);

TEST_P(JitPowSpecial, C99Table) {
    const std::vector<float> xs = {0.0f,  -0.0f, 1e-40f, -1e-40f, 0.5f,   -0.5f, 1.0f,   -1.0f, 2.0f,
                                   -2.0f, 3.0f,  -3.0f,  1e30f,   -1e30f, inf_f, -inf_f, nan_f, -nan_f};
    const std::vector<float> ys = {0.0f,        -0.0f, 1.0f,   -1.0f, 2.0f,   -2.0f,       3.0f,
                                   -3.0f,       0.5f,  -0.5f,  2.5f,  -2.5f,  16777215.0f, -16777215.0f,
                                   16777216.0f, 1e30f, -1e30f, inf_f, -inf_f, nan_f};
    Lanes lanes(2);
    for (float x : xs)
        for (float y : ys) lanes.add({x, y});
    const bool fast = this->fast();
    const BoundFn tier_bound = pow_fast_bound(false);
    check_program(elementwise_program(Op::Pow), config(), lanes, [=](const float* a, int c, double ref) {
        const float r = static_cast<float>(ref);
        const float ax = std::fabs(a[0]);
        const bool power_of_two = (ax == 2.0f || ax == 0.5f) && std::floor(a[1]) == a[1];
        if (std::isnan(r) || r == 0 || std::isinf(r) || std::fabs(r) == 1 || power_of_two) return exact();
        return fast ? tier_bound(a, c, ref) : within_ulps(1);
    });
    // docs/precision.md stress case 3, spelled out.
    check_exact(Op::Pow, config(), {{0, 0}, {0, -1}, {-2, 3}, {-2, 0.5f}, {1, inf_f}, {nan_f, 0}});
}

// ---- sin, cos ----

// docs/precision.md: <= 2^-11 absolute on [-pi, pi], <= |x| 2^-12 outside; |result| <= 1.
BoundFn trig_fast_bound() {
    return [](const float* a, int, double) {
        const double x = std::fabs(a[0]);
        return within_abs(x <= std::numbers::pi ? 0x1p-11 : x * 0x1p-12);
    };
}

// [-pi, pi], [-1e4, 1e4], floats next to multiples of pi/2 up to 2^22 (where the reduction must
// cancel exactly), arguments past 2^22 (the reduction's limit) and huge ones, and random bit
// patterns below 2^22 (most of them tiny: sin x = x there).
Lanes trig_lanes(uint64_t seed) {
    Random rng(seed);
    Lanes lanes = grid(edge_values(), 1);
    for (int i = 0; i < random_lanes; ++i) {
        switch (i % 6) {
        case 5: lanes.add({rng.bits_in(0, 0x1p22f, false)}); break;
        case 0: lanes.add({static_cast<float>(rng.uniform(-std::numbers::pi, std::numbers::pi))}); break;
        case 1: lanes.add({static_cast<float>(rng.uniform(-1e4, 1e4))}); break;
        case 2: {
            const double half_pi = std::numbers::pi / 2;
            const double x = std::ldexp(rng.uniform(0, 1), rng.integer(2, 22)) * half_pi;
            const float k = static_cast<float>(std::nearbyint(x / half_pi) * half_pi);
            lanes.add({rng.chance(0.5) ? k : std::nextafter(k, rng.chance(0.5) ? inf_f : 0.0f)});
            break;
        }
        case 3: lanes.add({rng.log_uniform(21, 24)}); break;
        default: lanes.add({rng.log_uniform(24, 127)});
        }
    }
    return lanes;
}

void check_trig(Op op, const Config& c, bool documented, uint64_t seed) {
    const Lanes lanes = trig_lanes(seed);
    const Checked r = check_program(elementwise_program(op), c, lanes, trig_fast_bound());
    for (float f : r.got[0])
        if (!std::isnan(f)) {
            ASSERT_LE(std::fabs(f), 1.0f) << ir::op_name(op) << " out of [-1, 1]";
        }
    // fast_math.cpp: 2^-23.8 absolute on [-pi, pi], 2^-25.7 |x| up to 2^22.
    if (documented)
        check_program(elementwise_program(op), c, lanes, [](const float* a, int, double) {
            const double x = std::fabs(a[0]);
            return x <= std::numbers::pi ? within_abs(0x1p-23) : x < 0x1p22 ? within_abs(x * 0x1p-25) : unchecked();
        });
}

// fast_math.cpp (and op.hpp): from |x| = 2^22 on, where the bound |x| 2^-12 exceeds 1000, the reduction
// gives up and the result is one of 0, +-1.
void check_huge_trig(Op op, const Config& c, uint64_t seed) {
    Random rng(seed);
    Lanes lanes(1);
    for (float x : {0x1p22f, -0x1p22f, 0x1.000002p22f, 16777216.0f, 1e30f, max_f, -max_f}) lanes.add({x});
    for (int i = 0; i < random_lanes; ++i) lanes.add({rng.bits_in(0x1p22f, max_f, false)});
    const std::vector<std::vector<float>> out = run_program(elementwise_program(op), c, lanes);
    for (float f : out[0])
        ASSERT_TRUE(f == 0 || f == 1 || f == -1) << ir::op_name(op) << " of |x| >= 2^22: " << describe(f);
}

TEST_P(JitFast, Sin) {
    check_trig(Op::Sin, config(), own_polynomials(), 76);
    check_exact(Op::Sin, config(), {{0.0f}, {-0.0f}, {inf_f}, {-inf_f}, {nan_f}});
    if (own_polynomials()) check_huge_trig(Op::Sin, config(), 78);
}

TEST_P(JitFast, Cos) {
    check_trig(Op::Cos, config(), own_polynomials(), 77);
    check_exact(Op::Cos, config(), {{0.0f}, {-0.0f}, {inf_f}, {-inf_f}, {nan_f}});
    if (own_polynomials()) check_huge_trig(Op::Cos, config(), 79);
}

// ---- tan ----

// fast_math.cpp: s/c or -c/s from sin's and cos's reduction and polynomials. The documented bound
// (ops_math_test.cpp) is max(4 ULP, 2^-48 |x| (1 + tan^2 x)); measured here, the polynomials and
// the division give at most 3.47 ULP and the reduction 2^-49 |x| (1 + tan^2 x).
TEST_P(JitFast, Tan) {
    check_exact(Op::Tan, config(), {{0.0f}, {-0.0f}, {inf_f}, {-inf_f}, {nan_f}});
    if (!own_polynomials()) return;  // SLEEF's 3.5-ULP tan
    Lanes lanes = trig_lanes(90);
    Random rng(91);
    for (int i = 0; i < random_lanes; ++i) {  // next to the poles (k + 1/2) pi below 2^22
        float x = static_cast<float>((std::floor(std::ldexp(rng.uniform(0, 1), rng.integer(0, 21))) + 0.5) *
                                     std::numbers::pi);
        for (int step = rng.integer(0, 3); step > 0; --step) x = std::nextafter(x, rng.chance(0.5) ? inf_f : 0.0f);
        lanes.add({x});
    }
    check_program(elementwise_program(Op::Tan), config(), lanes, [](const float* a, int, double ref) {
        const double x = std::fabs(a[0]);
        if (!(x < 0x1p22)) return unchecked();
        return Allowed{Allowed::Bounded, 3.6, 0x1p-49 * x * (1 + ref * ref)};
    });
    // Past 2^22 the reduction ends, as for sin and cos: +-0 or +-inf, no significant bits.
    Lanes huge(1);
    for (float x : {0x1p22f, -0x1p22f, 0x1.000002p22f, 16777216.0f, 1e30f, max_f, -max_f}) huge.add({x});
    for (int i = 0; i < random_lanes; ++i) huge.add({rng.bits_in(0x1p22f, max_f, false)});
    const std::vector<std::vector<float>> out = run_program(elementwise_program(Op::Tan), config(), huge);
    for (float f : out[0]) ASSERT_TRUE(f == 0 || std::isinf(f)) << "tan of |x| >= 2^22: " << describe(f);
}

// ---- rsqrt, normalize (rsqrt14 and a Newton step at width 16) ----

TEST_P(JitFast, Rsqrt) {
    Random rng(78);
    Lanes lanes = grid(edge_values(), 1);
    for (int i = 0; i < random_lanes; ++i)
        lanes.add({i % 2 ? rng.log_uniform(-149, 127, true) : std::fabs(rng.any_finite())});
    check_program(elementwise_program(Op::Rsqrt), config(), lanes, ulps(2));
    // fast_math.cpp: < 1.1 ULP at width 16 (rsqrt14 and a Newton step), < 1.5 ULP at widths 4 and 8
    // (a float sqrt and divide, two roundings).
    check_program(elementwise_program(Op::Rsqrt), config(), lanes, ulps(config().width == 16 ? 1.1 : 1.5));
    // The Newton step's guard: +-0, inf, denormals, negatives.
    check_exact(Op::Rsqrt, config(), {{0.0f}, {-0.0f}, {inf_f}, {-inf_f}, {nan_f}, {-1.0f}});
}

TEST_P(JitFast, Normalize) {
    for (int n : {2, 3, 4}) {
        SCOPED_TRACE("normalize of width " + std::to_string(n));
        Random rng(80 + n);
        Lanes lanes(n);
        const std::vector<float> edges = {0.0f, -0.0f, inf_f, -inf_f, nan_f, 1e-40f, 0x1p-149f, 1e30f, max_f, -1.0f};
        for (int i = 0; i < random_lanes; ++i) {
            std::vector<float> v(n);
            const int e = rng.integer(-149, 127);
            for (float& x : v) {
                if (i % 3 == 0) x = rng.log_uniform(-149, 127);
                else if (i % 3 == 1) x = rng.log_uniform(std::max(e - 4, -149), std::min(e + 4, 127));
                else x = rng.chance(0.5) ? rng.pick(edges) : rng.log_uniform(-20, 20);
            }
            lanes.add(v);
        }
        ir::Program p = make_program("normalize" + std::to_string(n), {n}, {n});
        ir::Builder b(p);
        b.output(0, b.unary(Op::Normalize, b.input(0)));
        check_program(p, config(), lanes, ulps(4));
        // fast_math.cpp: n/2 ULP from the sum, the 1/sqrt's (1.5 ULP from a float sqrt and divide at widths
        // 4 and 8, 1.09 from the Newton step with an exact residual at width 16) and 0.5 for the
        // product: n/2 + 2 ULP, n/2 + 1.6 at width 16.
        check_program(p, config(), lanes, ulps(n / 2.0 + (config().width == 16 ? 1.6 : 2)));
    }
}

// ---- Both lowerings of the fast tier ----

// Width 16 uses getexp/getmant/scalef, widths 4 and 8 integer arithmetic on the bits; fast_math.cpp says
// they agree bit for bit (NaN payloads aside) on exp, exp2, log, log2 and pow.
TEST(JitFastPaths, Avx512AgreesWithGeneric) {
    if (!jit::width_supported(16)) GTEST_SKIP() << "no AVX-512 on " << jit::host_cpu();
    Random rng(90);
    for (Op op : {Op::Exp, Op::Exp2, Op::Log, Op::Log2, Op::Pow}) {
        SCOPED_TRACE(std::string(ir::op_name(op)));
        const int arity = ir::op_arity(op);
        Lanes lanes = grid(edge_values(), arity);
        for (int i = 0; i < random_lanes; ++i) {
            std::vector<float> lane(arity);
            for (float& x : lane) x = i % 2 ? rng.any_bits() : static_cast<float>(rng.uniform(-160, 160));
            lanes.add(lane);
        }
        const std::vector<float> wide = run_program(elementwise_program(op), {ir::Tier::Fast, 16}, lanes)[0];
        const std::vector<float> narrow = run_program(elementwise_program(op), {ir::Tier::Fast, 8}, lanes)[0];
        size_t differ = 0;
        for (size_t i = 0; i < lanes.size(); ++i) {
            if (std::isnan(wide[i]) && std::isnan(narrow[i])) continue;
            if (bits(wide[i]) == bits(narrow[i])) continue;
            if (++differ <= 5)
                ADD_FAILURE() << "lane " << i << ": operand " << describe(lanes.word(0)[i]) << " w16 "
                              << describe(wide[i]) << " w8 " << describe(narrow[i]);
        }
        EXPECT_EQ(differ, 0u);
    }
}

}  // namespace
}  // namespace smash::test
