// Tests for the DSL's semantics: kinds, matrices and their forms, swizzles, attributes.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <thread>
#include <type_traits>

#include <glm/gtc/matrix_transform.hpp>

#include <smash/ir/ir.hpp>
#include <smash/smash.hpp>

using namespace smash;

namespace {

// Runs a one-input, one-output shader on one packet through the JIT and the interpreter and
// checks they agree; returns the JIT's output.
std::vector<float> run_shader(const SmShader& s, const std::vector<float>& input) {
    ShaderKernel k = s.compile();
    const UniformSnapshot u = k.uniforms();
    std::vector<uint32_t> in(k.input_words()), out(k.output_words());
    std::memcpy(in.data(), input.data(), 4 * input.size());
    k.run_packets(in.data(), out.data(), 1, u.data());
    std::vector<float> result(out.size());
    std::memcpy(result.data(), out.data(), 4 * out.size());
    std::vector<uint32_t> ref(out.size());
    ir::Interpreter(s.program()).run_packet(in.data(), u.data(), ref.data());
    for (size_t i = 0; i < out.size(); ++i) {
        float r;
        std::memcpy(&r, &ref[i], 4);
        EXPECT_NEAR(result[i], r, 1e-5f * std::max(1.0f, std::abs(r))) << "word " << i;
    }
    return result;
}

}  // namespace

TEST(Dsl, KindsFollowThePaper) {
    SmShader s = SmBeginShader(0, "kinds");
    {
        SmInputPoint3f a, b;
        SmInputVector3f v;
        SmOutputVector3f o;
        static_assert(std::is_same_v<decltype(a - b), SmVector3f>, "Point - Point is a Vector");
        static_assert(std::is_same_v<decltype(a + v), SmPoint3f>, "Point + Vector is a Point");
        static_assert(std::is_same_v<decltype(v - a), SmPoint3f>, "Vector - Point keeps the Point");
        static_assert(std::is_same_v<decltype((a | b)), SmParam1f>, "a dot product is a scalar");
        static_assert(std::is_same_v<decltype(2.0 * v), SmVector3f>, "a number takes the tuple's kind");
        static_assert(std::is_same_v<decltype(a(0, 2)), SmPoint2f>, "swizzles keep the kind");
        o = a - b;
    }
    SmEndShader();
    const std::vector<float> r = run_shader(s, {5, 6, 7, 1, 2, 3, 0, 0, 0});
    EXPECT_EQ(r, (std::vector<float>{4, 4, 4}));
}

TEST(Dsl, AffineMatrixTranslatesPointsNotVectors) {
    SmAttributeAffXform3x4f m("m");
    m = glm::translate(glm::mat4(1), glm::vec3(10, 20, 30)) * glm::scale(glm::mat4(1), glm::vec3(2, 2, 2));
    SmShader s = SmBeginShader(0, "affine");
    {
        SmInputPoint3f p;
        SmInputVector3f v;
        SmOutputPoint3f op;
        SmOutputVector3f ov;
        static_assert(std::is_same_v<decltype(m * p), SmPoint3f>, "affine * Point3 stays 3-component");
        op = m * p;
        ov = m * v;
    }
    SmEndShader();
    const std::vector<float> r = run_shader(s, {1, 2, 3, 1, 2, 3});
    EXPECT_EQ(r, (std::vector<float>{12, 24, 36, 2, 4, 6}));
}

TEST(Dsl, ProjectiveMatrixMakesHomogeneousPoints) {
    SmAttributeProjXform4x4f proj("proj");
    const glm::mat4 g = glm::perspective(glm::radians(60.0f), 1.5f, 0.5f, 50.0f);
    proj = g;
    SmShader s = SmBeginShader(0, "proj");
    {
        SmInputPoint3f p;
        SmOutputPoint4f o;
        static_assert(std::is_same_v<decltype(proj * p), SmPoint4f>, "projective * Point3 is a Point4");
        o = proj * p;
    }
    SmEndShader();
    const std::vector<float> r = run_shader(s, {0.5f, -0.25f, -4.0f});
    const glm::vec4 e = g * glm::vec4(0.5f, -0.25f, -4.0f, 1.0f);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(r[i], e[i], 1e-6f * std::max(1.0f, std::abs(e[i])));
}

