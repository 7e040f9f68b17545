// Tests for ir/passes/specialize_constants and ir::specialize: constant register blocks become
// immediates, optimize() folds what depended on them and unbinds the blocks.
#include <gtest/gtest.h>

#include <cstring>

#include "passes/specialize_constants.hpp"
#include "smash/ir/interpreter.hpp"
#include "smash/ir/link.hpp"
#include "smash/ir/passes.hpp"

using namespace smash::ir;

namespace {

// y = x * k + m, with k one register at 0 and m one register at 4.
Program scaled() {
    Program p;
    p.name = "scaled";
    p.inputs.push_back({"x", Semantic::Param, 1, false, 0});
    p.outputs.push_back({"y", Semantic::Param, 1, false, 0});
    p.uniforms.push_back({1, "k", MatrixForm::Plain, 0, 4});
    p.uniforms.push_back({2, "m", MatrixForm::Plain, 4, 1});
    Builder b(p);
    b.output(0, b.binary(Op::Add, b.binary(Op::Mul, b.input(0), b.uniform(0, 1)), b.uniform(4, 1)));
    return p;
}

int count(const Program& p, Op op) {
    int n = 0;
    for (const Inst& i : p.insts) n += i.op == op;
    return n;
}

double run(const Program& p, float x, const float* uniforms) {
    Interpreter in(p);
    uint32_t w;
    std::memcpy(&w, &x, 4);
    double out[1];
    in.run(&w, uniforms, out);
    return out[0];
}

}  // namespace

TEST(SpecializeConstants, BlocksBecomeImmediates) {
    Program p = scaled();
    EXPECT_TRUE(specialize_constants(p, {{0, {3.0f, 0, 0, 0}}}));
    EXPECT_EQ(count(p, Op::Uniform), 1) << "the block at 4 is not constant";
    optimize(p);
    ASSERT_EQ(p.uniforms.size(), 1u) << "the folded block is unbound";
    EXPECT_EQ(p.uniforms[0].name, "m");
    float uniforms[5] = {0, 0, 0, 0, 0};
    uniforms[p.uniforms[0].offset] = 0.5f;
    EXPECT_EQ(run(p, 2.0f, uniforms), 6.5);
}

TEST(SpecializeConstants, NoBlocksNoChange) {
    Program p = scaled();
    EXPECT_FALSE(specialize_constants(p, {}));
    EXPECT_EQ(count(p, Op::Uniform), 2);
}

TEST(Specialize, FoldsEveryBlockAndOptimizes) {
    const Program generic = scaled();
    const Program p = specialize(generic, {{0, {3.0f, 0, 0, 0}}, {4, {1.0f}}});
    EXPECT_EQ(count(p, Op::Uniform), 0);
    EXPECT_TRUE(p.uniforms.empty());
    EXPECT_EQ(run(p, 2.0f, nullptr), 7.0);
    EXPECT_EQ(count(generic, Op::Uniform), 2) << "a copy: the generic program stays";
}
