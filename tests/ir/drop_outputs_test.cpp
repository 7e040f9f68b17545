// Tests for ir/passes/drop_outputs: the remaining outputs close up in order, their statements
// follow them, and what only the dropped outputs needed goes with optimize().
#include <gtest/gtest.h>

#include <cstring>

#include "passes/drop_outputs.hpp"
#include "smash/ir/interpreter.hpp"
#include "smash/ir/passes.hpp"
#include "smash/ir/verify.hpp"

using namespace smash::ir;

namespace {

// One input x; outputs a = x * 2 (3 wide, word 0), b = sqrt(x) (1, word 3), c = x + 1 (2, word 4).
Program three_outputs() {
    Program p;
    p.name = "drop";
    p.inputs.push_back({"x", Semantic::Param, 1, false, 0});
    p.outputs.push_back({"a", Semantic::Param, 3, false, 0});
    p.outputs.push_back({"b", Semantic::Param, 1, false, 3});
    p.outputs.push_back({"c", Semantic::Param, 2, false, 4});
    Builder b(p);
    const ValueId x = b.input(0);
    b.output(0, b.broadcast(b.binary(Op::Mul, x, b.constant(2.0f)), 3));
    b.output(1, b.unary(Op::Sqrt, x));
    b.output(2, b.broadcast(b.binary(Op::Add, x, b.constant(1.0f)), 2));
    return p;
}

int count(const Program& p, Op op) {
    int n = 0;
    for (const Inst& i : p.insts) n += i.op == op;
    return n;
}

std::vector<double> run(const Program& p, float x) {
    Interpreter in(p);
    uint32_t w;
    std::memcpy(&w, &x, 4);
    std::vector<double> out(size_t(in.output_components()));
    in.run(&w, nullptr, out.data());
    return out;
}

}  // namespace

TEST(DropOutputs, RemainingOutputsCloseUpInOrder) {
    Program p = three_outputs();
    const std::vector<int> moved = drop_outputs(p, {3});
    EXPECT_EQ(moved, (std::vector<int>{0, 1, 2, -1, 3, 4}));
    ASSERT_EQ(p.outputs.size(), 2u);
    EXPECT_EQ(p.outputs[0].name, "a");
    EXPECT_EQ(p.outputs[0].word, 0);
    EXPECT_EQ(p.outputs[1].name, "c");
    EXPECT_EQ(p.outputs[1].word, 3);
    EXPECT_EQ(p.output_words(), 5);
    EXPECT_NO_THROW(verify(p));
    EXPECT_EQ(run(p, 4.0f), (std::vector<double>{8, 8, 8, 5, 5}));
}

TEST(DropOutputs, OptimizeRemovesWhatOnlyTheDroppedNeeded) {
    Program p = three_outputs();
    drop_outputs(p, {3});
    EXPECT_EQ(count(p, Op::Sqrt), 1) << "drop_outputs leaves dead code to optimize()";
    optimize(p);
    EXPECT_EQ(count(p, Op::Sqrt), 0);
    EXPECT_EQ(count(p, Op::Output), 2);
    EXPECT_EQ(run(p, 9.0f), (std::vector<double>{18, 18, 18, 10, 10}));
}

TEST(DropOutputs, FirstAndLast) {
    Program p = three_outputs();
    const std::vector<int> moved = drop_outputs(p, {0, 4});
    EXPECT_EQ(moved, (std::vector<int>{-1, -1, -1, 0, -1, -1}));
    ASSERT_EQ(p.outputs.size(), 1u);
    EXPECT_EQ(p.outputs[0].name, "b");
    EXPECT_EQ(p.outputs[0].word, 0);
    optimize(p);
    EXPECT_EQ(count(p, Op::Mul) + count(p, Op::Add), 0);
    EXPECT_EQ(run(p, 16.0f), (std::vector<double>{4}));
}

TEST(DropOutputs, NothingToDropChangesNothing) {
    Program p = three_outputs();
    const Program before = p;
    const std::vector<int> moved = drop_outputs(p, {});
    EXPECT_EQ(moved, (std::vector<int>{0, 1, 2, 3, 4, 5}));
    EXPECT_EQ(p.insts.size(), before.insts.size());
    EXPECT_EQ(run(p, 1.0f), run(before, 1.0f));
}
