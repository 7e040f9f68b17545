// Tests for ir/passes: each pass on small programs, and that optimisation keeps the interpreter's
// results.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "smash/error.hpp"
#include "smash/ir/ir.hpp"
#include "smash/ir/texture.hpp"

using namespace smash::ir;

namespace {

Program with_layout(int in_width, int out_width) {
    Program p;
    p.name = "t";
    p.inputs.push_back({"x", Semantic::Param, static_cast<uint8_t>(in_width), false, 0});
    p.outputs.push_back({"y", Semantic::Param, static_cast<uint8_t>(out_width), false, 0});
    return p;
}

int count(const Program& p, Op op) {
    int n = 0;
    for (const Inst& i : p.insts) n += i.op == op;
    return n;
}

float run1(const Program& p, float x) {
    Interpreter in(p);
    uint32_t w;
    std::memcpy(&w, &x, 4);
    double out[4];
    in.run(&w, nullptr, out);
    return static_cast<float>(out[0]);
}

}  // namespace

TEST(FoldConstants, FoldsArithmeticOnConstants) {
    Program p = with_layout(1, 1);
    Builder b(p);
    ValueId x = b.input(0);
    ValueId c = b.binary(Op::Mul, b.constant(3.0f), b.unary(Op::Sqrt, b.constant(4.0f)));
    b.output(0, b.binary(Op::Add, x, c));
    optimize(p);
    EXPECT_EQ(count(p, Op::Mul), 0);
    EXPECT_EQ(count(p, Op::Sqrt), 0);
    EXPECT_EQ(run1(p, 1.0f), 7.0f);
}

TEST(FoldConstants, RoundsOnceFromDouble) {
    // 1/3 folded in double then rounded is the correctly rounded float quotient.
    Program p = with_layout(1, 1);
    Builder b(p);
    b.output(0, b.binary(Op::Div, b.constant(1.0f), b.constant(3.0f)));
    fold_constants(p);
    eliminate_dead_code(p);
    ASSERT_EQ(p.insts[0].op, Op::Const);
    EXPECT_EQ(p.insts[0].imm[0], 1.0f / 3.0f);
}

TEST(FoldConstants, KeepsNaNPayloadThroughSwizzle) {
    Program p = with_layout(1, 2);
    Builder b(p);
    const float nan = std::bit_cast<float>(0x7fc01234u);
    ValueId c = b.constant(Type::f32(2), {nan, 1.0f, 0, 0});
    b.output(0, b.swizzle(c, {1, 0}));
    optimize(p);
    const Inst& k = p.insts[0];
    ASSERT_EQ(k.op, Op::Const);
    EXPECT_EQ(std::bit_cast<uint32_t>(k.imm[1]), 0x7fc01234u);
}

TEST(Simplify, RemovesExactIdentitiesOnly) {
    Program p = with_layout(1, 1);
    Builder b(p);
    ValueId x = b.input(0);
    ValueId one = b.constant(1.0f), pzero = b.constant(0.0f), nzero = b.constant(-0.0f);
    ValueId y = b.binary(Op::Mul, x, one);       // x
    y = b.binary(Op::Sub, y, pzero);             // x
    y = b.binary(Op::Add, y, nzero);             // x
    y = b.unary(Op::Neg, b.unary(Op::Neg, y));   // x
    ValueId kept = b.binary(Op::Add, y, pzero);  // not x when x = -0
    b.output(0, kept);
    optimize(p);
    EXPECT_EQ(count(p, Op::Mul), 0);
    EXPECT_EQ(count(p, Op::Sub), 0);
    EXPECT_EQ(count(p, Op::Neg), 0);
    EXPECT_EQ(count(p, Op::Add), 1);
    EXPECT_FALSE(std::signbit(run1(p, -0.0f)));  // -0 + +0 = +0 survives
}

TEST(Simplify, DoesNotFoldMulByZero) {
    Program p = with_layout(1, 1);
    Builder b(p);
    b.output(0, b.binary(Op::Mul, b.input(0), b.constant(0.0f)));
    optimize(p);
    EXPECT_EQ(count(p, Op::Mul), 1);
    EXPECT_TRUE(std::isnan(run1(p, INFINITY)));
}

