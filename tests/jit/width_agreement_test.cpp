// Accurate-tier kernels give the same bits at every SIMD width the host runs, and interpreted
// (jit::Optimization::Interpret) as compiled: each op compiled for 4, 8 and 16 lanes a step, and
// interpreted at each width the interpreter runs, runs on the same lanes (whole ranges swept by
// bit pattern, denormals, huge arguments, edge values, random operands), and every output of every
// lane is compared bit for bit, signs of zero and NaN payloads included. The frames of
// tests/scenes/width_test.cpp and optimization_test.cpp are identical across widths and tiers only
// if every op here is; random programs of the differential fuzzer (fuzz.hpp) are compared the same
// way.
#include <smash/ir/ir.hpp>
#include <smash/smash.hpp>

#include <algorithm>
#include <cstring>
#include <functional>
#include <random>

#include "fuzz.hpp"
#include "op_harness.hpp"

namespace smash::test {
namespace {

using ir::Op;
using Outputs = std::vector<std::vector<float>>;

// The kernels compared: Full at every width the host runs, then interpreted at each width the
// interpreter runs here.
std::vector<jit::Options> variants() {
    std::vector<jit::Options> v;
    for (int width : {4, 8, 16})
        if (jit::width_supported(width)) v.push_back({.width = width, .optimization = jit::Optimization::Full});
    for (int width : {4, 8, 16})
        if (jit::width_supported(width) && jit::interpreted_width(width))
            v.push_back({.width = width, .optimization = jit::Optimization::Interpret});
    return v;
}

std::string name(const jit::Options& o) {
    return std::to_string(o.width) + (o.optimization == jit::Optimization::Interpret ? " lanes interpreted" : " lanes");
}

class WidthAgreement : public testing::Test {
protected:
    void SetUp() override {
        if (variants().size() < 2)
            GTEST_SKIP() << jit::host_cpu() << " runs one SIMD width only, and no interpreter: nothing to compare";
    }
};

// Runs `run(variant)` for every variant and compares each output word, lane by lane, with the
// first's (the narrowest width, compiled). `operands(lane)` describes a lane's inputs for a failure
// message.
void expect_same_bits(const std::string& label, const std::function<Outputs(const jit::Options&)>& run,
                      const std::function<std::string(size_t)>& operands) {
    const std::vector<jit::Options> widths = variants();
    const Outputs first = run(widths[0]);
    ASSERT_FALSE(first.empty()) << label;
    const size_t lanes = first[0].size();
    EXPECT_GT(lanes, 0u) << label;
    for (size_t k = 1; k < widths.size(); ++k) {
        const Outputs other = run(widths[k]);
        ASSERT_EQ(other.size(), first.size()) << label;
        size_t differ = 0;
        for (size_t w = 0; w < first.size(); ++w) {
            ASSERT_EQ(other[w].size(), lanes) << label;
            for (size_t i = 0; i < lanes; ++i) {
                if (bits(first[w][i]) == bits(other[w][i])) continue;
                if (++differ <= 6)
                    ADD_FAILURE() << label << ", output word " << w << ", lane " << i << operands(i) << "\n    "
                                  << name(widths[0]) << ": " << describe(first[w][i]) << "\n    " << name(widths[k])
                                  << ": " << describe(other[w][i]);
            }
        }
        EXPECT_EQ(differ, 0u) << label << ": " << differ << " of " << lanes * first.size() << " results differ between "
                              << name(widths[0]) << " and " << name(widths[k]);
        std::printf("[   widths ] %-30s %9zu lanes: %zu results differ between %s and %s\n", label.c_str(), lanes,
                    differ, name(widths[0]).c_str(), name(widths[k]).c_str());
    }
}

// An IR program (accurate tier, optimised) at each width on `lanes`.
void expect_program_agrees(ir::Program p, const Lanes& lanes, const std::string& label = "") {
    p.tier = ir::Tier::Accurate;
    ir::optimize(p);
    expect_same_bits(
        label.empty() ? p.name : label, [&](const jit::Options& o) { return run_kernel(*jit::compile(p, o), lanes); },
        [&](size_t i) {
            std::string s;
            for (float a : lanes.lane(i)) s += "\n    operand " + describe(a);
            return s;
        });
}

// ---- Operands. ----

// One operand: every 2^shift-th bit pattern of the 2^32 (each at a pseudo-random offset inside its
// stride, so that low mantissa bits vary), then the edge values and random bit patterns.
Lanes sweep_one(int shift, uint64_t seed) {
    Random rng(seed);
    Lanes lanes = grid(edge_values(), 1);
    const uint64_t count = uint64_t(1) << (32 - shift);
    for (uint64_t i = 0; i < count; ++i) {
        const uint32_t offset = static_cast<uint32_t>(rng.integer(0, (1 << shift) - 1));
        lanes.add({from_bits(static_cast<uint32_t>(i << shift) | offset)});
    }
    for (int i = 0; i < 10007; ++i) lanes.add({rng.any_bits()});
    return lanes;
}

// A value from every part of the float range: any bit pattern, any binade (denormals included),
// near 1, small integers, edge values.
float mixed_value(Random& rng) {
    switch (rng.integer(0, 5)) {
    case 0: return rng.any_bits();
    case 1: return rng.log_uniform(-149, 127);
    case 2: return static_cast<float>(rng.uniform(-4, 4));
    case 3: return static_cast<float>(rng.integer(-64, 64));
    case 4: return rng.pick(edge_values());
    default: return rng.log_uniform(-40, 40);
    }
}

// `words` input words: the grid of edge values (up to 3 words), then `count` lanes of mixed values.
Lanes mixed_lanes(int words, size_t count, uint64_t seed, bool with_grid) {
    Random rng(seed);
    Lanes lanes = with_grid && words <= 3 ? grid(edge_values(), words) : Lanes(words);
    std::vector<float> lane(words);
    for (size_t i = 0; i < count; ++i) {
        for (float& v : lane) v = mixed_value(rng);
        lanes.add(lane);
    }
    return lanes;
}

// pow's operands: bases of random bit patterns with exponents that put y log2|x| anywhere from
// total underflow through denormal results to overflow, negative bases with integer exponents, and
// bases near 1 with large exponents.
Lanes pow_lanes(size_t count, uint64_t seed) {
    Random rng(seed);
    Lanes lanes = grid(edge_values(), 2);
    for (size_t i = 0; i < count; ++i) {
        const float x = rng.bits_in(0x1p-149f, max_f);
        switch (i % 5) {
        case 0: lanes.add({x, static_cast<float>(rng.uniform(-160, 140) / std::log2(x))}); break;
        case 1: lanes.add({-x, static_cast<float>(rng.integer(-300, 300))}); break;
        case 2:
            lanes.add({static_cast<float>(1 + rng.uniform(-1e-3, 1e-3)), static_cast<float>(rng.uniform(-1e5, 1e5))});
            break;
        case 3: lanes.add({rng.any_bits(), rng.any_bits()}); break;
        default: lanes.add({static_cast<float>(rng.uniform(0, 10)), static_cast<float>(rng.uniform(-40, 40))});
        }
    }
    return lanes;
}

// ---- Elementwise ops. ----

// The same lanes in a random order: each lane beside neighbours of any magnitude, so that a
// library routine choosing its method for a whole vector at once (SLEEF's sin, cos and tan reduce
// differently when one lane is large) shows as a difference between widths.
Lanes shuffled(const Lanes& in, uint64_t seed) {
    std::vector<size_t> order(in.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::shuffle(order.begin(), order.end(), std::mt19937_64(seed));
    Lanes out(in.word_count());
    for (size_t i : order) out.add(in.lane(i));
    return out;
}

TEST_F(WidthAgreement, UnaryOpsOverEvery1024thFloat) {
    const Lanes lanes = sweep_one(10, 41);
    const Lanes mixed = shuffled(lanes, 42);
    for (Op op : {Op::Neg, Op::Abs, Op::Floor, Op::Frac, Op::Sqrt, Op::Rsqrt, Op::Exp, Op::Exp2, Op::Log, Op::Log2,
                  Op::Sin, Op::Cos, Op::Tan}) {
        expect_program_agrees(elementwise_program(op), lanes);
        expect_program_agrees(elementwise_program(op), mixed, std::string(ir::op_name(op)) + ", shuffled");
    }
}

// sin, cos, tan, exp, exp2, log, log2 call SLEEF: its 4-, 8- and 16-lane builds must agree on every
// argument, so every float is tried in parts of 2^28 (a denser sweep than the one above, over
// the arguments whose results are neither constant nor special: |x| < 2^28 for sin, cos and tan,
// [-151, 129] for the exponentials, all positive floats for the logarithms).
TEST_F(WidthAgreement, SleefFunctionsOverDenseRanges) {
    Random rng(47);
    auto range = [&](float lo, float hi, size_t count) {
        Lanes lanes(1);
        for (size_t i = 0; i < count; ++i) lanes.add({rng.bits_in(lo, hi, false)});
        return lanes;
    };
    constexpr size_t n = size_t(1) << 22;
    const Lanes trig = range(0.0f, 0x1p28f, n), exps = range(0.0f, 151.0f, n), logs = range(0.0f, max_f, n);
    for (Op op : {Op::Sin, Op::Cos, Op::Tan})
        expect_program_agrees(elementwise_program(op), trig, std::string(ir::op_name(op)) + " |x| < 2^28");
    for (Op op : {Op::Exp, Op::Exp2})
        expect_program_agrees(elementwise_program(op), exps, std::string(ir::op_name(op)) + " |x| < 151");
    Lanes positive(1);
    for (size_t i = 0; i < logs.size(); ++i) positive.add({std::fabs(logs.word(0)[i])});
    for (Op op : {Op::Log, Op::Log2})
        expect_program_agrees(elementwise_program(op), positive, std::string(ir::op_name(op)) + " x > 0");
}

TEST_F(WidthAgreement, BinaryAndTernaryOps) {
    const Lanes two = mixed_lanes(2, size_t(1) << 20, 43, true);
    for (Op op : {Op::Add, Op::Sub, Op::Mul, Op::Div, Op::Min, Op::Max, Op::Pow})
        expect_program_agrees(elementwise_program(op), two);
    expect_program_agrees(elementwise_program(Op::Pow), pow_lanes(size_t(1) << 20, 44), "pow, ranged");
    const Lanes three = mixed_lanes(3, size_t(1) << 20, 45, true);
    for (Op op : {Op::Clamp, Op::Lerp}) expect_program_agrees(elementwise_program(op), three);
}

// pow with a constant exponent: repeated squaring in double for integers up to 64, SLEEF otherwise.
TEST_F(WidthAgreement, PowWithConstantExponents) {
    const Lanes lanes = sweep_one(12, 46);
    for (float e : {2.0f, 5.0f, 40.0f, -3.0f, 64.0f, 0.5f, 2.4f, -1.5f, 100.0f}) {
        ir::Program p = make_program("pow_const", {1}, {1});
        ir::Builder b(p);
        b.output(0, b.binary(Op::Pow, b.input(0), b.constant(e)));
        expect_program_agrees(p, lanes, "pow(x, " + std::to_string(e) + ")");
    }
}

// Comparisons, logic and select, through a select of the operands.
TEST_F(WidthAgreement, ComparisonsAndSelect) {
    const Lanes lanes = mixed_lanes(2, size_t(1) << 18, 48, true);
    for (Op op : {Op::Lt, Op::Le, Op::Gt, Op::Ge, Op::Eq, Op::Ne}) {
        ir::Program p = make_program(std::string("select_") + std::string(ir::op_name(op)), {1, 1}, {1});
        ir::Builder b(p);
        const ir::ValueId x = b.input(0), y = b.input(1);
        const ir::ValueId c = b.binary(op, x, y);
        const ir::ValueId d = b.binary(Op::Or, b.unary(Op::Not, c), b.binary(Op::Lt, x, b.constant(0.0f)));
        b.output(0, b.ternary(Op::Select, b.binary(Op::And, c, d), x, b.binary(Op::Sub, y, x)));
        expect_program_agrees(p, lanes);
    }
}

// ---- Geometry: dot, cross, length, normalize and the cosine of two normalizes. ----

TEST_F(WidthAgreement, GeometryOps) {
    for (int n = 2; n <= 4; ++n) {
        const Lanes one = mixed_lanes(n, size_t(1) << 19, 50 + n, false);
        const Lanes two = mixed_lanes(2 * n, size_t(1) << 19, 60 + n, false);
        const std::string suffix = " n=" + std::to_string(n);
        {
            ir::Program p = make_program("normalize", {n}, {n});
            ir::Builder b(p);
            b.output(0, b.unary(Op::Normalize, b.input(0)));
            expect_program_agrees(p, one, "normalize" + suffix);
        }
        {
            ir::Program p = make_program("length", {n}, {1});
            ir::Builder b(p);
            b.output(0, b.unary(Op::Length, b.input(0)));
            expect_program_agrees(p, one, "length" + suffix);
        }
        {
            ir::Program p = make_program("dot", {n, n}, {1});
            ir::Builder b(p);
            b.output(0, b.binary(Op::Dot, b.input(0), b.input(1)));
            expect_program_agrees(p, two, "dot" + suffix);
        }
        {
            ir::Program p = make_program("cosine", {n, n}, {1});
            ir::Builder b(p);
            b.output(0, b.binary(Op::Dot, b.unary(Op::Normalize, b.input(0)), b.unary(Op::Normalize, b.input(1))));
            expect_program_agrees(p, two, "dot(normalize, normalize)" + suffix);
        }
    }
    ir::Program p = make_program("cross", {3, 3}, {3});
    ir::Builder b(p);
    b.output(0, b.binary(Op::Cross, b.input(0), b.input(1)));
    expect_program_agrees(p, mixed_lanes(6, size_t(1) << 19, 70, false));
}

// ---- Noise and its gradient, 1 to 4 components. ----

TEST_F(WidthAgreement, NoiseAndGradient) {
    for (int n = 1; n <= 4; ++n) {
        Random rng(80 + n);
        Lanes lanes(n);
        std::vector<float> lane(n);
        for (int i = 0; i < (1 << 19); ++i) {
            for (float& v : lane) {
                switch (i % 4) {
                case 0: v = static_cast<float>(rng.uniform(-300, 300)); break;
                case 1: v = rng.log_uniform(-149, 30); break;
                case 2: v = static_cast<float>(std::ldexp(1.0, rng.integer(10, 30)) + rng.uniform(0, 1)); break;
                default: v = mixed_value(rng);
                }
            }
            lanes.add(lane);
        }
        for (Op op : {Op::Noise, Op::NoiseGrad}) {
            ir::Program p = make_program(std::string(ir::op_name(op)), {n}, {op == Op::Noise ? 1 : n});
            ir::Builder b(p);
            b.output(0, b.unary(op, b.input(0)));
            expect_program_agrees(p, lanes, std::string(ir::op_name(op)) + " n=" + std::to_string(n));
        }
    }
}

// ---- Quad derivatives: lanes 4q..4q+3 form a quad at every width. ----

TEST_F(WidthAgreement, QuadDerivatives) {
    ir::Program p = make_program("derivatives", {2}, {1, 1, 1});
    ir::Builder b(p);
    const ir::ValueId uv = b.input(0);
    const ir::ValueId x = b.swizzle(uv, {0}), y = b.swizzle(uv, {1});
    const ir::ValueId f = b.binary(Op::Mul, b.unary(Op::Sin, x), b.unary(Op::Exp, y));
    b.output(0, b.unary(Op::DerivX, f));
    b.output(1, b.unary(Op::DerivY, f));
    b.output(2, b.unary(Op::DerivX, b.binary(Op::Add, b.unary(Op::DerivY, x), y)));
    expect_program_agrees(p, mixed_lanes(2, size_t(1) << 18 | 3, 90, false));  // a partial last quad too
}

// ---- Control flow: per-lane loop trip counts, the iteration limit and its count. ----

TEST_F(WidthAgreement, LoopsAndTheIterationLimit) {
    SmShader s = SmBeginShader(0, "width_loop");
    {
        SmInputParam1f x;
        SmOutputParam1f y, trips;
        SmRegParam1f v = abs(x), k = 0.0;
        SmWHILE(v > 1.0);
        {
            v = v * 0.75 + sin(v) * 0.125;
            k += 1.0;
            SmIF(frac(v) < 0.01);
            { SmBREAK(); }
            SmENDIF();
        }
        SmENDWHILE();
        y = v;
        trips = k;
    }
    SmEndShader();
    s.set_loop_limit(40);
    const Lanes lanes = mixed_lanes(1, size_t(1) << 18, 91, true);
    expect_same_bits(
        "loop with a limit of 40",
        [&](const jit::Options& variant) {
            ShaderKernel k = s.compile(variant);
            Outputs out(2, std::vector<float>(lanes.size()));
            const float* in[] = {lanes.word(0).data()};
            float* o[] = {out[0].data(), out[1].data()};
            const UniformSnapshot u = k.uniforms();
            const uint64_t forced = k.run(in, o, lanes.size(), u.data());
            out.push_back({static_cast<float>(forced)});  // the lanes forced out, as one more word
            out.back().resize(lanes.size(), 0.0f);
            return out;
        },
        [&](size_t i) { return "\n    operand " + describe(lanes.word(0)[i]); });
}

// ---- Textures: filtering, wrapping, MIP levels chosen explicitly and from quad derivatives. ----

// Runs a shader's kernel on SoA words at `width`.
Outputs run_shader(const SmShader& s, const jit::Options& o, const std::vector<std::vector<float>>& in) {
    ShaderKernel k = s.compile(o);
    const size_t n = in[0].size();
    Outputs out(k.output_words(), std::vector<float>(n));
    std::vector<const float*> ip;
    std::vector<float*> op;
    for (const auto& w : in) ip.push_back(w.data());
    for (auto& w : out) op.push_back(w.data());
    const UniformSnapshot u = k.uniforms();
    k.run(ip.data(), op.data(), n, u.data());
    return out;
}

void expect_shader_agrees(const std::string& label, const SmShader& s, const std::vector<std::vector<float>>& in) {
    expect_same_bits(
        label, [&](const jit::Options& o) { return run_shader(s, o, in); },
        [&](size_t i) {
            std::string d;
            for (const auto& w : in) d += "\n    operand " + describe(w[i]);
            return d;
        });
}

// Texture coordinates: inside and around [0, 1], far outside (where repeat and mirror take the
// fraction), huge, denormal, non-finite.
float coordinate(Random& rng) {
    switch (rng.integer(0, 9)) {
    case 0: return static_cast<float>(rng.uniform(-1e6, 1e6));
    case 1: return rng.log_uniform(-149, 60);
    case 2: return rng.pick(edge_values());
    default: return static_cast<float>(rng.uniform(-2.5, 3.5));
    }
}

std::vector<float> texels(int count, uint64_t seed) {
    Random rng(seed);
    std::vector<float> t(static_cast<size_t>(count));
    for (float& v : t) v = static_cast<float>(rng.uniform(0, 1));
    return t;
}

TEST_F(WidthAgreement, TexturesAtExplicitLevels) {
    constexpr size_t n = size_t(1) << 18;
    Random rng(100);
    std::vector<std::vector<float>> in(4, std::vector<float>(n));
    for (size_t i = 0; i < n; ++i) {
        for (int c = 0; c < 3; ++c) in[c][i] = coordinate(rng);
        in[3][i] = i % 17 == 0 ? rng.pick(edge_values()) : static_cast<float>(rng.uniform(-2, 12));
    }
    for (Wrap wrap : {Wrap::Repeat, Wrap::Clamp, Wrap::Mirror}) {
        const std::string w = wrap == Wrap::Repeat ? "repeat" : wrap == Wrap::Clamp ? "clamp" : "mirror";
        SmTexture2D<4> rgba8("w_rgba8", SmSampler::with(wrap, Filter::Linear, MipFilter::Linear, TexelFormat::Unorm8));
        std::vector<uint8_t> bytes(64 * 32 * 4);
        for (size_t i = 0; i < bytes.size(); ++i) bytes[i] = static_cast<uint8_t>((i * 37 + i / 7) & 255);
        rgba8.load(bytes.data(), 64, 32);
        SmTexture3D<2> volume("w_volume", SmSampler::with(wrap, Filter::Linear, MipFilter::Nearest));
        volume.load(texels(16 * 8 * 4 * 2, 101).data(), 16, 8, 4);
        SmTexture1D<1> line("w_line", SmSampler::with(wrap, Filter::Nearest, MipFilter::Linear));
        line.load(texels(100, 102).data(), 100);
        SmShader s = SmBeginShader(0, "width_textures");
        {
            SmInputTexCoord3f uvw;
            SmInputParam1f level;
            SmOutputColor4f a;
            SmOutputColor2f b;
            SmOutputColor1f c;
            a = rgba8(uvw(0, 1), level);
            b = volume(uvw, level);
            c = line(uvw(2), level);
        }
        SmEndShader();
        expect_shader_agrees("RGBA8 trilinear, 3D, 1D, " + w, s, in);
    }
    SmTextureCube<3> cube("w_cube", SmSampler::with(Wrap::Clamp, Filter::Linear, MipFilter::Linear));
    cube.load(texels(16 * 16 * 6 * 3, 103).data(), 16);
    SmShader s = SmBeginShader(0, "width_cube");
    {
        SmInputVector3f d;
        SmInputParam1f level;
        SmOutputColor3f c;
        c = cube(d, level);
    }
    SmEndShader();
    expect_shader_agrees("cube map, trilinear", s, in);
}

// A fragment shader's lookups take their level from 2x2 quads of lanes: planes of random slopes
// per quad, from magnified to minified past the last level, so that LOD's log2 and the blend of
// two levels run in every lane configuration.
TEST_F(WidthAgreement, TexturesAtLevelsFromQuadDerivatives) {
    SmTexture2D<3> tex("w_quad", SmSampler::with(Wrap::Repeat, Filter::Linear, MipFilter::Linear));
    tex.load(texels(128 * 64 * 3, 104).data(), 128, 64);
    SmTextureCube<1> cube("w_quad_cube", SmSampler::with(Wrap::Clamp, Filter::Linear, MipFilter::Linear));
    cube.load(texels(32 * 32 * 6, 105).data(), 32);
    SmShader s = SmBeginShader(1, "width_quads");
    {
        SmInputTexCoord2f uv;
        SmInputVector3f d;
        SmOutputColor3f c;
        SmOutputColor1f e;
        c = tex[uv];
        e = cube[d];
    }
    SmEndShader();
    constexpr size_t quads = size_t(1) << 16;
    Random rng(106);
    std::vector<std::vector<float>> in(5, std::vector<float>(4 * quads));
    for (size_t q = 0; q < quads; ++q) {
        const float u0 = static_cast<float>(rng.uniform(-3, 3)), v0 = static_cast<float>(rng.uniform(-3, 3));
        const float scale = static_cast<float>(std::ldexp(1.0, rng.integer(-16, 4)));
        const float du[2] = {scale * static_cast<float>(rng.uniform(-1, 1)),
                             scale * static_cast<float>(rng.uniform(-1, 1))};
        const float dv[2] = {scale * static_cast<float>(rng.uniform(-1, 1)),
                             scale * static_cast<float>(rng.uniform(-1, 1))};
        float dir[3];
        for (float& c : dir) c = static_cast<float>(rng.uniform(-1, 1));
        for (int l = 0; l < 4; ++l) {
            const int x = l & 1, y = l >> 1;
            in[0][4 * q + l] = u0 + du[0] * x + du[1] * y;
            in[1][4 * q + l] = v0 + dv[0] * x + dv[1] * y;
            for (int c = 0; c < 3; ++c)
                in[2 + c][4 * q + l] = dir[c] + (c == 0 ? du[0] * x : c == 1 ? dv[1] * y : 0.0f);
        }
    }
    expect_shader_agrees("quad LOD, 2D and cube", s, in);
}

// ---- Random programs: the differential fuzzer's (fuzz.hpp), with control flow, derivatives,
// uniforms and packed words, under a lane mask with helper lanes. ----

TEST_F(WidthAgreement, RandomPrograms) {
    constexpr uint64_t programs = 200, seed = 0x3d1b5eed;
    const std::vector<jit::Options> widths = variants();
    size_t differ = 0, compared = 0;
    for (uint64_t k = 0; k < programs; ++k) {
        const uint64_t s = fuzz::program_seed(seed, k);
        fuzz::Generator gen(s);
        fuzz::Case c = gen.generate("width_fuzz_" + std::to_string(k));
        c.program.tier = ir::Tier::Accurate;
        ir::Program p = c.program;
        ir::optimize(p);
        std::mt19937_64 rng(s ^ 0x1a2e5u);
        const fuzz::detail::LaneData lanes = fuzz::detail::make_lanes(p, rng);
        const std::vector<uint32_t> mask = fuzz::detail::make_mask(rng);
        const float* uniforms = c.uniforms.empty() ? nullptr : c.uniforms.data();
        std::vector<const float*> in;
        for (const auto& w : lanes.words) in.push_back(reinterpret_cast<const float*>(w.data()));
        std::vector<std::vector<uint32_t>> first;
        uint64_t first_hits = 0;
        for (const jit::Options& width : widths) {
            const auto kernel = jit::compile(p, width);
            std::vector<std::vector<uint32_t>> out(p.output_words(),
                                                   std::vector<uint32_t>(fuzz::fuzz_lanes, 0x7fa5a5a5u));
            std::vector<float*> o;
            for (auto& w : out) o.push_back(reinterpret_cast<float*>(w.data()));
            const uint64_t hits = kernel->run_soa(in.data(), o.data(), uniforms, fuzz::fuzz_lanes, mask.data());
            if (&width == &widths[0]) {
                first = out, first_hits = hits;
                continue;
            }
            EXPECT_EQ(hits, first_hits) << "program seed " << s << ": lanes forced out of a loop at " << name(width);
            for (size_t w = 0; w < out.size(); ++w)
                for (int l = 0; l < fuzz::fuzz_lanes; ++l, ++compared) {
                    if (out[w][l] == first[w][l]) continue;
                    if (++differ <= 6)
                        ADD_FAILURE() << "program seed " << s << " (fuzz --program-seed), output word " << w
                                      << ", lane " << l << ": " << name(widths[0]) << " "
                                      << describe(from_bits(first[w][l])) << ", " << name(width) << " "
                                      << describe(from_bits(out[w][l])) << "\n"
                                      << ir::print(p);
                }
        }
    }
    EXPECT_GT(compared, 0u);
    EXPECT_EQ(differ, 0u) << differ << " of " << compared << " output words differ between widths";
    std::printf("[   widths ] %-30s %9zu words: %zu differ (%llu programs)\n", "random programs", compared, differ,
                static_cast<unsigned long long>(programs));
}

}  // namespace
}  // namespace smash::test
