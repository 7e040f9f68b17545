// JIT comparisons, bool logic, select, swizzle and construct against the interpreter, at every width
// and tier. All of them are exact: results must match bit for bit.
#include "op_harness.hpp"

namespace smash::test {
namespace {

using ir::Op;
using ir::ValueId;

class JitLogic : public JitTest {};
SMASH_JIT_CONFIGS(JitLogic);

constexpr int random_lanes = 10007;

const BoundFn exactly = [](const float*, int, double) { return exact(); };

// Operands from a small pool (equal pairs, -0 against +0, NaN, infinities are common) or any bits.
Lanes pooled_lanes(int words, uint64_t seed) {
    Random rng(seed);
    std::vector<float> pool = {0.0f, -0.0f, inf_f, -inf_f, nan_f, -nan_f, 1e-40f, -1e-40f, 1.0f, -1.0f, max_f};
    for (int k = 0; k < 6; ++k) pool.push_back(rng.log_uniform(-10, 10));
    Lanes lanes(words);
    for (int i = 0; i < random_lanes; ++i) {
        std::vector<float> v(words);
        for (float& x : v) x = rng.chance(0.7) ? rng.pick(pool) : rng.any_bits();
        lanes.add(v);
    }
    return lanes;
}

// A bool as the float 1 or 0, so that it can be an output.
ValueId as_float(ir::Builder& b, ValueId cond) {
    const int w = b.type(cond).width;
    return b.ternary(Op::Select, cond, b.constant(1.0f, w), b.constant(0.0f, w));
}

// Ordered comparisons are false on NaN; ne is true on NaN; -0 == +0.
TEST_P(JitLogic, Compare) {
    const Op ops[] = {Op::Lt, Op::Le, Op::Gt, Op::Ge, Op::Eq, Op::Ne};
    ir::Program p = make_program("compare", {1, 1}, {1, 1, 1, 1, 1, 1});
    ir::Builder b(p);
    const ValueId x = b.input(0), y = b.input(1);
    for (int k = 0; k < 6; ++k) b.output(k, as_float(b, b.binary(ops[k], x, y)));
    const Lanes lanes = pooled_lanes(2, 70);
    const Checked r = check_program(p, config(), lanes, exactly);
    // Independently of the interpreter: C++'s float comparisons.
    for (size_t i = 0; i < lanes.size(); ++i) {
        const float a = lanes.word(0)[i], c = lanes.word(1)[i];
        const bool expected[] = {a<c, a <= c, a> c, a >= c, a == c, a != c};
        for (int k = 0; k < 6; ++k)
            ASSERT_EQ(r.got[k][i], expected[k] ? 1.0f : 0.0f)
                << ir::op_name(ops[k]) << "(" << describe(a) << ", " << describe(c) << ")";
    }
}

// and, or, not on scalar and 3-wide bool tuples, nested, and feeding select.
TEST_P(JitLogic, AndOrNot) {
    ir::Program p = make_program("logic", {1, 1, 1, 3, 3}, {1, 1, 1, 1, 3, 3});
    ir::Builder b(p);
    const ValueId zero = b.constant(0.0f);
    const ValueId x = b.input(0), y = b.input(1), z = b.input(2), v = b.input(3), w = b.input(4);
    const ValueId px = b.binary(Op::Lt, x, zero), py = b.binary(Op::Lt, y, zero), pz = b.binary(Op::Ge, z, zero);
    b.output(0, as_float(b, b.binary(Op::And, px, py)));
    b.output(1, as_float(b, b.binary(Op::Or, px, py)));
    b.output(2, as_float(b, b.unary(Op::Not, px)));
    b.output(3, as_float(b, b.binary(Op::And, b.binary(Op::Or, px, b.unary(Op::Not, py)), pz)));
    const ValueId lt = b.binary(Op::Lt, v, w), ne = b.binary(Op::Ne, v, w);
    b.output(4, b.ternary(Op::Select, b.binary(Op::And, b.unary(Op::Not, lt), ne), v, w));
    b.output(5, as_float(b, b.binary(Op::Or, lt, b.unary(Op::Not, ne))));
    const Lanes lanes = pooled_lanes(9, 71);
    const Checked r = check_program(p, config(), lanes, exactly);
    for (size_t i = 0; i < lanes.size(); ++i) {
        const bool a = lanes.word(0)[i] < 0, c = lanes.word(1)[i] < 0, d = lanes.word(2)[i] >= 0;
        ASSERT_EQ(r.got[0][i], a && c ? 1.0f : 0.0f);
        ASSERT_EQ(r.got[1][i], a || c ? 1.0f : 0.0f);
        ASSERT_EQ(r.got[2][i], !a ? 1.0f : 0.0f);
        ASSERT_EQ(r.got[3][i], (a || !c) && d ? 1.0f : 0.0f);
    }
}

// select passes the chosen operand through unchanged: NaN, -0, denormals.
TEST_P(JitLogic, Select) {
    ir::Program p = make_program("select", {1, 1, 1}, {1, 1, 1});
    ir::Builder b(p);
    const ValueId x = b.input(0), y = b.input(1), z = b.input(2);
    b.output(0, b.ternary(Op::Select, b.binary(Op::Lt, x, y), x, y));
    b.output(1, b.ternary(Op::Select, b.binary(Op::Ne, x, x), z, x));  // NaN test
    b.output(2, b.ternary(Op::Select, b.unary(Op::Not, b.binary(Op::Ge, z, y)), z, x));
    const Lanes lanes = pooled_lanes(3, 72);
    const Checked r = check_program(p, config(), lanes, exactly);
    for (size_t i = 0; i < lanes.size(); ++i) {
        const float a = lanes.word(0)[i], c = lanes.word(1)[i], d = lanes.word(2)[i];
        ASSERT_EQ(bits(r.got[0][i]), bits(a < c ? a : c));
        ASSERT_EQ(std::isnan(r.got[1][i]), std::isnan(a) && std::isnan(d));
        if (!std::isnan(a)) {
            ASSERT_EQ(bits(r.got[1][i]), bits(a));
        }
    }
}

// Swizzles (permutation, repetition, extraction, broadcast, on bools too) and constructs (of floats
// and of bools), which must move components around without touching their bits.
TEST_P(JitLogic, SwizzleConstruct) {
    ir::Program p = make_program("tuples", {4, 1, 2}, {4, 4, 3, 2, 4, 1});
    ir::Builder b(p);
    const ValueId v = b.input(0), s = b.input(1), t = b.input(2);
    b.output(0, b.swizzle(v, {3, 1, 0, 2}));
    b.output(1, b.construct({b.swizzle(v, {0}), s, b.swizzle(t, {1, 0})}));
    b.output(2, b.broadcast(s, 3));
    const ValueId mask = b.binary(Op::Lt, v, b.broadcast(s, 4));
    b.output(3, b.ternary(Op::Select, b.swizzle(mask, {2, 0}), b.swizzle(v, {2, 0}), t));
    const ValueId wide =
        b.construct({b.binary(Op::Lt, b.swizzle(v, {0, 1}), t), b.binary(Op::Ge, b.swizzle(v, {2, 3}), t)});
    b.output(4, b.ternary(Op::Select, wide, b.swizzle(v, {0, 0, 1, 1}), b.construct({t, t})));
    b.output(5, b.swizzle(b.construct({t, s}), {2}));  // s
    const Lanes lanes = pooled_lanes(7, 73);
    const Checked r = check_program(p, config(), lanes, exactly);
    for (size_t i = 0; i < lanes.size(); ++i) {
        const std::vector<float> in = lanes.lane(i);
        const uint32_t expected0[] = {bits(in[3]), bits(in[1]), bits(in[0]), bits(in[2])};
        const uint32_t expected1[] = {bits(in[0]), bits(in[4]), bits(in[6]), bits(in[5])};
        for (int c = 0; c < 4; ++c) {
            ASSERT_EQ(bits(r.got[c][i]), expected0[c]) << "swizzle component " << c;
            ASSERT_EQ(bits(r.got[4 + c][i]), expected1[c]) << "construct component " << c;
        }
        for (int c = 0; c < 3; ++c) ASSERT_EQ(bits(r.got[8 + c][i]), bits(in[4])) << "broadcast";
        ASSERT_EQ(bits(r.got[17][i]), bits(in[4])) << "swizzle of a construct";
    }
}

}  // namespace
}  // namespace smash::test