TEST(Dsl, NormalsAsRowVectorsTimesTheInverse) {
    SmAttributeAffXform3x4f m("m");
    const glm::mat4 g =
        glm::rotate(glm::mat4(1), 0.4f, glm::vec3(0, 0, 1)) * glm::scale(glm::mat4(1), glm::vec3(3, 1, 1));
    m = g;
    SmShader s = SmBeginShader(0, "normal");
    {
        SmInputNormal3f n;
        SmOutputNormal3f o;
        o = n * inverse(m);
    }
    SmEndShader();
    // The normal of the plane x = y through the origin, transformed: inverse transpose.
    const glm::vec3 n0 = glm::normalize(glm::vec3(1, -1, 0));
    const std::vector<float> r = run_shader(s, {n0.x, n0.y, n0.z});
    const glm::vec3 e = glm::transpose(glm::inverse(glm::mat3(g))) * n0;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r[i], e[i], 1e-6f);
    EXPECT_EQ(s.program().uniforms.at(0).form, ir::MatrixForm::InverseTranspose);
}

TEST(Dsl, MatrixFormsAreComputedOnTheHost) {
    SmAttributeMatrix4x4f m("m");
    glm::mat4 g(1.0f);
    for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r) g[c][r] = (r == c ? 4.0f : 0.0f) + 0.25f * (r + 2 * c) - 0.1f * r * c;
    m = g;
    SmShader s = SmBeginShader(0, "forms");
    {
        SmInputParam4f v;
        SmOutputParam4f a, b, c, d;
        a = m * v;
        b = transpose(m) * v;
        c = inverse(m) * v;
        d = adjoint(m) * v;
    }
    SmEndShader();
    const glm::vec4 v(0.5f, -1.0f, 2.0f, 0.25f);
    const std::vector<float> r = run_shader(s, {v.x, v.y, v.z, v.w});
    const glm::vec4 e[4] = {g * v, glm::transpose(g) * v, glm::inverse(g) * v,
                            glm::inverse(g) * v * glm::determinant(g)};
    for (int k = 0; k < 4; ++k)
        for (int i = 0; i < 4; ++i)
            EXPECT_NEAR(r[4 * k + i], e[k][i], 2e-5f * std::max(1.0f, std::abs(e[k][i])))
                << "form " << k << " row " << i;
}

TEST(Dsl, SwizzlesLiteralsAndTuples) {
    SmShader s = SmBeginShader(0, "swizzle");
    {
        SmInputParam3f x;
        SmOutputParam4f o;
        SmOutputColor3f c;
        o = SmParam4f(x(2, 1), x.x(), 1.0);
        c = SmColor3f(0.5, 0.25, 0.125) + max(0, x.y());
    }
    SmEndShader();
    const std::vector<float> r = run_shader(s, {1, -2, 3});
    EXPECT_EQ(r, (std::vector<float>{3, -2, 1, 1, 0.5f, 0.25f, 0.125f}));
}

TEST(Dsl, InputsMayBeAssignedAndOutputsStartAtZero) {
    SmShader s = SmBeginShader(0, "assign");
    {
        SmInputParam1f x;
        SmOutputParam1f never_written, o;
        x = x * 2.0;
        SmRegParam1f r = x;
        x = 0.0;  // r keeps the old value
        o = r + x;
    }
    SmEndShader();
    EXPECT_EQ(run_shader(s, {4}), (std::vector<float>{0, 8}));
}