TEST(Simplify, CollapsesSwizzleChainsAndConstructs) {
    Program p = with_layout(3, 2);
    Builder b(p);
    ValueId x = b.input(0);
    ValueId s = b.swizzle(b.swizzle(x, {2, 1, 0}), {0, 2});  // x.zx
    ValueId c = b.construct({b.constant(5.0f), s});
    b.output(0, b.swizzle(c, {1, 2}));  // = x.zx
    optimize(p);
    EXPECT_EQ(count(p, Op::Construct), 0);
    ASSERT_EQ(count(p, Op::Swizzle), 1);
    for (const Inst& i : p.insts)
        if (i.op == Op::Swizzle) {
            EXPECT_EQ(i.swz[0], 2);
            EXPECT_EQ(i.swz[1], 0);
        }
}

TEST(EliminateCommonSubexpressions, MergesIdenticalPureInstructions) {
    Program p = with_layout(1, 1);
    Builder b(p);
    ValueId x = b.input(0);
    ValueId a = b.unary(Op::Sin, x), c = b.unary(Op::Sin, x);
    b.output(0, b.binary(Op::Add, a, c));
    optimize(p);
    EXPECT_EQ(count(p, Op::Sin), 1);
}

TEST(EliminateCommonSubexpressions, KeepsSignedZeroConstantsApart) {
    Program p = with_layout(1, 2);
    Builder b(p);
    ValueId x = b.input(0);
    ValueId a = b.binary(Op::Mul, x, b.constant(0.0f)), c = b.binary(Op::Mul, x, b.constant(-0.0f));
    b.output(0, b.construct({a, c}));
    optimize(p);
    EXPECT_EQ(count(p, Op::Mul), 2);
}

TEST(EliminateDeadCode, DropsUnusedWork) {
    Program p = with_layout(1, 1);
    Builder b(p);
    ValueId x = b.input(0);
    b.unary(Op::Exp, x);  // unused
    b.output(0, b.unary(Op::Abs, x));
    optimize(p);
    EXPECT_EQ(count(p, Op::Exp), 0);
    EXPECT_EQ(count(p, Op::Abs), 1);
}

TEST(Verify, RejectsForwardReference) {
    Program p = with_layout(1, 1);
    Inst bad;
    bad.op = Op::Neg;
    bad.type = Type::f32(1);
    bad.nargs = 1;
    bad.args[0] = 3;
    p.insts.push_back(bad);
    EXPECT_THROW(verify(p), smash::Error);
}

TEST(Verify, RejectsUnwrittenOutput) {
    Program p = with_layout(1, 1);
    Builder b(p);
    b.input(0);
    EXPECT_THROW(verify(p), smash::Error);
}

TEST(Verify, RejectsPacketsOver255Words) {
    Program p;
    p.name = "huge";
    for (int k = 0; k < 64; ++k) p.inputs.push_back({"x", Semantic::Param, 4, false, 4 * k});
    p.outputs.push_back({"y", Semantic::Param, 1, false, 0});
    Builder b(p);
    b.output(0, b.constant(1.0f));
    try {
        verify(p);
        FAIL() << "a 256-word input packet verified";
    } catch (const smash::Error& e) {
        EXPECT_NE(std::string(e.what()).find("255"), std::string::npos);
    }
}

TEST(Builder, RejectsMismatchedTypes) {
    Program p = with_layout(3, 1);
    Builder b(p);
    ValueId x = b.input(0);
    EXPECT_THROW(b.binary(Op::Add, x, b.constant(1.0f)), smash::Error);
    EXPECT_THROW(b.binary(Op::Cross, b.constant(1.0f, 2), b.constant(1.0f, 2)), smash::Error);
    EXPECT_THROW(b.swizzle(x, {3}), smash::Error);
}

