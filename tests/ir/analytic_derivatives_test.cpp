// ir::analytic_derivatives on random expressions: the chain rule's ddx/ddy (through swizzles,
// constructs, dot, division, sqrt, exp, log, sin, cos, pow, noise, length, normalize, lerp, and
// the kinked min, max, clamp, select, abs, floor, frac) against central differences of the same
// expression, both evaluated by the double-precision interpreter.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "smash/ir/ir.hpp"

using namespace smash::ir;

namespace {

// Builds the same random expression of three inputs into p: returns its f32x1 value.
ValueId random_expression(Builder& b, std::mt19937& rng, const std::vector<int>& widths) {
    std::vector<ValueId> pool;
    for (size_t k = 0; k < widths.size(); ++k) pool.push_back(b.input(int(k)));
    auto pick = [&] { return pool[std::uniform_int_distribution<size_t>(0, pool.size() - 1)(rng)]; };
    auto width = [&](ValueId v) { return int(b.type(v).width); };
    // v reshaped to n components: a broadcast of one component, or its first n (cycled).
    auto as_width = [&](ValueId v, int n) {
        if (width(v) == n) return v;
        std::vector<int> comps;
        const int start = std::uniform_int_distribution<int>(0, width(v) - 1)(rng);
        for (int c = 0; c < n; ++c) comps.push_back(width(v) == 1 ? 0 : (start + c) % width(v));
        return b.swizzle(v, comps);
    };
    auto constant = [&](int n) {
        std::uniform_real_distribution<float> d(-1.5f, 1.5f);
        return b.constant(Type::f32(n), {d(rng), d(rng), d(rng), d(rng)});
    };
    for (int step = 0; step < 8; ++step) {
        const ValueId a = pick();
        const int n = width(a);
        ValueId r;
        switch (std::uniform_int_distribution<int>(0, 20)(rng)) {
        case 9: r = b.unary(Op::Exp, b.binary(Op::Mul, a, b.constant(0.5f, n))); break;
        case 10: r = b.unary(Op::Exp2, b.binary(Op::Mul, a, b.constant(0.5f, n))); break;
        case 11:
            r = b.unary(rng() % 2 ? Op::Log : Op::Log2,
                        b.binary(Op::Add, b.binary(Op::Mul, a, a), b.constant(1.0f, n)));
            break;
        case 12: r = b.unary(rng() % 2 ? Op::Sin : Op::Cos, a); break;
        case 13:
            r = b.binary(Op::Pow, b.binary(Op::Add, b.binary(Op::Mul, a, a), b.constant(0.5f, n)), constant(n));
            break;
        // Kinks (min, max, clamp, select, abs, floor, frac): checks that straddle one are skipped.
        case 14: r = b.binary(rng() % 2 ? Op::Min : Op::Max, a, as_width(pick(), n)); break;
        case 15: r = b.ternary(Op::Clamp, a, b.constant(-0.5f, n), b.constant(0.7f, n)); break;
        case 16: r = b.ternary(Op::Select, b.binary(Op::Lt, a, as_width(pick(), n)), a, as_width(pick(), n)); break;
        case 17:
            r = b.unary(std::array{Op::Abs, Op::Floor, Op::Frac}[rng() % 3], b.binary(Op::Mul, a, b.constant(3.0f, n)));
            break;
        case 18: r = b.ternary(Op::Lerp, a, as_width(pick(), n), as_width(pick(), n)); break;
        case 19: r = b.unary(Op::Length, b.binary(Op::Add, a, constant(n))); break;
        case 20: r = b.unary(Op::Normalize, b.binary(Op::Add, a, b.constant(2.0f, n))); break;
        case 0: r = b.binary(Op::Add, a, as_width(pick(), n)); break;
        case 1: r = b.binary(Op::Sub, a, rng() % 2 ? as_width(pick(), n) : constant(n)); break;
        case 2: r = b.binary(Op::Mul, a, as_width(pick(), n)); break;
        case 3: {  // a / (c^2 + 1): a denominator away from 0
            const ValueId c = as_width(pick(), n);
            r = b.binary(Op::Div, a, b.binary(Op::Add, b.binary(Op::Mul, c, c), b.constant(1.0f, n)));
            break;
        }
        case 4: r = b.unary(Op::Sqrt, b.binary(Op::Add, b.binary(Op::Mul, a, a), b.constant(0.5f, n))); break;
        case 5: r = b.binary(Op::Dot, a, as_width(pick(), n)); break;
        case 6: {
            const ValueId c = pick();
            if (n + width(c) > 4) {
                r = b.unary(Op::Neg, a);
                break;
            }
            r = b.construct({a, c});
            break;
        }
        case 7: r = b.unary(Op::Noise, b.binary(Op::Mul, a, constant(n))); break;
        default: r = as_width(a, std::uniform_int_distribution<int>(1, 4)(rng)); break;
        }
        pool.push_back(r);
    }
    const ValueId last = pool.back();
    return width(last) == 1 ? last : b.binary(Op::Dot, last, constant(width(last)));
}

Program layout(const std::vector<int>& widths, int outputs) {
    Program p;
    p.name = "ad";
    p.depth = 1;
    int word = 0;
    for (size_t k = 0; k < widths.size(); ++k) {
        p.inputs.push_back({"x" + std::to_string(k), Semantic::Param, uint8_t(widths[k]), false, word});
        word += widths[k];
    }
    for (int k = 0; k < outputs; ++k) p.outputs.push_back({"y" + std::to_string(k), Semantic::Param, 1, false, k});
    return p;
}

double run1(const Program& p, const std::vector<float>& in, int output = 0) {
    std::vector<uint32_t> words(in.size());
    std::memcpy(words.data(), in.data(), in.size() * sizeof(float));
    std::vector<double> out(size_t(Interpreter(p).output_components()));
    Interpreter(p).run(words.data(), nullptr, out.data());
    return out[size_t(output)];
}

}  // namespace

