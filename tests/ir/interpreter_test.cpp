// Tests for ir/interpreter.cpp: the oracle's own semantics on special values.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "smash/ir/interpreter.hpp"
#include "smash/ir/texture.hpp"

using smash::ir::eval_scalar;
using smash::ir::Op;

TEST(Interpreter, MinMaxAreMinimumNumberWithSignedZero) {
    const double nan = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(eval_scalar(Op::Min, nan, 2.0), 2.0);
    EXPECT_EQ(eval_scalar(Op::Min, 2.0, nan), 2.0);
    EXPECT_EQ(eval_scalar(Op::Max, nan, -1.0), -1.0);
    EXPECT_TRUE(std::signbit(eval_scalar(Op::Min, 0.0, -0.0)));
    EXPECT_TRUE(std::signbit(eval_scalar(Op::Min, -0.0, 0.0)));
    EXPECT_FALSE(std::signbit(eval_scalar(Op::Max, -0.0, 0.0)));
    EXPECT_FALSE(std::signbit(eval_scalar(Op::Max, 0.0, -0.0)));
    EXPECT_EQ(eval_scalar(Op::Clamp, nan, 0.0, 1.0), 0.0);
    EXPECT_EQ(eval_scalar(Op::Clamp, 0.5, 1.0, 0.0), 0.0);  // lo > hi gives hi
}

TEST(Interpreter, PowFollowsC99) {
    EXPECT_EQ(eval_scalar(Op::Pow, 0.0, 0.0), 1.0);
    EXPECT_EQ(eval_scalar(Op::Pow, 0.0, -1.0), INFINITY);
    EXPECT_EQ(eval_scalar(Op::Pow, -2.0, 3.0), -8.0);
    EXPECT_TRUE(std::isnan(eval_scalar(Op::Pow, -2.0, 0.5)));
    EXPECT_EQ(eval_scalar(Op::Pow, 1.0, INFINITY), 1.0);
    EXPECT_EQ(eval_scalar(Op::Pow, NAN, 0.0), 1.0);
}

TEST(Interpreter, FracStaysBelowOne) {
    EXPECT_LT(static_cast<float>(eval_scalar(Op::Frac, -1e-10)), 1.0f);
    EXPECT_EQ(eval_scalar(Op::Frac, -0.25), 0.75);
    EXPECT_TRUE(std::isnan(eval_scalar(Op::Frac, INFINITY)));
}

TEST(Interpreter, RsqrtSpecialValues) {
    EXPECT_EQ(eval_scalar(Op::Rsqrt, 0.0), INFINITY);
    EXPECT_EQ(eval_scalar(Op::Rsqrt, -0.0), -INFINITY);
    EXPECT_EQ(eval_scalar(Op::Rsqrt, INFINITY), 0.0);
    EXPECT_TRUE(std::isnan(eval_scalar(Op::Rsqrt, -1.0)));
}

// The reference noise gradient against central differences of the reference noise, 3D and 4D.
TEST(NoiseGradient, MatchesCentralDifferences) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> coord(-300, 300);
    for (int n : {1, 2, 3, 4}) {
        for (int trial = 0; trial < 2000; ++trial) {
            double p[4] = {0, 0, 0, 0}, g[4];
            for (int a = 0; a < n; ++a) p[a] = coord(rng);
            smash::ir::reference_noise_gradient(p, n, g);
            for (int a = 0; a < n; ++a) {
                const double h = 1e-6;
                double lo[4], hi[4];
                for (int k = 0; k < 4; ++k) lo[k] = hi[k] = p[k];
                lo[a] -= h, hi[a] += h;
                auto f = [n](const double* q) {
                    return n == 4 ? smash::ir::reference_noise4(q[0], q[1], q[2], q[3])
                                  : smash::ir::reference_noise(q[0], q[1], q[2]);
                };
                EXPECT_NEAR(g[a], (f(hi) - f(lo)) / (2 * h), 1e-6) << "n " << n << " axis " << a << " at " << p[0];
            }
        }
    }
}
