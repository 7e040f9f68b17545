// The op table (ir/op.hpp): its columns agree with each other and with what reads them: every op
// flagged differentiable has a rule in ir::analytic_derivatives (checked against central
// differences), every SLEEF entry is named after its op, the flags exclude each other where they
// must.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "smash/ir/ir.hpp"

using namespace smash::ir;

namespace {

std::vector<Op> all_ops() {
    std::vector<Op> ops;
    for (int i = 0; i < op_count; ++i) ops.push_back(static_cast<Op>(i));
    return ops;
}

}  // namespace

TEST(OpTable, NamesAreUniqueAndRoundTrip) {
    for (Op op : all_ops()) {
        Op back;
        ASSERT_TRUE(op_from_name(op_name(op), back)) << op_name(op);
        EXPECT_EQ(back, op) << "two ops share the mnemonic " << op_name(op);
    }
}

TEST(OpTable, FlagsAreConsistent) {
    for (Op op : all_ops()) {
        SCOPED_TRACE(std::string(op_name(op)));
        if (op_is_control(op)) {
            EXPECT_FALSE(op_is_pure(op) || op_is_elementwise(op) || op_is_differentiable(op));
        }
        if (op_is_elementwise(op)) {
            EXPECT_TRUE(op_is_pure(op));
            EXPECT_TRUE(op_arity(op) >= 1 && op_arity(op) <= 3);
        }
        if (op_has(op, OpFlag::texture)) {
            EXPECT_FALSE(op_is_pure(op)) << "a lookup reads a binding, not only its operands";
        }
        // Transcendental ops, and only they, call a library function, and it is named after the op:
        // the SLEEF symbol table (jit/loader.cpp) and the lowering (jit/math.cpp) both read it.
        const OpLibrary& lib = op_info(op).library;
        EXPECT_EQ(op_is_transcendental(op), !lib.sleef.empty());
        if (!lib.sleef.empty()) {
            EXPECT_EQ(lib.sleef, op_name(op));
        }
        if (op_is_transcendental(op)) {
            EXPECT_TRUE(op_is_elementwise(op));
            EXPECT_EQ(op_flops(op, 4, 4), 0) << "library calls are counted apart from FLOPs";
        }
    }
}

TEST(OpTable, FlopsFollowTheOperandWidths) {
    EXPECT_EQ(op_flops(Op::Add, 3, 3), 3);
    EXPECT_EQ(op_flops(Op::Dot, 1, 4), 7);  // 4 products, 3 sums
    EXPECT_EQ(op_flops(Op::Cross, 3, 3), 9);
    EXPECT_EQ(op_flops(Op::Normalize, 3, 3), 10);  // dot 5, sqrt, divide, 3 products
    EXPECT_EQ(op_flops(Op::Lerp, 2, 2), 6);
    EXPECT_EQ(op_flops(Op::Neg, 4, 4), 0);
}

// Every elementwise op the table flags differentiable gets a rule: ddx(op(x, c1, c2)) is rewritten
// (no ddx left) and matches central differences of the op itself, both run by the interpreter, at
// points away from kinks. The operands after the first are constants, as pow needs.
TEST(OpTable, EveryDifferentiableElementwiseOpHasADerivativeRule) {
    int checked = 0;
    for (Op op : all_ops()) {
        if (!op_is_differentiable(op) || !op_is_elementwise(op)) continue;
        SCOPED_TRACE(std::string(op_name(op)));
        auto build = [&](bool derivative) {
            Program p;
            p.name = std::string(op_name(op));
            p.depth = 1;
            p.inputs.push_back({"x", Semantic::Param, 1, false, 0});
            p.outputs.push_back({"y", Semantic::Param, 1, false, 0});
            Builder b(p);
            const ValueId x = b.input(0);
            const ValueId c1 = b.constant(0.8f, 1), c2 = b.constant(0.9f, 1);
            const int arity = op_arity(op);
            const ValueId r = arity == 1 ? b.unary(op, x) : arity == 2 ? b.binary(op, x, c1) : b.ternary(op, x, c1, c2);
            b.output(0, derivative ? b.unary(Op::DerivX, r) : r);
            return p;
        };
        Program value = build(false), derivs = build(true);
        ASSERT_TRUE(analytic_derivatives(derivs)) << print(derivs);
        for (const Inst& i : derivs.insts)
            EXPECT_NE(i.op, Op::DerivX) << "ddx left after the rewrite:\n" << print(derivs);
        // x, and ddx.x unless the derivative does not depend on it (floor's is 0).
        ASSERT_LE(derivs.input_words(), 2) << print(derivs);
        auto run = [](const Program& p, std::vector<float> in) {
            std::vector<uint32_t> words(in.size());
            std::memcpy(words.data(), in.data(), in.size() * sizeof(float));
            double out = 0;
            Interpreter(p).run(words.data(), nullptr, &out);
            return out;
        };
        for (float x : {0.3f, 0.45f, 0.6f, 1.1f}) {
            const float h = 0x1p-12f;
            const double fd = (run(value, {x + h}) - run(value, {x - h})) / (2.0 * h);
            std::vector<float> in = {x, 1.0f};  // ddx of x is 1
            in.resize(size_t(derivs.input_words()));
            const double got = run(derivs, in);
            EXPECT_NEAR(got, fd, 1e-3 * (1 + std::fabs(fd))) << "at x = " << x;
            ++checked;
        }
    }
    EXPECT_GE(checked, 4 * 18);
}
