// Control flow: every keyword, nested, JIT (every width) against the interpreter under mixed lane
// divergence; break/continue; the iteration limit; malformed keyword sequences.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <random>

#include <smash/ir/ir.hpp>
#include <smash/smash.hpp>

using namespace smash;

namespace {

// Input patterns that decide branch conditions: every lane true, every lane false, alternating,
// random.
enum class Pattern { AllTrue, AllFalse, Alternating, Random };

// Runs `s` (inputs: Param1f words) on n lanes at every width, in SoA and with a partial lane mask,
// and compares every output word with the interpreter. The bodies use only a few correctly
// rounded ops on values of magnitude <= 100, so float and double agree to 2^-18 absolute (a
// taken-wrong branch is off by far more); inactive lanes must keep their old outputs exactly.
// `gen(lane, word)` makes the inputs.
void expect_matches_interpreter(const SmShader& s, const std::function<float(int, int)>& gen, int n = 203) {
    const ir::Program& p = s.program();
    const int iw = p.input_words(), ow = p.output_words();
    std::vector<std::vector<float>> in(iw, std::vector<float>(n));
    for (int l = 0; l < n; ++l)
        for (int k = 0; k < iw; ++k) in[k][l] = gen(l, k);
    ir::Interpreter oracle(p);
    std::vector<std::vector<uint32_t>> ref(ow, std::vector<uint32_t>(n));
    std::vector<uint32_t> packet(iw), result(ow);
    uint64_t ref_hits = 0;
    for (int l = 0; l < n; ++l) {
        for (int k = 0; k < iw; ++k) std::memcpy(&packet[k], &in[k][l], 4);
        ref_hits += oracle.run_packet(packet.data(), nullptr, result.data());
        for (int k = 0; k < ow; ++k) ref[k][l] = result[k];
    }
    for (int width : {4, 8, 16}) {
        if (!jit::width_supported(width)) continue;
        ShaderKernel k = s.compile({width});
        std::vector<std::vector<float>> out(ow, std::vector<float>(n, -7.0f));
        std::vector<const float*> ip;
        std::vector<float*> op;
        for (auto& a : in) ip.push_back(a.data());
        for (auto& a : out) op.push_back(a.data());
        // Every third lane inactive: those keep their old outputs.
        std::vector<uint32_t> mask((n + 31) / 32, 0);
        for (int l = 0; l < n; ++l)
            if (l % 3) mask[l / 32] |= 1u << (l % 32);
        const uint64_t hits = k.run(ip.data(), op.data(), n, nullptr, mask.data());
        for (int l = 0; l < n; ++l) {
            for (int w = 0; w < ow; ++w) {
                const float want = l % 3 ? std::bit_cast<float>(ref[w][l]) : -7.0f;
                ASSERT_NEAR(out[w][l], want, l % 3 ? 0x1p-18 * std::max(1.0f, std::abs(want)) : 0.0)
                    << s.name() << " width " << width << " lane " << l << " word " << w;
            }
        }
        if (ref_hits == 0) {
            EXPECT_EQ(hits, 0u);
        }
    }
}

float pattern_value(Pattern pat, int lane, std::mt19937& rng) {
    switch (pat) {
    case Pattern::AllTrue: return 1.0f;
    case Pattern::AllFalse: return -1.0f;
    case Pattern::Alternating: return lane % 2 ? 1.0f : -1.0f;
    default: return std::uniform_real_distribution<float>(-1, 1)(rng);
    }
}

}  // namespace

class ControlFlow : public ::testing::TestWithParam<Pattern> {};

TEST_P(ControlFlow, IfElseIfElseNestedThreeDeep) {
    SmShader s = SmBeginShader(0, "if3");
    {
        SmInputParam1f a, b, c;
        SmOutputParam1f o, p;
        o = 100.0;
        // clang-format off
        SmIF(a > 0); {
            o = a * 2.0;
            SmIF(b > 0); {
                o += b;
                SmIF(c > 0); {
                    o = o * c;
                    p = 1.0;
                } SmELSE(); {
                    p = 2.0;
                } SmENDIF();
            } SmELSEIF(c > 0.5); {
                o -= c;
            } SmELSEIF(c > 0); {
                o = -o;
            } SmELSE(); {
                p = 3.0;
            } SmENDIF();
        } SmELSE(); {
            p = o + a;
        } SmENDIF();
        // clang-format on
    }
    SmEndShader();
    std::mt19937 rng(11);
    const Pattern pat = GetParam();
    expect_matches_interpreter(s, [&](int lane, int word) {
        return word == 0 ? pattern_value(pat, lane, rng) : pattern_value(Pattern::Random, lane, rng);
    });
}