TEST(Dsl, PackedParamsRoundTrip) {
    SmShader s = SmBeginShader(1, "packed");
    {
        SmInputParam1f z;
        SmInputParam2us xy;
        SmOutputParam1f oz;
        SmOutputParam2us oxy;
        oz = z;
        oxy = xy + SmParam2f(1.0, 0.0);
    }
    SmEndShader();
    EXPECT_EQ(s.program().input_words(), 2);
    ShaderKernel k = s.compile();
    const uint32_t in[2] = {std::bit_cast<uint32_t>(0.5f), 1919u | (1079u << 16)};
    uint32_t out[2];
    k.run_packets(in, out, 1, nullptr);
    EXPECT_EQ(std::bit_cast<float>(out[0]), 0.5f);
    EXPECT_EQ(out[1], 1920u | (1079u << 16));
}

TEST(Dsl, AttributesSetPushPop) {
    SmAttributeColor3f c("c");
    c = glm::vec3(1, 2, 3);
    SmShader s = SmBeginShader(0, "attr");
    {
        SmInputParam1f x;
        SmOutputColor3f o;
        o = c * x;
    }
    SmEndShader();
    EXPECT_EQ(run_shader(s, {2}), (std::vector<float>{2, 4, 6}));
    c.push();
    c = glm::vec3(0, 0, 1);  // seen by the next snapshot, without recompiling
    EXPECT_EQ(run_shader(s, {2}), (std::vector<float>{0, 0, 2}));
    c.pop();
    EXPECT_EQ(run_shader(s, {2}), (std::vector<float>{2, 4, 6}));
    EXPECT_THROW(c.pop(), Error);
}

TEST(Dsl, AttributeArraysUnrollWithHostLoops) {
    SmAttributeArrayParam1f alpha(3);
    for (int m = 0; m < 3; ++m) alpha[m] = 1.0f + m;
    SmShader s = SmBeginShader(0, "array");
    {
        SmInputParam1f x;
        SmOutputParam1f o;
        for (int m = 0; m < 3; ++m) o += alpha[m] * x;
    }
    SmEndShader();
    EXPECT_EQ(run_shader(s, {2}), (std::vector<float>{12}));
    EXPECT_EQ(s.program().uniforms.size(), 3u);
}

TEST(Dsl, UnusedAttributesAreNotBound) {
    SmAttributeColor3f used("used"), unused("unused");
    SmShader s = SmBeginShader(0, "unused");
    {
        SmInputParam1f x;
        SmOutputColor3f o;
        [[maybe_unused]] SmRegColor3f dead = unused * x;  // computed but never reaches an output
        o = used * x;
    }
    SmEndShader();
    ASSERT_EQ(s.program().uniforms.size(), 1u);
    EXPECT_EQ(s.program().uniforms[0].name, "used");
}

TEST(Dsl, SameShaderTwiceCompilesOnce) {
    auto make = [] {
        SmShader s = SmBeginShader(0);
        {
            SmInputParam2f x;
            SmOutputParam1f o;
            o = length(x) * 3.25;
        }
        SmEndShader();
        return s;
    };
    SmShader a = make(), b = make();
    const auto before = jit::cache_stats();
    ShaderKernel ka = a.compile(), kb = b.compile();
    const auto after = jit::cache_stats();
    // Compiled once, or loaded once from the disk cache; the second is found in the process.
    EXPECT_EQ(after.misses + after.disk_hits - before.misses - before.disk_hits, 1u);
    EXPECT_EQ(after.hits - before.hits, 1u);
    EXPECT_EQ(ka.jit_kernel().fn, kb.jit_kernel().fn);
}

