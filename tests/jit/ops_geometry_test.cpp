// JIT geometry ops (dot, cross, length, normalize) against the interpreter, at every width and
// tier, for every operand width they take.
#include "op_harness.hpp"

namespace smash::test {
namespace {

using ir::Op;

class JitGeometry : public JitTest {};
SMASH_JIT_CONFIGS(JitGeometry);

constexpr int random_lanes = 10007;

// gamma_n = n u / (1 - n u): the classic bound on the relative error of an n-term float sum.
double gamma(int n) { return n * unit_roundoff / (1 - n * unit_roundoff); }

// Edge components for vectors whose products stay in float range (dot and cross): an
// intermediate overflow that a later term would cancel is a float limitation, not op error.
const std::vector<float> product_edges = {0.0f,   -0.0f, inf_f, -inf_f, nan_f, 1e-40f, -1e-40f, 0x1p-149f,
                                          1e-30f, 1.0f,  -1.0f, 0.5f,   3.0f,  -2.5f,  1e6f};
// Edge components for length and normalize, which must neither overflow nor underflow.
const std::vector<float> norm_edges = {0.0f,   -0.0f, inf_f,  -inf_f, nan_f,  1e-40f, -1e-40f, 0x1p-149f, 0x1p-126f,
                                       1e-30f, 1e30f, -1e30f, max_f,  -max_f, 1.0f,   -1.0f,   0.5f,      3.0f};

// Vector pairs a (words 0..n-1), b (words n..2n-1): components over 2^[-60, 60] (products in the
// normal range), components of one binade, nearly orthogonal pairs (the last component of b cancels
// the sum, the case the gamma_n * sum |a_i b_i| bound is about), and edge components.
Lanes pair_lanes(int n, uint64_t seed) {
    Random rng(seed);
    Lanes lanes(2 * n);
    for (int i = 0; i < random_lanes; ++i) {
        std::vector<float> v(2 * n);
        switch (i % 4) {
        case 0:
            for (float& x : v) x = rng.log_uniform(-60, 60);
            break;
        case 1: {
            const int e = rng.integer(-40, 40);
            for (float& x : v) x = rng.log_uniform(e - 3, e + 3);
            break;
        }
        case 2: {
            for (float& x : v) x = rng.log_uniform(-20, 20);
            double partial = 0;
            for (int k = 0; k < n - 1; ++k) partial += static_cast<double>(v[k]) * v[n + k];
            v[2 * n - 1] = static_cast<float>(-partial / v[n - 1] * (1 + rng.uniform(-1e-6, 1e-6)));
            break;
        }
        default:
            for (float& x : v) x = rng.chance(0.7) ? rng.pick(product_edges) : rng.log_uniform(-20, 20);
        }
        lanes.add(v);
    }
    return lanes;
}

// Single vectors of n components: one binade (every component matters), independent binades over
// the whole float range (denormals included, so |x|^2 under- and overflows), one non-zero
// component, and edge components.
Lanes vector_lanes(int n, uint64_t seed) {
    Random rng(seed);
    Lanes lanes(n);
    for (int i = 0; i < random_lanes; ++i) {
        std::vector<float> v(n);
        switch (i % 4) {
        case 0: {
            const int e = rng.integer(-149, 127);
            for (float& x : v) x = rng.log_uniform(std::max(e - 4, -149), std::min(e + 4, 127));
            break;
        }
        case 1:
            for (float& x : v) x = rng.log_uniform(-149, 127);
            break;
        case 2: v[rng.integer(0, n - 1)] = rng.log_uniform(-149, 127); break;
        default:
            for (float& x : v) x = rng.chance(0.6) ? rng.pick(norm_edges) : rng.log_uniform(-149, 127);
        }
        lanes.add(v);
    }
    return lanes;
}

ir::Program geometry_program(Op op, int n) {
    const bool pair = op == Op::Dot || op == Op::Cross;
    const int out_width = op == Op::Normalize || op == Op::Cross ? n : 1;
    ir::Program p = make_program(std::string(ir::op_name(op)) + std::to_string(n),
                                 pair ? std::vector<int>{n, n} : std::vector<int>{n}, {out_width});
    ir::Builder b(p);
    b.output(0, pair ? b.binary(op, b.input(0), b.input(1)) : b.unary(op, b.input(0)));
    return p;
}

// dot: |err| <= gamma_n * sum |a_i b_i| accurate, twice that fast, plus 2^-150 per product where
// products are subnormal (where float rounding is absolute, not relative).
TEST_P(JitGeometry, Dot) {
    for (int n : {2, 3, 4}) {
        SCOPED_TRACE("dot of width " + std::to_string(n));
        const double factor = fast() ? 2 : 1;
        check_program(geometry_program(Op::Dot, n), config(), pair_lanes(n, 40 + n), [=](const float* x, int, double) {
            double sum = 0;
            for (int k = 0; k < n; ++k) sum += std::fabs(static_cast<double>(x[k]) * x[n + k]);
            return within_abs(factor * (gamma(n) * sum * (1 + 0x1p-40) + n * half_denormal));
        });
    }
}

// cross: each component a_i b_j - a_j b_i is a two-term dot with one sign flipped, so the dot
// model with n = 2 applies: gamma_2 (|a_i b_j| + |a_j b_i|) accurate, twice that fast.
TEST_P(JitGeometry, Cross) {
    Lanes lanes = pair_lanes(3, 44);
    Random rng(45);
    for (int i = 0; i < 2000; ++i) {  // nearly parallel pairs: every component cancels
        std::vector<float> v(6);
        const double k = rng.uniform(-4, 4);
        for (int c = 0; c < 3; ++c) {
            v[c] = rng.log_uniform(-30, 30);
            v[3 + c] = static_cast<float>(v[c] * k * (1 + rng.uniform(-1e-5, 1e-5)));
        }
        lanes.add(v);
    }
    const double factor = fast() ? 2 : 1;
    check_program(geometry_program(Op::Cross, 3), config(), lanes, [=](const float* x, int c, double) {
        const int i = (c + 1) % 3, j = (c + 2) % 3;
        const double sum =
            std::fabs(static_cast<double>(x[i]) * x[3 + j]) + std::fabs(static_cast<double>(x[j]) * x[3 + i]);
        return within_abs(factor * (gamma(2) * sum * (1 + 0x1p-40) + 2 * half_denormal));
    });
}

// length: error model of sqrt(dot(x, x)) without overflow or underflow (op.hpp). The sum of squares
// has relative error <= gamma_n (2 gamma_n fast); the square root halves it (< n/2 ULP, n ULP fast)
// and adds its own rounding (0.5 ULP accurate, the fast sqrt's 3 ULP); a subnormal result of a
// pre-scaled computation is rounded once more (0.5 ULP).
TEST_P(JitGeometry, Length) {
    for (int n : {2, 3, 4}) {
        SCOPED_TRACE("length of width " + std::to_string(n));
        const double sum_ulps = (fast() ? 2 : 1) * n / 2.0 / (1 - n * unit_roundoff);
        const double sqrt_ulps = fast() ? 3 : 0.5;
        check_program(geometry_program(Op::Length, n), config(), vector_lanes(n, 50 + n),
                      [=](const float*, int, double ref) {
                          return within_ulps(sqrt_ulps + sum_ulps + (std::fabs(ref) < 0x1p-126 ? 0.5 : 0));
                      });
    }
}

// normalize: <= 2.5 ULP per component accurate, <= 4 fast, also when |x|^2 under- or overflows;
// the zero vector gives the zero vector. The accurate tier's figure (geometry.cpp,
// docs/precision.md) is tighter: < 2 ULP (|x|^2 in double rounded to float, a float square root
// and divide), and 0.5 ULP plus the double's error where the rounded |x|^2 is no normal float.
TEST_P(JitGeometry, Normalize) {
    for (int n : {2, 3, 4}) {
        SCOPED_TRACE("normalize of width " + std::to_string(n));
        const Allowed bound = within_ulps(fast() ? 4 : 2.5);
        const Lanes lanes = vector_lanes(n, 60 + n);
        check_program(geometry_program(Op::Normalize, n), config(), lanes,
                      [=](const float*, int, double) { return bound; });
        if (!fast()) {
            const Allowed documented = within_ulps(2 + 0x1p-20);
            check_program(geometry_program(Op::Normalize, n), config(), lanes,
                          [=](const float*, int, double) { return documented; });
        }
    }
}

// Vectors for the accurate normalize's sweep, each kind a sixth: components of mixed magnitudes over
// the whole float range (denormals included); one dominant component with the others 2^-1 to 2^-40
// of it (results just below 1 and tiny ones: the binade edges the bound's last step is about);
// |x|^2 within 2^+-6 of the float normal range's ends (2^-126 and 2^128: the switch between the
// float and the double computation, within one step of lanes); |x|^2 far beyond them (under- and
// overflowing); uniform components in [-1, 1]; and edge components.
Lanes normalize_sweep_lanes(int n, uint64_t seed) {
    Random rng(seed);
    Lanes lanes(n);
    for (int i = 0; i < 6 * random_lanes; ++i) {
        std::vector<float> v(n);
        switch (i % 6) {
        case 0:
            for (float& x : v) x = rng.log_uniform(-149, 127);
            break;
        case 1: {
            const int e = rng.integer(-100, 100);
            const int k = rng.integer(0, n - 1);
            for (int c = 0; c < n; ++c) v[c] = c == k ? rng.log_uniform(e, e) : rng.log_uniform(e - 40, e - 1);
            break;
        }
        case 2: {
            const int e = (rng.chance(0.5) ? -126 : 128) + rng.integer(-6, 6);
            for (float& x : v) x = rng.log_uniform(e / 2 - 2, e / 2);
            break;
        }
        case 3: {
            const int e = rng.chance(0.5) ? rng.integer(-149, -70) : rng.integer(70, 127);
            for (float& x : v) x = rng.log_uniform(e - 10, e);
            break;
        }
        case 4:
            for (float& x : v) x = static_cast<float>(rng.uniform(-1, 1));
            break;
        default:
            for (float& x : v) x = rng.chance(0.6) ? rng.pick(norm_edges) : rng.log_uniform(-149, 127);
        }
        lanes.add(v);
    }
    return lanes;
}

// The accurate normalize against a long-double x / |x| (the zero vector to itself, NaN where a
// component is infinite or NaN, 0 in the other components of a vector with an infinite one): the
// worst error over the sweep, in ULP of the rounded exact component, within the derived < 2 ULP.
// At every width of the accurate tier (the fast tier's bound is JitFast.Normalize's).
class JitGeometryAccurate : public JitTest {};
std::vector<Config> accurate_configs() {
    std::vector<Config> configs;
    for (const Config& c : all_configs())
        if (c.tier == ir::Tier::Accurate) configs.push_back(c);
    return configs;
}
INSTANTIATE_TEST_SUITE_P(Configs, JitGeometryAccurate, testing::ValuesIn(accurate_configs()), config_name);

TEST_P(JitGeometryAccurate, NormalizeSweepAgainstLongDouble) {
    for (int n : {2, 3, 4}) {
        SCOPED_TRACE("normalize of width " + std::to_string(n));
        const Lanes lanes = normalize_sweep_lanes(n, 70 + n);
        ir::Program p = make_program("normalize" + std::to_string(n), {n}, {n});
        ir::Builder b(p);
        b.output(0, b.unary(Op::Normalize, b.input(0)));
        const std::vector<std::vector<float>> got = run_program(p, config(), lanes);
        double worst = 0;
        size_t checked = 0;
        for (size_t i = 0; i < lanes.size(); ++i) {
            long double sum = 0;
            bool inf = false, nan = false;
            for (int c = 0; c < n; ++c) {
                const long double x = lanes.word(c)[i];
                inf = inf || std::isinf(x);
                nan = nan || std::isnan(x);
                sum += x * x;
            }
            for (int c = 0; c < n; ++c) {
                const float x = lanes.word(c)[i], y = got[c][i];
                std::string what = "normalize of lane " + std::to_string(i) + " component " + std::to_string(c);
                if (nan || (inf && std::isinf(x))) {
                    EXPECT_TRUE(std::isnan(y)) << what << " = " << y << ", want NaN";
                    continue;
                }
                if (inf || sum == 0) {
                    EXPECT_EQ(y, 0.0f) << what << " = " << y << ", want 0";
                    continue;
                }
                const long double exact = x / std::sqrt(sum);
                const double error = ulp_error(y, static_cast<double>(exact));
                worst = std::max(worst, error);
                ++checked;
                EXPECT_LE(error, 2 + 0x1p-20)
                    << what << ": (" << describe(lanes.word(0)[i]) << ", " << describe(lanes.word(1)[i])
                    << ", ...) gives " << describe(y) << ", exact " << static_cast<double>(exact);
            }
        }
        std::printf("[ precision] normalize%d sweep       max %10.4g ulp against long double, %zu components\n", n,
                    worst, checked);
        EXPECT_GT(checked, lanes.size() * n / 2);
    }
}

// dot(normalize(a), normalize(b)), the cosine of lighting (N.H): the accurate tier lowers it as
// a.b / sqrt(|a|^2 |b|^2) in double (one square root and division, not two each): within 1 ULP of
// the cosine plus the double sum's error under cancellation, for vectors of any magnitude (huge,
// tiny, denormal); the fast tier within its normalizes' and dot's bounds. Zero vectors give 0,
// NaN and infinite components NaN, as the composition does.
TEST_P(JitGeometry, CosineOfTwoNormalizes) {
    for (int n : {2, 3, 4}) {
        SCOPED_TRACE("cosine of width " + std::to_string(n));
        ir::Program p = make_program("cosine" + std::to_string(n), {n, n}, {1});
        ir::Builder b(p);
        b.output(0, b.binary(Op::Dot, b.unary(Op::Normalize, b.input(0)), b.unary(Op::Normalize, b.input(1))));
        Random rng(70 + n);
        Lanes lanes(2 * n);
        for (int i = 0; i < random_lanes; ++i) {
            std::vector<float> v(2 * n);
            for (int k = 0; k < 2 * n; ++k) {
                const int e = k < n ? (i % 3 == 0 ? 100 : i % 3 == 1 ? -120 : 0) : (i % 5 == 0 ? -140 : 0);
                v[k] =
                    rng.chance(0.1) ? rng.pick(norm_edges) : (rng.chance(0.5) ? -1 : 1) * rng.log_uniform(e - 8, e + 8);
            }
            lanes.add(v);
        }
        const bool fast_tier = fast();
        check_program(p, config(), lanes, [=](const float* x, int, double) {
            double sa = 0, sb = 0, sab = 0;
            for (int k = 0; k < n; ++k) {
                sa += double(x[k]) * x[k], sb += double(x[n + k]) * x[n + k];
                sab += std::fabs(double(x[k]) * x[n + k]);
            }
            const double scale = sa > 0 && sb > 0 ? sab / std::sqrt(sa * sb) : 1;  // sum |a_i b_i| / (|a| |b|)
            if (fast_tier) return within_abs(n * 8 * 0x1p-24 + 2 * gamma(n) * scale);
            return Allowed{Allowed::Bounded, 1, 8 * 0x1p-53 * scale};
        });
    }
}

}  // namespace
}  // namespace smash::test