TEST_P(ControlFlow, WhileDoUntilForNested) {
    SmShader s = SmBeginShader(0, "loops3");
    {
        SmInputParam1f a, b;
        SmOutputParam1f sum, count;
        SmRegParam1f i, j, k;
        i = 0.0;
        // clang-format off
        SmWHILE(i < floor(abs(a) * 5.0)); {
            j = 0.0;
            SmDO(); {
                SM_FOR(k = 0.0, k < 3.0 + floor(b * 2.0), k += 1.0)
                    sum += i * j + k;
                    count += 1.0;
                SM_ENDFOR
                j += 1.0;
            } SmUNTIL(j >= 2.0);
            i += 1.0;
        } SmENDWHILE();
        // clang-format on
    }
    SmEndShader();
    std::mt19937 rng(12);
    const Pattern pat = GetParam();
    expect_matches_interpreter(s, [&](int lane, int word) {
        return word == 0 ? pattern_value(pat, lane, rng) : std::uniform_real_distribution<float>(0, 1)(rng);
    });
}

TEST_P(ControlFlow, BreakAndContinue) {
    SmShader s = SmBeginShader(0, "breaks");
    {
        SmInputParam1f a;
        SmOutputParam1f odd_sum, last;
        SmRegParam1f i;
        SM_FOR(i = 0.0, i < 20.0, i += 1.0)
            SM_IF(i > 10.0 + a * 8.0)
                SM_BREAK
            SM_ENDIF
            SM_IF(frac(i * 0.5) == 0.0)
                SM_CONTINUE
            SM_ENDIF
            odd_sum += i;
            last = i;
        SM_ENDFOR
    }
    SmEndShader();
    std::mt19937 rng(13);
    const Pattern pat = GetParam();
    expect_matches_interpreter(s, [&](int lane, int) { return pattern_value(pat, lane, rng); });
}

INSTANTIATE_TEST_SUITE_P(Divergence, ControlFlow,
                         ::testing::Values(Pattern::AllTrue, Pattern::AllFalse, Pattern::Alternating, Pattern::Random));

TEST(ControlFlow, MandelbrotEscapeTime) {
    SmShader s = SmBeginShader(0, "mandelbrot");
    {
        SmInputParam2f c;
        SmOutputParam1f iterations;
        SmRegParam2f z = c;
        SmRegParam1f n = 0.0;
        // clang-format off
        SmWHILE(n < 200.0 && (z | z) < 4.0); {
            z = SmParam2f(z.x() * z.x() - z.y() * z.y(), 2.0 * z.x() * z.y()) + c;
            n += 1.0;
        } SmENDWHILE();
        // clang-format on
        iterations = n;
    }
    SmEndShader();
    // A 16x16 grid over the set: lanes escape after very different iteration counts.
    expect_matches_interpreter(
        s,
        [](int lane, int word) {
            return word == 0 ? -2.0f + 2.5f * (lane % 16) / 15.0f : -1.25f + 2.5f * (lane / 16) / 15.0f;
        },
        256);
    // Inside the set the full 200 iterations run; far outside, none.
    ShaderKernel k = s.compile();
    float cx[] = {0.0f, 2.0f}, cy[] = {0.0f, 2.0f}, it[2];
    const float* in[] = {cx, cy};
    float* out[] = {it};
    k.run(in, out, 2, nullptr);
    EXPECT_EQ(it[0], 200.0f);
    EXPECT_EQ(it[1], 0.0f);  // z starts at c, already outside
}

TEST(ControlFlow, AnExpressionSharedByBodyAndIncrementIsNotReusedAcrossTheLatch) {
    // Found by the fuzzer: `step` lowered in the body after a continue must not serve the
    // increment, which lanes that continued reach without running the body.
    SmShader s = SmBeginShader(0, "latch_scope");
    {
        SmInputParam1f a;
        SmOutputParam1f sum;
        SmRegParam1f i;
        auto step = a * 0.0 + 1.0;
        SM_FOR(i = 0.0, i < 6.0, i += step)
            SM_IF(i < 2.0)
                SM_CONTINUE
            SM_ENDIF
            sum += step;
        SM_ENDFOR
    }
    SmEndShader();
    expect_matches_interpreter(
        s, [](int, int) { return 1.0f; }, 37);
    float a[] = {1.0f}, sum[1];
    const float* in[] = {a};
    float* out[] = {sum};
    EXPECT_EQ(s.compile().run(in, out, 1, nullptr), 0u);
    EXPECT_EQ(sum[0], 4.0f);  // i = 2, 3, 4, 5
}