TEST(AnalyticDerivatives, RandomExpressionsMatchCentralDifferences) {
    int checked = 0, kinked = 0;
    for (uint32_t seed = 1; seed <= 300; ++seed) {
        std::mt19937 shape(seed);
        const std::vector<int> widths = {1 + int(shape() % 4), 1 + int(shape() % 4), 1 + int(shape() % 4)};
        // The value alone, and the same expression's ddx and ddy.
        Program value = layout(widths, 1), derivs = layout(widths, 2);
        {
            std::mt19937 rng(seed * 7919);
            Builder b(value);
            b.output(0, random_expression(b, rng, widths));
        }
        {
            std::mt19937 rng(seed * 7919);
            Builder b(derivs);
            const ValueId e = random_expression(b, rng, widths);
            b.output(0, b.unary(Op::DerivX, e));
            b.output(1, b.unary(Op::DerivY, e));
        }
        ASSERT_TRUE(analytic_derivatives(derivs)) << "seed " << seed << "\n" << print(derivs);
        optimize(derivs);

        std::mt19937 rng(seed);
        std::uniform_real_distribution<float> x(-1.0f, 1.0f), d(-1.0f, 1.0f);
        const size_t words = size_t(value.input_words());
        std::vector<float> at(words), dir[2] = {std::vector<float>(words), std::vector<float>(words)};
        for (size_t w = 0; w < words; ++w) at[w] = x(rng), dir[0][w] = d(rng), dir[1][w] = d(rng);
        // The rewritten program's inputs: the originals, then each derivative slot's direction.
        std::vector<float> in = at;
        in.resize(size_t(derivs.input_words()));
        for (const Slot& s : derivs.inputs)
            if (s.derivative_of >= 0)
                for (int c = 0; c < s.width; ++c)
                    in[size_t(s.word + c)] =
                        dir[s.derivative_axis][size_t(derivs.inputs[size_t(s.derivative_of)].word + c)];
        for (int axis = 0; axis < 2; ++axis) {
            const double got = run1(derivs, in, axis);
            const float h = 0x1p-10f;
            std::vector<float> plus = at, minus = at;
            for (size_t w = 0; w < words; ++w) plus[w] = at[w] + h * dir[axis][w], minus[w] = at[w] - h * dir[axis][w];
            const double f0 = run1(value, at), fp = run1(value, plus), fm = run1(value, minus);
            const double fd = (fp - fm) / (2.0 * h), right = (fp - f0) / h, left = (f0 - fm) / h;
            // A kink (or jump) within the step: the one-sided slopes disagree; nothing to compare.
            if (!(std::fabs(right - left) <= 0.05 * (1 + std::fabs(fd)))) {
                ++kinked;
                continue;
            }
            EXPECT_NEAR(got, fd, 2e-3 * (1 + std::fabs(fd))) << "seed " << seed << " axis " << axis << "\n"
                                                             << print(derivs);
            ++checked;
        }
    }
    EXPECT_GT(checked, 540) << kinked << " checks straddled a kink";
}
