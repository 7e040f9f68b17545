// Tests for ir::link_stages: the two programs a rasterizer runs from a vertex and a fragment
// program (specialised, derivatives, unread outputs dropped, optimised, verified).
#include <gtest/gtest.h>

#include <string>

#include "smash/error.hpp"
#include "smash/ir/link.hpp"

using namespace smash::ir;

namespace {

int count(const Program& p, Op op) {
    int n = 0;
    for (const Inst& i : p.insts) n += i.op == op;
    return n;
}

// Inputs position (4) and t (2); outputs colour = t.x * k (3, word 0, k a constant register
// block), uv = t (2, word 3), position (4, word 5).
Program vertex_program() {
    Program p;
    p.name = "vs";
    p.inputs.push_back({"P", Semantic::Point, 4, false, 0});
    p.inputs.push_back({"t", Semantic::TexCoord, 2, false, 4});
    p.outputs.push_back({"color", Semantic::Color, 3, false, 0});
    p.outputs.push_back({"uv", Semantic::TexCoord, 2, false, 3});
    p.outputs.push_back({"P", Semantic::Point, 4, false, 5});
    p.uniforms.push_back({7, "k", MatrixForm::Plain, 0, 1});
    Builder b(p);
    const ValueId t = b.input(1);
    b.output(0, b.broadcast(b.binary(Op::Mul, b.swizzle(t, {0}), b.uniform(0, 1)), 3));
    b.output(1, t);
    b.output(2, b.input(0));
    return p;
}

// Inputs colour (3), uv (2), depth (1), position (2, packed); outputs the colour (the colour
// input, or d/dx of uv.x when `derivative`), depth and position passed through.
Program fragment_program(bool derivative) {
    Program p;
    p.name = "fs";
    p.depth = 1;
    p.inputs.push_back({"color", Semantic::Color, 3, false, 0});
    p.inputs.push_back({"uv", Semantic::TexCoord, 2, false, 3});
    p.inputs.push_back({"depth", Semantic::Param, 1, false, 5});
    p.inputs.push_back({"pos", Semantic::Param, 2, true, 6});
    p.outputs.push_back({"color", Semantic::Color, 3, false, 0});
    p.outputs.push_back({"depth", Semantic::Param, 1, false, 3});
    p.outputs.push_back({"pos", Semantic::Param, 2, true, 4});
    Builder b(p);
    if (derivative) b.output(0, b.broadcast(b.unary(Op::DerivX, b.swizzle(b.input(1), {0})), 3));
    else b.output(0, b.input(0));
    b.output(1, b.input(2));
    b.output(2, b.input(3));
    return p;
}

}  // namespace

TEST(LinkStages, DropsUnreadVertexOutputsAndPassedThroughFragmentOutputs) {
    const LinkedStages l = link_stages(vertex_program(), fragment_program(false));
    ASSERT_EQ(l.vertex.outputs.size(), 2u) << "uv is read by no fragment word";
    EXPECT_EQ(l.vertex.outputs[0].name, "color");
    EXPECT_EQ(l.vertex.outputs[1].name, "P");
    EXPECT_EQ(l.vertex.outputs[1].word, 3);
    EXPECT_EQ(l.vertex_out_words, 7);
    EXPECT_EQ(l.skipped_words, 2);
    EXPECT_EQ(l.interp_words, 5);
    EXPECT_EQ(l.interp, (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(l.interp_src, (std::vector<int>{0, 1, 2}));
    EXPECT_EQ(l.depth_in, 5);
    EXPECT_EQ(l.pos_in, 6);
    EXPECT_TRUE(l.early_z);
    EXPECT_TRUE(l.pos_passthrough);
    EXPECT_FALSE(l.quads);
    // Depth and position pass through: the compositor takes them from the rasterizer.
    ASSERT_EQ(l.fragment.outputs.size(), 1u);
    EXPECT_EQ(l.color_out, 0);
    EXPECT_EQ(l.color_width, 3);
    EXPECT_EQ(l.depth_out, -1);
    EXPECT_EQ(l.pos_out, -1);
    EXPECT_EQ(count(l.fragment, Op::Output), 1);
}

TEST(LinkStages, TrimmedVertexProgramKeepsItsConstantsFolded) {
    LinkOptions o;
    o.vertex_constants = {{0, {0.5f}}};
    const LinkedStages l = link_stages(vertex_program(), fragment_program(false), o);
    ASSERT_EQ(l.skipped_words, 2) << "the vertex program is the trimmed one";
    EXPECT_EQ(count(l.vertex, Op::Uniform), 0);
    EXPECT_TRUE(l.vertex.uniforms.empty());
    EXPECT_EQ(l.vertex.uniform_words(), 0);
    // Without the constant, the trimmed program still reads it.
    const LinkedStages generic = link_stages(vertex_program(), fragment_program(false));
    EXPECT_EQ(count(generic.vertex, Op::Uniform), 1);
    EXPECT_EQ(generic.vertex.uniforms.size(), 1u);
}

TEST(LinkStages, AnalyticDerivativesOfInterpolatedInputs) {
    const LinkedStages l = link_stages(vertex_program(), fragment_program(true));
    EXPECT_FALSE(l.quads) << "no quads to shade";
    EXPECT_EQ(count(l.fragment, Op::DerivX), 0);
    // d/dx of uv (both words: the derivative input is uv's width), filled from uv's planes.
    ASSERT_EQ(l.derivatives.size(), 2u);
    for (size_t k = 0; k < 2; ++k) {
        const LinkedDerivative& d = l.derivatives[k];
        EXPECT_EQ(d.axis, 0);
        ASSERT_GE(d.attr, 0);
        ASSERT_LT(d.attr, int(l.interp.size()));
        EXPECT_EQ(l.interp[size_t(d.attr)], 3 + int(k));
        EXPECT_EQ(d.word, l.fragment.input_words() - 2 + int(k));
    }
    // The colour input is read by nobody now: dropped from the vertex program.
    EXPECT_EQ(l.vertex.outputs[0].name, "uv");
}

TEST(LinkStages, QuadDerivativesWhenAnalyticOnesAreOff) {
    LinkOptions o;
    o.analytic_derivatives = false;
    const LinkedStages l = link_stages(vertex_program(), fragment_program(true), o);
    EXPECT_TRUE(l.quads);
    EXPECT_TRUE(l.derivatives.empty());
    EXPECT_EQ(count(l.fragment, Op::DerivX), 1);
}

TEST(LinkStages, NamesTheShaderThatDoesNotFit) {
    Program vs = vertex_program();
    std::swap(vs.outputs[1], vs.outputs[2]);  // the position no longer last
    try {
        link_stages(vs, fragment_program(false));
        ADD_FAILURE() << "no smash::Error";
    } catch (const smash::Error& e) {
        EXPECT_NE(std::string(e.what()).find("vertex shader 'vs'"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("SmOutputPoint4f"), std::string::npos) << e.what();
    }
    Program fs = fragment_program(false);
    fs.inputs.pop_back();
    EXPECT_THROW(link_stages(vertex_program(), fs), smash::Error);
}
