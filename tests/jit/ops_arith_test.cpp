// JIT arithmetic ops (Neg .. Rsqrt) against the interpreter, at every width and tier, on random
// operands over their whole domain and on every combination of the edge values.
#include "op_harness.hpp"

namespace smash::test {
namespace {

using ir::Op;

class JitArith : public JitTest {};
SMASH_JIT_CONFIGS(JitArith);

constexpr int random_lanes = 10007;

const BoundFn exactly = [](const float*, int, double) { return exact(); };

// The edge grid plus random operands: half of them any bit pattern (every binade, denormals,
// infinities, NaN), half pairs of nearby magnitudes of random sign (cancellation, equal exponents).
Lanes arithmetic_lanes(int arity, uint64_t seed) {
    Random rng(seed);
    Lanes lanes = grid(edge_values(), arity);
    for (int i = 0; i < random_lanes; ++i) {
        std::vector<float> lane(arity);
        for (float& v : lane) v = rng.any_bits();
        if (i % 2 && arity > 1) {
            lane[0] = rng.log_uniform(-149, 127);
            lane[1] = static_cast<float>(lane[0] * (1 + rng.uniform(-1e-3, 1e-3)) * (rng.chance(0.5) ? 1 : -1));
        }
        lanes.add(lane);
    }
    return lanes;
}

// Values from a small pool, so that equal operands (and -0 against +0, NaN against NaN) are common.
Lanes pooled_lanes(int arity, uint64_t seed) {
    Random rng(seed);
    std::vector<float> pool = edge_values();
    for (int k = 0; k < 8; ++k) pool.push_back(rng.log_uniform(-20, 20));
    Lanes lanes = grid(edge_values(), arity);
    for (int i = 0; i < random_lanes; ++i) {
        std::vector<float> lane(arity);
        for (float& v : lane) v = rng.chance(0.5) ? rng.pick(pool) : rng.any_bits();
        lanes.add(lane);
    }
    return lanes;
}

// Add, sub, mul, div and sqrt of float operands computed in double and rounded to float are
// correctly rounded (double rounding is innocuous since 53 >= 2 * 24 + 2), so a correctly rounded
// kernel matches the reference bit for bit. A lone op has nothing to reassociate or contract, so
// the fast tier must be exact too.
TEST_P(JitArith, Add) { check_program(elementwise_program(Op::Add), config(), arithmetic_lanes(2, 11), exactly); }
TEST_P(JitArith, Sub) { check_program(elementwise_program(Op::Sub), config(), arithmetic_lanes(2, 12), exactly); }
TEST_P(JitArith, Mul) { check_program(elementwise_program(Op::Mul), config(), arithmetic_lanes(2, 13), exactly); }

TEST_P(JitArith, Div) {
    // Fast: <= 2.5 ULP for |y| in [2^-126, 2^126]; outside that range only the special values of
    // the DivisionByZero stress test are promised.
    const bool is_fast = fast();
    check_program(elementwise_program(Op::Div), config(), arithmetic_lanes(2, 14), [=](const float* a, int, double) {
        if (!is_fast) return exact();
        const float y = std::fabs(a[1]);
        return y >= 0x1p-126f && y <= 0x1p126f ? within_ulps(2.5) : unchecked();
    });
}

TEST_P(JitArith, Neg) { check_program(elementwise_program(Op::Neg), config(), arithmetic_lanes(1, 15), exactly); }
TEST_P(JitArith, Abs) { check_program(elementwise_program(Op::Abs), config(), arithmetic_lanes(1, 16), exactly); }

// Floor and frac on fractional values near zero and near integers, tiny negatives (whose frac
// rounds up to 1 and must be clamped to 1 - 2^-24) and any bit pattern. frac = x - floor(x) is one
// correctly rounded subtraction of exact operands, clamped the same way as the reference: exact.
Lanes fraction_lanes(uint64_t seed) {
    Random rng(seed);
    Lanes lanes = grid(edge_values(), 1);
    for (int i = 0; i < random_lanes; ++i) {
        switch (i % 4) {
        case 0: lanes.add({static_cast<float>(rng.uniform(-1e3, 1e3))}); break;
        case 1: lanes.add({-rng.log_uniform(-149, -1, true)}); break;
        case 2: lanes.add({static_cast<float>(rng.integer(-5000, 5000) + rng.uniform(-1e-4, 1e-4))}); break;
        default: lanes.add({rng.any_bits()});
        }
    }
    return lanes;
}

TEST_P(JitArith, Floor) { check_program(elementwise_program(Op::Floor), config(), fraction_lanes(17), exactly); }

TEST_P(JitArith, Frac) {
    const Checked r = check_program(elementwise_program(Op::Frac), config(), fraction_lanes(18), exactly);
    for (float f : r.got[0])
        if (!std::isnan(f)) {
            ASSERT_TRUE(f >= 0.0f && f < 1.0f) << "frac out of [0, 1): " << describe(f);
        }
}

// IEEE minimumNumber / maximumNumber: bit-exact, the sign of zero included.
TEST_P(JitArith, Min) { check_program(elementwise_program(Op::Min), config(), pooled_lanes(2, 19), exactly); }
TEST_P(JitArith, Max) { check_program(elementwise_program(Op::Max), config(), pooled_lanes(2, 20), exactly); }
TEST_P(JitArith, Clamp) { check_program(elementwise_program(Op::Clamp), config(), pooled_lanes(3, 21), exactly); }

TEST_P(JitArith, Lerp) {
    // Error model for fl(a + fl(t * fl(b - a))), three roundings of relative error u = 2^-24 (plus
    // 2^-150 absolute where a product is subnormal): with d = b - a,
    //   |err| <= u |a + t d| + (2u + u^2) |t| |d| + ... <= 3u (1 + 2u) M + 3 * 2^-150,
    // where M = |a| + |t| (|a| + |b|) bounds every term. Operands keep t * (b - a) in float range
    // (an intermediate overflow that the final sum would cancel is a float limitation, not error).
    Random rng(22);
    Lanes lanes = grid(
        {0.0f, -0.0f, inf_f, -inf_f, nan_f, 1e-40f, -1e-40f, 1e-30f, 1e30f, -1e30f, 1.0f, -1.0f, 0.5f, 2.0f, 3.0f}, 3);
    for (int i = 0; i < random_lanes; ++i) {
        const float t = i % 3 == 0 ? static_cast<float>(rng.uniform(0, 1)) : static_cast<float>(rng.uniform(-2, 2));
        const float a = rng.log_uniform(-30, 30);
        const float b = i % 5 == 0 ? static_cast<float>(a * (1 + rng.uniform(-1e-2, 1e-2))) : rng.log_uniform(-30, 30);
        lanes.add({a, b, t});
    }
    check_program(elementwise_program(Op::Lerp), config(), lanes, [](const float* x, int, double) {
        const double a = std::fabs(x[0]), b = std::fabs(x[1]), t = std::fabs(x[2]);
        const double m = a + t * (a + b);
        return within_abs(3 * unit_roundoff * (1 + 2 * unit_roundoff) * m + 3 * half_denormal);
    });
}

// Square roots of every non-negative float (denormals included), perfect squares, and negatives.
Lanes root_lanes(uint64_t seed) {
    Random rng(seed);
    Lanes lanes = grid(edge_values(), 1);
    for (int i = 0; i < random_lanes; ++i) {
        switch (i % 4) {
        case 0: lanes.add({std::fabs(rng.any_finite())}); break;
        case 1: lanes.add({rng.log_uniform(-149, 127, true)}); break;
        case 2: {
            const float r = static_cast<float>(rng.integer(0, 4095));
            lanes.add({r * r});
            break;
        }
        default: lanes.add({rng.any_bits()});
        }
    }
    return lanes;
}

TEST_P(JitArith, Sqrt) {
    const Allowed bound = fast() ? within_ulps(3) : exact();
    check_program(elementwise_program(Op::Sqrt), config(), root_lanes(23),
                  [=](const float*, int, double) { return bound; });
}

TEST_P(JitArith, Rsqrt) {
    const Allowed bound = within_ulps(fast() ? 2 : 1.5);
    const Checked r = check_program(elementwise_program(Op::Rsqrt), config(), root_lanes(24),
                                    [=](const float*, int, double) { return bound; });
    // Never NaN for x >= 0 (a Newton step on 0 or inf must be guarded).
    const Lanes inputs = root_lanes(24);
    for (size_t i = 0; i < inputs.size(); ++i)
        if (inputs.word(0)[i] >= 0) {
            ASSERT_FALSE(std::isnan(r.got[0][i])) << "rsqrt(" << describe(inputs.word(0)[i]) << ")";
        }
    // The accurate tier rounds a double 1/sqrt once (math.cpp): within 0.5 ULP plus the double's error.
    if (!fast())
        check_program(elementwise_program(Op::Rsqrt), config(), root_lanes(24),
                      [](const float*, int, double) { return within_ulps(0.5 + 0x1p-20); });
}

}  // namespace
}  // namespace smash::test