TEST(ControlFlow, UniformConditionsAndSelect) {
    SmAttributeParam1f mode("mode");
    mode = 1.0f;
    SmShader s = SmBeginShader(0, "uniform_if");
    {
        SmInputParam1f x;
        SmOutputParam1f o;
        // clang-format off
        SmIF(mode > 0.5); {
            o = cond(x > 0, x, -x);
        } SmELSE(); {
            o = select(x > 0, 1.0, 2.0);
        } SmENDIF();
        // clang-format on
    }
    SmEndShader();
    ShaderKernel k = s.compile();
    float x[] = {-3, 4}, o[2];
    const float* in[] = {x};
    float* out[] = {o};
    UniformSnapshot u = k.uniforms();
    k.run(in, out, 2, u.data());
    EXPECT_EQ(o[0], 3.0f);
    EXPECT_EQ(o[1], 4.0f);
    mode = 0.0f;
    u = k.uniforms();
    k.run(in, out, 2, u.data());
    EXPECT_EQ(o[0], 2.0f);
    EXPECT_EQ(o[1], 1.0f);
}

TEST(ControlFlow, IterationLimitIsReportedNotAHang) {
    SmShader s = SmBeginShader(0, "runaway");
    {
        SmInputParam1f x;
        SmOutputParam1f o;
        SmRegParam1f i = 0.0;
        // clang-format off
        SmWHILE(x > 0); {  // never ends where x > 0
            i += 1.0;
        } SmENDWHILE();
        // clang-format on
        o = i;
    }
    SmEndShader();
    s.set_loop_limit(1000);
    ShaderKernel k = s.compile();
    std::vector<float> x(37), o(37);
    for (int l = 0; l < 37; ++l) x[l] = l % 2 ? 1.0f : -1.0f;
    const float* in[] = {x.data()};
    float* out[] = {o.data()};
    EXPECT_EQ(k.run(in, out, 37, nullptr), 18u);  // the 18 odd lanes hit the limit
    EXPECT_EQ(o[1], 1000.0f);
    EXPECT_EQ(o[0], 0.0f);
    const uint32_t word = std::bit_cast<uint32_t>(1.0f);
    uint32_t result;
    EXPECT_EQ(ir::Interpreter(s.program()).run_packet(&word, nullptr, &result), 1);
    EXPECT_EQ(std::bit_cast<float>(result), 1000.0f);
}

TEST(ControlFlow, HostLoopsStillUnroll) {
    SmShader s = SmBeginShader(0, "unrolled");
    {
        SmInputParam1f x;
        SmOutputParam1f o;
        for (int m = 0; m < 4; ++m) o += x * static_cast<double>(m);
    }
    SmEndShader();
    EXPECT_FALSE(s.program().has_control_flow());
}

namespace {

void expect_parse_error(const std::function<void()>& body, std::initializer_list<const char*> fragments) {
    SmBeginShader(0, "bad");
    try {
        SmInputParam1f x;
        SmOutputParam1f o;
        body();
        SmEndShader();
        ADD_FAILURE() << "no error";
    } catch (const Error& e) {
        const std::string m = e.what();
        EXPECT_NE(m.find("bad"), std::string::npos) << m;
        for (const char* f : fragments) EXPECT_NE(m.find(f), std::string::npos) << m;
    }
}

}  // namespace

TEST(ControlFlowErrors, MalformedKeywordSequences) {
    SmInputParam1f* none = nullptr;
    (void)none;
    expect_parse_error([] { SmELSE(); }, {"SmELSE", "statement 0", "without a matching"});
    expect_parse_error([] { SmENDIF(); }, {"SmENDIF", "without a matching"});
    expect_parse_error(
        [] {
            SmRegParam1f r;
            SmIF(r > 0);
            SmENDWHILE();
        },
        {"SmENDWHILE", "inside an SmIF", "SmENDIF()", "statement 1"});
    expect_parse_error(
        [] {
            SmRegParam1f r;
            SmWHILE(r > 0);
            r = 1.0;
        },
        {"still open", "SmWHILE", "SmENDWHILE()"});
    expect_parse_error(
        [] {
            SmRegParam1f r;
            SmIF(r > 0);
            SmELSE();
            SmELSEIF(r < 0);
            SmENDIF();
        },
        {"SmELSEIF", "after SmELSE"});
    expect_parse_error([] { SmBREAK(); }, {"SmBREAK", "outside a loop"});
    expect_parse_error([] { SmENDFOR(); }, {"SmENDFOR", "without a matching"});
    expect_parse_error([] { SmUNTIL(SmParam1f(1.0) > 0); }, {"SmUNTIL", "without a matching"});
}