TEST(Printer, IsStableAndShowsLayout) {
    Program p = with_layout(2, 1);
    Builder b(p);
    b.output(0, b.unary(Op::Length, b.input(0)));
    const std::string text = print(p);
    EXPECT_EQ(text, print(p));
    EXPECT_NE(text.find("input 0 x: Param2f word 0"), std::string::npos);
    EXPECT_NE(text.find("%1 = length f32 %0"), std::string::npos);
}

TEST(EliminateCommonSubexpressions, DoesNotMergeAcrossSiblingRegions) {
    Program p = with_layout(1, 1);
    Builder b(p);
    ValueId x = b.input(0);
    const int var = b.variable(Type::f32(1));
    b.store(var, x);
    b.marker(Op::If, b.binary(Op::Gt, x, b.constant(0.0f)));
    b.store(var, b.unary(Op::Sin, x));
    b.marker(Op::Else);
    b.store(var, b.unary(Op::Sin, x));  // same expression, sibling region: must stay
    b.marker(Op::EndIf);
    b.output(0, b.binary(Op::Add, b.load(var), b.unary(Op::Sin, x)));  // after: must stay too
    optimize(p);
    EXPECT_EQ(count(p, Op::Sin), 3);
    EXPECT_EQ(run1(p, 1.0f), static_cast<float>(2 * std::sin(1.0)));
}

TEST(Verify, RejectsValueUsedOutsideItsRegion) {
    Program p = with_layout(1, 1);
    Builder b(p);
    ValueId x = b.input(0);
    b.marker(Op::If, b.binary(Op::Gt, x, b.constant(0.0f)));
    ValueId inside = b.unary(Op::Neg, x);
    b.marker(Op::EndIf);
    b.output(0, inside);
    EXPECT_THROW(verify(p), smash::Error);
}

TEST(Verify, RejectsUnbalancedMarkers) {
    {
        Program p = with_layout(1, 1);
        Builder b(p);
        b.marker(Op::Loop);
        b.marker(Op::EndLoop);  // no latch
        b.output(0, b.input(0));
        EXPECT_THROW(verify(p), smash::Error);
    }
    {
        Program p = with_layout(1, 1);
        Builder b(p);
        b.marker(Op::Break, b.constant(Type::boolean(1), {1, 1, 1, 1}));  // outside a loop
        b.output(0, b.input(0));
        EXPECT_THROW(verify(p), smash::Error);
    }
}

TEST(EliminateDeadCode, KeepsStoresThatAreLoadedAndLoopMarkers) {
    Program p = with_layout(1, 1);
    Builder b(p);
    ValueId x = b.input(0);
    const int used = b.variable(Type::f32(1)), unused = b.variable(Type::f32(1));
    b.store(used, b.constant(0.0f));
    b.store(unused, b.constant(5.0f));
    b.marker(Op::Loop);
    ValueId v = b.binary(Op::Add, b.load(used), b.constant(1.0f));
    b.store(used, v);
    b.marker(Op::Break, b.binary(Op::Ge, v, x));
    b.marker(Op::Latch);
    b.marker(Op::EndLoop);
    b.output(0, b.load(used));
    optimize(p);
    EXPECT_EQ(count(p, Op::Store), 2);
    EXPECT_EQ(count(p, Op::Loop), 1);
    EXPECT_EQ(run1(p, 4.5f), 5.0f);
}

