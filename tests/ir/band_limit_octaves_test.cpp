// Band-limited octaves: the interpreter's Op::Octave (the oracle), the weight's ends, the mean it
// fades to, and the passes band_limit_octaves and expand_octaves (ir/passes/band_limit_octaves.cpp).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "smash/ir/interpreter.hpp"
#include "smash/ir/ir.hpp"
#include "smash/ir/passes.hpp"
#include "smash/ir/texture.hpp"

using namespace smash::ir;

namespace {

constexpr double nan_d = std::numeric_limits<double>::quiet_NaN();
constexpr double inf_d = std::numeric_limits<double>::infinity();

// in0: a point of `n` components, in1: the weight, in2: the footprint; out0: the octave.
Program octave_program(int n, float frequency, bool absolute, bool limited, int depth = 1) {
    Program p;
    p.name = "octave";
    p.depth = depth;
    p.inputs.push_back({"p", Semantic::Point, uint8_t(n), false, 0});
    p.inputs.push_back({"alpha", Semantic::Param, 1, false, n});
    p.inputs.push_back({"footprint", Semantic::Param, 1, false, n + 1});
    p.outputs.push_back({"t", Semantic::Param, 1, false, 0});
    Builder b(p);
    Inst i;
    i.op = Op::Octave;
    i.type = Type::f32(1);
    i.nargs = limited ? 3 : 2;
    i.args = {b.input(0), b.input(1), limited ? b.input(2) : no_value, no_value};
    i.imm = {frequency, absolute ? 1.0f : 0.0f, absolute ? float(noise_abs_mean[n]) : 0.0f, 0};
    b.output(0, b.append(i));
    return p;
}

double run(const Program& p, const std::vector<float>& words) {
    std::vector<uint32_t> in(words.size());
    for (size_t k = 0; k < words.size(); ++k) in[k] = std::bit_cast<uint32_t>(words[k]);
    double out = 0;
    Interpreter(p).run(in.data(), nullptr, &out);
    return out;
}

TEST(OctaveWeight, FadesOverOneOctave) {
    EXPECT_EQ(octave_weight(0), 1);
    EXPECT_EQ(octave_weight(0.5), 1);  // the boundary keeps the whole octave
    EXPECT_EQ(octave_weight(1), 0);    // and the other drops it
    EXPECT_EQ(octave_weight(inf_d), 0);
    EXPECT_EQ(octave_weight(nan_d), 1);  // an unknown footprint: the plain sum
    EXPECT_EQ(octave_weight(-1), 1);
    EXPECT_DOUBLE_EQ(octave_weight(0.75), 0.5);
    double last = 1;
    for (double x = 0.5; x <= 1; x += 1.0 / 1024) {
        const double w = octave_weight(x);
        EXPECT_LE(w, last) << x;                                     // monotonic
        EXPECT_LE(std::abs(w - last), 1.5 * 2 / 1024 + 1e-12) << x;  // slope at most 3 (smoothstep's 1.5 on s = 2x - 1)
        last = w;
    }
}

// The constants Op::Octave fades to: the mean of |noise| over random points of one period.
TEST(OctaveWeight, MeanOfAbsoluteNoise) {
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> u(0, 256);
    const int samples = 400000;
    double sum[5] = {0, 0, 0, 0, 0};
    for (int i = 0; i < samples; ++i) {
        const double x = u(rng), y = u(rng), z = u(rng), w = u(rng);
        sum[1] += std::abs(reference_noise(x, 0, 0));
        sum[2] += std::abs(reference_noise(x, y, 0));
        sum[3] += std::abs(reference_noise(x, y, z));
        sum[4] += std::abs(reference_noise4(x, y, z, w));
    }
    for (int n = 1; n <= 4; ++n) EXPECT_NEAR(sum[n] / samples, noise_abs_mean[n], 1.5e-3) << n << " components";
}

TEST(OctaveInterpreter, BandLimitedSumAtTheEdges) {
    for (int n : {1, 3, 4})
        for (bool absolute : {true, false}) {
            const Program plain = octave_program(n, 4, absolute, false), limited = octave_program(n, 4, absolute, true);
            std::mt19937 rng(n);
            std::uniform_real_distribution<float> d(-20, 20);
            for (int k = 0; k < 200; ++k) {
                std::vector<float> words(size_t(n) + 2);
                for (int c = 0; c < n; ++c) words[size_t(c)] = d(rng);
                words[size_t(n)] = 0.7f;
                const double whole = run(plain, words);
                auto with = [&](float footprint) {
                    words[size_t(n) + 1] = footprint;
                    return run(limited, words);
                };
                const double faded = double(0.7f) * (absolute ? double(float(noise_abs_mean[n])) : 0.0);
                EXPECT_EQ(with(0), whole) << "footprint 0: the whole octave";
                EXPECT_EQ(with(0.125f), whole) << "x = 1/2 exactly: still whole";
                EXPECT_EQ(with(0.25f), faded) << "x = 1 exactly: faded out";
                EXPECT_EQ(with(1e30f), faded);
                EXPECT_EQ(with(std::numeric_limits<float>::infinity()), faded);
                EXPECT_EQ(with(std::numeric_limits<float>::quiet_NaN()), whole) << "NaN: the plain sum";
                const double half = with(0.1875f);  // x = 3/4: weight 1/2
                EXPECT_NEAR(half, 0.5 * whole + 0.5 * faded, 1e-15);
            }
        }
}

// A turbulence-like program: octaves of an interpolated point, one under control flow.
Program turbulence_program(bool under_if) {
    Program p;
    p.name = "turb";
    p.depth = 1;
    p.inputs.push_back({"x", Semantic::Point, 3, false, 0});
    p.outputs.push_back({"t", Semantic::Param, 1, false, 0});
    p.uniforms.push_back({1, "alpha", MatrixForm::Plain, 0, 3});
    Builder b(p);
    const ValueId x = b.input(0);
    auto octave = [&](float f, int reg) {
        Inst i;
        i.op = Op::Octave;
        i.type = Type::f32(1);
        i.nargs = 2;
        i.args = {x, b.uniform(reg, 1), no_value, no_value};
        i.imm = {f, 1, float(noise_abs_mean[3]), 0};
        return b.append(i);
    };
    ValueId sum = b.binary(Op::Add, octave(1, 0), octave(2, 1));
    if (under_if) {
        const int var = b.variable(Type::f32(1));
        b.store(var, sum);
        b.marker(Op::If, b.binary(Op::Gt, sum, b.constant(0.5f)));
        b.store(var, b.binary(Op::Add, sum, octave(4, 2)));
        b.marker(Op::EndIf);
        sum = b.load(var);
    } else {
        sum = b.binary(Op::Add, sum, octave(4, 2));
    }
    b.output(0, sum);
    return p;
}

int count(const Program& p, Op op, int nargs) {
    int k = 0;
    for (const Inst& i : p.insts) k += i.op == op && i.nargs == nargs;
    return k;
}

TEST(BandLimitOctaves, GivesTopLevelOctavesTheFootprint) {
    Program p = turbulence_program(false);
    ASSERT_TRUE(band_limit_octaves(p));
    verify(p);
    EXPECT_EQ(count(p, Op::Octave, 3), 2) << "frequencies 2 and 4";
    EXPECT_EQ(count(p, Op::Octave, 2), 1) << "the first octave stays whole";
    EXPECT_EQ(count(p, Op::DerivX, 1), 1) << "one footprint for the point, shared";
    EXPECT_FALSE(band_limit_octaves(p)) << "a second run changes nothing";
    // The derivatives become inputs; the octaves' own derivatives are octave_grad.
    ASSERT_TRUE(analytic_derivatives(p));
    optimize(p);
    EXPECT_EQ(count(p, Op::DerivX, 1), 0);
    int derivative_inputs = 0;
    for (const Slot& s : p.inputs) derivative_inputs += s.derivative_of >= 0;
    EXPECT_EQ(derivative_inputs, 2);
}

TEST(BandLimitOctaves, LeavesOctavesUnderControlFlowAndOptedOutPrograms) {
    Program p = turbulence_program(true);
    ASSERT_TRUE(band_limit_octaves(p));
    verify(p);
    EXPECT_EQ(count(p, Op::Octave, 3), 1) << "only the top-level octave of frequency 2";
    Program off = turbulence_program(false);
    off.band_limit = false;
    EXPECT_FALSE(band_limit_octaves(off));
    EXPECT_EQ(count(off, Op::Octave, 3), 0);
}

// An octave of a point analytic derivatives cannot follow (a packed pixel position) is left
// whole: band limiting must not turn a program without derivatives into one with quads.
TEST(BandLimitOctaves, LeavesPointsWithoutAnalyticDerivatives) {
    Program p;
    p.name = "pos";
    p.depth = 1;
    p.inputs.push_back({"pos", Semantic::Param, 2, true, 0});
    p.outputs.push_back({"t", Semantic::Param, 1, false, 0});
    Builder b(p);
    Inst i;
    i.op = Op::Octave;
    i.type = Type::f32(1);
    i.nargs = 2;
    i.args = {b.input(0), b.constant(0.5f), no_value, no_value};
    i.imm = {8, 1, float(noise_abs_mean[2]), 0};
    b.output(0, b.append(i));
    EXPECT_FALSE(band_limit_octaves(p));
}

TEST(ExpandOctaves, WritesThePlainOps) {
    Program p = octave_program(3, 8, true, false);
    Program q = p;
    ASSERT_TRUE(expand_octaves(q));
    verify(q);
    EXPECT_EQ(count(q, Op::Octave, 2), 0);
    EXPECT_EQ(count(q, Op::Noise, 1), 1);
    EXPECT_EQ(count(q, Op::Abs, 1), 1);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> d(-30, 30);
    for (int k = 0; k < 100; ++k) {
        const std::vector<float> words = {d(rng), d(rng), d(rng), d(rng), 0.0f};
        EXPECT_EQ(run(p, words), run(q, words));
    }
    Program limited = octave_program(3, 8, true, true);
    EXPECT_FALSE(expand_octaves(limited)) << "a band-limited octave stays an op";
}

}  // namespace