TEST(Dsl, CompileAllCompilesInParallelAndAgrees) {
    auto make = [](double k) {
        SmShader s = SmBeginShader(0);
        {
            SmInputParam3f x;
            SmOutputParam1f o;
            o = length(x) * k + sin(x.x());
        }
        SmEndShader();
        return s;
    };
    std::vector<SmShader> shaders = {make(1.5), make(2.5), make(3.5)};
    std::vector<ShaderKernel> kernels = compile_all(shaders);
    ASSERT_EQ(kernels.size(), 3u);
    for (int i = 0; i < 3; ++i) {
        float a[] = {3}, b[] = {4}, c[] = {0}, r[1];
        const float* in[] = {a, b, c};
        float* out[] = {r};
        kernels[i].run(in, out, 1, nullptr);
        EXPECT_FLOAT_EQ(r[0], 5.0f * (1.5f + i) + std::sin(3.0f));
    }
}

TEST(Dsl, KernelsAreReentrantAcrossThreads) {
    SmAttributeParam1f k("k");
    k = 3.0f;
    SmShader s = SmBeginShader(0, "threads");
    {
        SmInputParam2f x;
        SmOutputParam1f o;
        o = length(x) * k + sin(x.y());
    }
    SmEndShader();
    const ShaderKernel kernel = s.compile();
    const UniformSnapshot u = kernel.uniforms();
    const size_t n = 10000;
    std::vector<float> a(n), b(n);
    for (size_t i = 0; i < n; ++i) a[i] = 0.001f * i, b[i] = 1.0f - 0.002f * i;
    std::vector<float> expected(n);
    {
        const float* in[] = {a.data(), b.data()};
        float* out[] = {expected.data()};
        kernel.run(in, out, n, u.data());
    }
    std::vector<std::vector<float>> results(4, std::vector<float>(n));
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            const float* in[] = {a.data(), b.data()};
            float* out[] = {results[t].data()};
            for (int rep = 0; rep < 20; ++rep) kernel.run(in, out, n, u.data());
        });
    for (auto& t : threads) t.join();
    for (int t = 0; t < 4; ++t) EXPECT_EQ(results[t], expected) << "thread " << t;
}

TEST(Dsl, ConstantAttributesSpecialiseTheKernel) {
    SmAttributeAffXform3x4f m("m_const");
    m = glm::rotate(glm::mat4(1), 0.3f, glm::vec3(0, 1, 0)) * glm::scale(glm::mat4(1), glm::vec3(2, 2, 2));
    SmAttributeColor3f tint("tint_const");
    tint = glm::vec3(0.5f, 1.0f, 2.0f);
    SmShader s = SmBeginShader(0, "specialised");
    {
        SmInputPoint3f p;
        SmOutputPoint3f o;
        SmOutputColor3f c;
        o = m * p;
        c = tint * normalize(inverse(m) * SmVector3f(p.x(), p.y(), p.z()));
    }
    SmEndShader();
    const std::vector<float> generic = run_shader(s, {0.25f, -1.5f, 3.0f});
    m.constant(true);
    tint.constant(true);
    ShaderKernel k = s.compile();
    EXPECT_EQ(k.uniform_words(), 0);  // everything folded on the host
    EXPECT_TRUE(k.jit_kernel().program.uniforms.empty());
    const uint32_t in[3] = {std::bit_cast<uint32_t>(0.25f), std::bit_cast<uint32_t>(-1.5f),
                            std::bit_cast<uint32_t>(3.0f)};
    uint32_t out[6];
    k.run_packets(in, out, 1, nullptr);
    // Folding rounds once from double: within the tier's bound of the generic kernel (a few ulp).
    for (int i = 0; i < 6; ++i)
        EXPECT_NEAR(std::bit_cast<float>(out[i]), generic[i], 4e-7f * std::max(1.0f, std::abs(generic[i]))) << i;
    // A new value needs a new compile, and gets one (the cache key holds the constants).
    tint = glm::vec3(1.0f, 1.0f, 1.0f);
    ShaderKernel k2 = s.compile();
    k2.run_packets(in, out, 1, nullptr);
    EXPECT_NEAR(std::bit_cast<float>(out[3]), generic[3] * 2.0f, 1e-6f);
}