// ddx/ddy of an expression of the inputs become the chain rule over new derivative inputs; the
// result matches a central difference of the same expression in double.
TEST(AnalyticDerivatives, ChainRuleOverTheInputsDerivatives) {
    Program p = with_layout(2, 4);
    Builder b(p);
    const ValueId x = b.input(0), yx = b.swizzle(x, {1, 0});
    const ValueId root = b.unary(Op::Sqrt, b.unary(Op::Abs, b.binary(Op::Mul, x, yx)));
    const ValueId ratio =
        b.binary(Op::Div, b.unary(Op::Frac, x), b.binary(Op::Add, b.swizzle(x, {0, 0}), b.constant(2.0f, 2)));
    const ValueId e = b.binary(Op::Add, root, ratio);
    b.output(0, b.construct({b.unary(Op::DerivX, e), b.unary(Op::DerivY, e)}));
    ASSERT_TRUE(analytic_derivatives(p));
    optimize(p);
    EXPECT_EQ(count(p, Op::DerivX) + count(p, Op::DerivY), 0);
    ASSERT_EQ(p.inputs.size(), 3u);
    EXPECT_EQ(p.inputs[1].derivative_of, 0);
    EXPECT_EQ(p.inputs[1].derivative_axis, 0);
    EXPECT_EQ(p.inputs[2].derivative_axis, 1);
    EXPECT_EQ(p.input_words(), 6);

    const double x0[2] = {0.7, -1.3}, dir[2][2] = {{0.25, -0.5}, {1.0, 2.0}};
    auto f = [](const double* v, int c) {
        const double prod = v[c] * v[1 - c];
        return std::sqrt(std::abs(prod)) + (v[c] - std::floor(v[c])) / (v[0] + 2);
    };
    const float in[6] = {float(x0[0]),     float(x0[1]),     float(dir[0][0]),
                         float(dir[0][1]), float(dir[1][0]), float(dir[1][1])};
    uint32_t words[6];
    std::memcpy(words, in, sizeof in);
    double out[4];
    Interpreter(p).run(words, nullptr, out);
    const double h = 1e-6;
    for (int axis = 0; axis < 2; ++axis)
        for (int c = 0; c < 2; ++c) {
            double plus[2], minus[2];
            for (int k = 0; k < 2; ++k) plus[k] = in[k] + h * dir[axis][k], minus[k] = in[k] - h * dir[axis][k];
            EXPECT_NEAR(out[2 * axis + c], (f(plus, c) - f(minus, c)) / (2 * h), 1e-5)
                << "axis " << axis << " component " << c;
        }
}

// ddx of a turbulence-like sum of |noise| goes through the noise gradient.
TEST(AnalyticDerivatives, NoiseThroughItsGradient) {
    Program p = with_layout(3, 1);
    Builder b(p);
    const ValueId x = b.input(0);
    const ValueId t = b.binary(Op::Add, b.unary(Op::Abs, b.unary(Op::Noise, x)),
                               b.unary(Op::Abs, b.unary(Op::Noise, b.binary(Op::Mul, x, b.constant(2.0f, 3)))));
    b.output(0, b.unary(Op::DerivX, t));
    ASSERT_TRUE(analytic_derivatives(p));
    optimize(p);
    EXPECT_EQ(count(p, Op::NoiseGrad), 2);
    const double x0[3] = {1.3, -7.25, 40.6}, dx[3] = {0.01, -0.02, 0.005};
    float in[6];
    for (int k = 0; k < 3; ++k) in[k] = float(x0[k]), in[3 + k] = float(dx[k]);
    uint32_t words[6];
    std::memcpy(words, in, sizeof in);
    double out = 0;
    Interpreter(p).run(words, nullptr, &out);
    auto f = [&](double s) {
        double q[3], q2[3];
        for (int k = 0; k < 3; ++k) q[k] = in[k] + s * in[3 + k], q2[k] = 2 * q[k];
        return std::abs(reference_noise(q[0], q[1], q[2])) + std::abs(reference_noise(q2[0], q2[1], q2[2]));
    };
    EXPECT_NEAR(out, (f(1e-4) - f(-1e-4)) / 2e-4, 1e-6);
}

// A derivative of something without a rule (here pow with a varying exponent) leaves the program
// as it was.
TEST(AnalyticDerivatives, LeavesProgramsWithUndifferentiableConesAlone) {
    Program p = with_layout(1, 1);
    Builder b(p);
    const ValueId x = b.input(0);
    b.output(0, b.unary(Op::DerivX, b.unary(Op::Floor, b.binary(Op::Pow, x, x))));
    const std::string before = print(p);
    EXPECT_FALSE(analytic_derivatives(p));
    EXPECT_EQ(print(p), before);
}
