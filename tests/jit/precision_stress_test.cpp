// docs/precision.md's stress cases for single ops (1-12), each with its documented expected result, at
// every width and tier. Kernels run without flush-to-zero (op.hpp): denormals are results too.
#include <numbers>

#include "op_harness.hpp"

namespace smash::test {
namespace {

using ir::Op;

class JitStress : public JitTest {
protected:
    // op(args) for each row of `rows`, through one compiled kernel.
    std::vector<float> run_op(Op op, const std::vector<std::vector<float>>& rows) const {
        Lanes lanes(ir::op_arity(op));
        for (const auto& r : rows) lanes.add(r);
        return run_program(elementwise_program(op), config(), lanes)[0];
    }

    // Bit-exact expectations (NaN matches any NaN): op(args) == expected for each row.
    void expect_exact(Op op, const std::vector<std::vector<float>>& rows, const std::vector<float>& expected) const {
        const std::vector<float> got = run_op(op, rows);
        for (size_t i = 0; i < rows.size(); ++i) {
            std::string args;
            for (float a : rows[i]) args += (args.empty() ? "" : ", ") + describe(a);
            if (std::isnan(expected[i]))
                EXPECT_TRUE(std::isnan(got[i]))
                    << ir::op_name(op) << "(" << args << ") = " << describe(got[i]) << ", want NaN";
            else
                EXPECT_EQ(bits(got[i]), bits(expected[i]))
                    << ir::op_name(op) << "(" << args << ") = " << describe(got[i]) << ", want "
                    << describe(expected[i]);
        }
    }
};
SMASH_JIT_CONFIGS(JitStress);

void expect_within(float got, double expected, const Allowed& allowed, const std::string& what) {
    const Verdict v = judge(got, expected, allowed);
    EXPECT_TRUE(v.ok) << what << " = " << describe(got) << ", want " << expected << " (error " << v.ulp << " ulp)";
}

// 1, 2: normalize of the zero vector, of tiny, huge and denormal vectors, at every operand width.
// Without flush-to-zero a denormal vector is an ordinary tiny vector: (1e-40, 0, 0) -> (1, 0, 0).
// Zero components must be zero (of either sign: op.hpp leaves the sign open).
TEST_P(JitStress, Normalize) {
    const Allowed bound = within_ulps(fast() ? 4 : 2.5);
    const double h = std::numbers::sqrt2 / 2;
    struct Case {
        std::vector<float> in;
        std::vector<double> out;
    };
    for (int n : {2, 3, 4}) {
        SCOPED_TRACE("width " + std::to_string(n));
        std::vector<Case> cases = {
            {{0, 0}, {0, 0}},         {{-0.0f, 0}, {0, 0}},       {{1e-30f, 0}, {1, 0}},
            {{1e30f, 1e30f}, {h, h}}, {{1e-40f, 0}, {1, 0}},      {{-1e-40f, 1e-40f}, {-h, h}},
            {{0x1p-149f, 0}, {1, 0}}, {{max_f, -max_f}, {h, -h}}, {{0, 3e-39f}, {0, 1}},
        };
        ir::Program p = make_program("normalize", {n}, {n});
        ir::Builder b(p);
        b.output(0, b.unary(Op::Normalize, b.input(0)));
        Lanes lanes(n);
        for (Case& c : cases) {
            c.in.resize(n, 0.0f);
            c.out.resize(n, 0.0);
            lanes.add(c.in);
        }
        const std::vector<std::vector<float>> got = run_program(p, config(), lanes);
        for (size_t i = 0; i < cases.size(); ++i)
            for (int k = 0; k < n; ++k)
                expect_within(got[k][i], cases[i].out[k], cases[i].out[k] == 0 ? within_abs(0) : bound,
                              "normalize(" + describe(cases[i].in[0]) + ", " + describe(cases[i].in[1]) +
                                  ", ...) component " + std::to_string(k));
    }
}

// 3: the pow table, the same in both tiers, and more of C99's special values.
TEST_P(JitStress, PowSpecialValues) {
    expect_exact(Op::Pow, {{0, 0},     {0, -1},        {-2, 3},     {-2, 0.5f},   {1, inf_f},    {nan_f, 0},
                           {1, nan_f}, {-0.0f, -1},    {-1, inf_f}, {-1, -inf_f}, {0.5f, inf_f}, {2, -inf_f},
                           {2, inf_f}, {-2, -3},       {inf_f, -1}, {-inf_f, 3},  {-inf_f, -3},  {0, 3},
                           {-0.0f, 3}, {-8, 1.0f / 3}, {nan_f, 1},  {-0.0f, 0},   {inf_f, 0}},
                 {1,     inf_f,   -8, nan_f,  1,     1, 1,     -inf_f, 1,     1, 0, 0,
                  inf_f, -0.125f, 0,  -inf_f, -0.0f, 0, -0.0f, nan_f,  nan_f, 1, 1});
}

// 4: the number wins over NaN in either position; clamp(NaN, lo, hi) = lo; lo > hi gives hi.
TEST_P(JitStress, MinMaxClampNaN) {
    expect_exact(Op::Min, {{nan_f, 1}, {1, nan_f}, {nan_f, -inf_f}, {nan_f, nan_f}}, {1, 1, -inf_f, nan_f});
    expect_exact(Op::Max, {{nan_f, 1}, {1, nan_f}, {inf_f, nan_f}, {nan_f, nan_f}}, {1, 1, inf_f, nan_f});
    expect_exact(Op::Clamp, {{nan_f, 0, 1}, {2, 0, 1}, {-inf_f, 0, 1}, {0.5f, 1, 0}, {0.5f, nan_f, 1}, {2, 0, nan_f}},
                 {0, 1, 0, 0, 0.5f, 2});
}

// 5: signed zeros.
TEST_P(JitStress, SignedZero) {
    expect_exact(Op::Min, {{-0.0f, 0.0f}, {0.0f, -0.0f}}, {-0.0f, -0.0f});
    expect_exact(Op::Max, {{-0.0f, 0.0f}, {0.0f, -0.0f}}, {0.0f, 0.0f});
    expect_exact(Op::Add, {{-0.0f, 0.0f}, {0.0f, -0.0f}, {-0.0f, -0.0f}}, {0.0f, 0.0f, -0.0f});
    expect_exact(Op::Sub, {{0.0f, 0.0f}, {-0.0f, 0.0f}, {1, 1}}, {0.0f, -0.0f, 0.0f});
    expect_exact(Op::Mul, {{-0.0f, 1}, {-1, 0.0f}, {-0.0f, -1}}, {-0.0f, -0.0f, 0.0f});
    expect_exact(Op::Neg, {{0.0f}, {-0.0f}}, {-0.0f, 0.0f});
    expect_exact(Op::Abs, {{-0.0f}}, {0.0f});
    expect_exact(Op::Floor, {{-0.0f}, {-0.5f}}, {-0.0f, -1});
    expect_exact(Op::Sqrt, {{-0.0f}, {0.0f}, {inf_f}, {-1}}, {-0.0f, 0.0f, inf_f, nan_f});
    // sin and tan keep the sign of zero in both tiers (the fast polynomial alone would give +0 for -0).
    expect_exact(Op::Sin, {{-0.0f}, {0.0f}}, {-0.0f, 0.0f});
    expect_exact(Op::Cos, {{-0.0f}, {0.0f}}, {1.0f, 1.0f});
    expect_exact(Op::Tan, {{-0.0f}, {0.0f}}, {-0.0f, 0.0f});
    // neg flips the sign of NaN too.
    const std::vector<float> neg = run_op(Op::Neg, {{nan_f}, {-nan_f}});
    EXPECT_EQ(bits(neg[0]), bits(nan_f) ^ 0x80000000u);
    EXPECT_EQ(bits(neg[1]), bits(nan_f));
}

// Kernels run without flush-to-zero: denormal operands and results are kept.
TEST_P(JitStress, DenormalsKept) {
    const float d = 1e-40f;
    expect_exact(Op::Add, {{d, d}, {0x1p-126f, -0x1p-149f}}, {2 * d, 0x1p-126f - 0x1p-149f});
    expect_exact(Op::Mul, {{1e-20f, 1e-20f}, {d, 1e30f}, {0x1p-149f, 0.5f}},
                 {static_cast<float>(1e-20f * (double)1e-20f), static_cast<float>(d * 1e30), 0});
    expect_exact(Op::Sub, {{0x1p-125f, 0x1p-126f + 0x1p-149f}}, {0x1p-126f - 0x1p-149f});
    expect_exact(Op::Max, {{d, 0}, {-d, -0.0f}}, {d, -0.0f});
}

// 6: rsqrt of 0, inf, -0, denormals: never NaN, never -inf for +0.
TEST_P(JitStress, RsqrtSpecialValues) {
    expect_exact(Op::Rsqrt, {{0.0f}, {-0.0f}, {inf_f}, {nan_f}, {-1}}, {inf_f, -inf_f, 0.0f, nan_f, nan_f});
    const Allowed bound = within_ulps(fast() ? 2 : 1.5);
    const std::vector<float> in = {1e-40f, 0x1p-149f, 0x1p-126f, max_f, 4.0f};
    std::vector<std::vector<float>> rows;
    for (float x : in) rows.push_back({x});
    const std::vector<float> got = run_op(Op::Rsqrt, rows);
    for (size_t i = 0; i < in.size(); ++i)
        expect_within(got[i], 1 / std::sqrt(static_cast<double>(in[i])), bound, "rsqrt(" + describe(in[i]) + ")");
}

// 7: x / 0 = +-inf, 0 / 0 = NaN, in both tiers.
TEST_P(JitStress, DivisionByZero) {
    expect_exact(
        Op::Div,
        {{1, 0.0f}, {-1, 0.0f}, {1, -0.0f}, {-1, -0.0f}, {0, 0}, {-0.0f, 0}, {inf_f, 0}, {1e-40f, 0}, {nan_f, 0}},
        {inf_f, -inf_f, -inf_f, inf_f, nan_f, nan_f, inf_f, inf_f, nan_f});
}

// 8: sqrt(1 - dot(n, n)) when rounding makes the argument negative: NaN (sqrt(x < 0) = NaN,
// op.hpp), like the interpreter; a shader that wants 0 writes max(0, ...). This n (a normalized
// vector rounded to float) has dot(n, n) = 1 + 5.1e-8 exactly and 1 + 2^-23 in float, with and
// without FMA. (For (0.6f, 0.8f, 0) the exact dot is 1 + 4.8e-8, which float rounds to 1: the
// kernel gives sqrt(0) = 0 where the double-precision interpreter gives NaN.)
TEST_P(JitStress, SqrtOfRoundedNegative) {
    ir::Program p = make_program("sqrt_one_minus_dot", {3}, {1});
    ir::Builder b(p);
    const ir::ValueId n = b.input(0);
    b.output(0, b.unary(Op::Sqrt, b.binary(Op::Sub, b.constant(1.0f), b.binary(Op::Dot, n, n))));
    Lanes lanes(3);
    lanes.add({0x1.feba1ap-2f, -0x1.a041e6p-1f, -0x1.33a84cp-2f});
    const Checked r = check_program(p, config(), lanes, [](const float*, int, double) { return exact(); });
    EXPECT_TRUE(std::isnan(r.got[0][0])) << describe(r.got[0][0]);
}

// 9: overflow -> inf, underflow -> 0 (or a denormal), no exponent wrap-around.
TEST_P(JitStress, ExpLimits) {
    expect_exact(Op::Exp, {{88.8f}, {inf_f}, {-inf_f}, {nan_f}, {1e30f}, {-1e30f}, {-200}},
                 {inf_f, inf_f, 0, nan_f, inf_f, 0, 0});
    expect_exact(Op::Exp2, {{128}, {200}, {1e4f}, {inf_f}, {-inf_f}, {-200}, {-1e4f}, {max_f}, {-max_f}, {0}},
                 {inf_f, inf_f, inf_f, inf_f, 0, 0, 0, inf_f, 0, 1});
    const float e = run_op(Op::Exp, {{-104}})[0];
    EXPECT_TRUE(e == 0 || (e > 0 && e <= 0x1p-149f)) << "exp(-104) = " << describe(e);
    const Allowed exp_bound = within_ulps(fast() ? 3 + 2 * 149.0 : 1);
    expect_within(run_op(Op::Exp2, {{-149}})[0], 0x1p-149, exp_bound, "exp2(-149)");
    expect_within(run_op(Op::Exp2, {{-140.5f}})[0], std::exp2(-140.5), exp_bound, "exp2(-140.5)");
}

// 10: log of 0, -1, inf and a denormal.
TEST_P(JitStress, LogSpecialValues) {
    for (Op op : {Op::Log, Op::Log2}) {
        expect_exact(op, {{0}, {-0.0f}, {-1}, {inf_f}, {-inf_f}, {nan_f}, {1}},
                     {-inf_f, -inf_f, nan_f, inf_f, nan_f, nan_f, 0});
        const Allowed bound = within_ulps(fast() ? 3 : 1);
        const std::vector<float> got = run_op(op, {{1e-40f}, {0x1p-149f}});
        const double d = 1e-40f;
        expect_within(got[0], op == Op::Log ? std::log(d) : std::log2(d), bound,
                      std::string(ir::op_name(op)) + "(1e-40)");
        expect_within(got[1], op == Op::Log ? std::log(0x1p-149) : -149, bound,
                      std::string(ir::op_name(op)) + "(2^-149)");
    }
}

// 11, 12: large arguments within the tier's bound, inf -> NaN, |result| <= 1; sin(float(pi)) and
// cos(float(pi / 2)), whose tiny results need an exact range reduction.
TEST_P(JitStress, TrigArguments) {
    const bool is_fast = fast();
    auto bound = [&](float x) {
        const double a = std::fabs(x);
        return is_fast ? within_abs(a <= std::numbers::pi ? 0x1p-11 : a * 0x1p-12) : within_ulps(1);
    };
    const std::vector<float> in = {1e4f,
                                   1e6f,
                                   16777216.0f,
                                   1e30f,
                                   -1e30f,
                                   max_f,
                                   static_cast<float>(std::numbers::pi),
                                   static_cast<float>(std::numbers::pi / 2)};
    std::vector<std::vector<float>> rows;
    for (float x : in) rows.push_back({x});
    for (Op op : {Op::Sin, Op::Cos}) {
        const std::vector<float> got = run_op(op, rows);
        for (size_t i = 0; i < in.size(); ++i) {
            const double ref =
                op == Op::Sin ? std::sin(static_cast<double>(in[i])) : std::cos(static_cast<double>(in[i]));
            expect_within(got[i], ref, bound(in[i]), std::string(ir::op_name(op)) + "(" + describe(in[i]) + ")");
            EXPECT_LE(std::fabs(got[i]), 1.0f);
        }
        expect_exact(op, {{inf_f}, {-inf_f}, {nan_f}}, {nan_f, nan_f, nan_f});
    }
    expect_within(run_op(Op::Sin, {{static_cast<float>(std::numbers::pi)}})[0], -8.742278e-8,
                  is_fast ? bound(3.14159274f) : within_ulps(1), "sin(float(pi)) vs -8.742278e-8");
    expect_within(run_op(Op::Cos, {{static_cast<float>(std::numbers::pi / 2)}})[0], -4.371139e-8,
                  is_fast ? bound(1.57079637f) : within_ulps(1), "cos(float(pi/2)) vs -4.371139e-8");
}

}  // namespace
}  // namespace smash::test
