// The paper's fragment, BRDF and marble shaders (sections 5.2, 6, 7) compile, JIT and match the
// interpreter; fragment shaders run quad-wise so texture LOD sees real derivatives.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include <smash/ir/ir.hpp>

#include "shaders.hpp"

using namespace smash;

namespace {

void set_scene(examples::PhongAttributes& a) {
    a.modelview =
        glm::translate(glm::mat4(1), glm::vec3(0, 0, -3)) * glm::rotate(glm::mat4(1), 0.4f, glm::vec3(0, 1, 0));
    a.perspective = glm::perspective(glm::radians(45.0f), 16.0f / 9.0f, 0.1f, 100.0f);
    a.light_color = glm::vec3(10, 10, 10);
    a.light_position = glm::vec3(2, 2, 2);
}

// Fills an RGB texture from f(x, y, face).
template <class Tex, class F>
void fill(Tex& t, int w, int h, int faces, F f) {
    std::vector<float> texels(static_cast<size_t>(w) * h * faces * 3);
    for (int z = 0; z < faces; ++z)
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x)
                for (int c = 0; c < 3; ++c) texels[((static_cast<size_t>(z) * h + y) * w + x) * 3 + c] = f(x, y, z, c);
    t.load(texels.data(), w, h);
}

// Runs the shader on `quads` 2x2 quads of random inputs (a random base per quad, small steps
// within it: words listed in `vary` get +-step per pixel) and compares JIT and interpreter:
// each output's error relative to its range over the batch stays below `bound`.
void expect_matches(const SmShader& s, int quads, double step, double bound, std::mt19937& rng,
                    const std::function<float(int word, std::mt19937&)>& base) {
    ShaderKernel k = s.compile();
    const int iw = k.input_words(), ow = k.output_words(), n = 4 * quads;
    std::vector<std::vector<float>> in(iw, std::vector<float>(n)), out(ow, std::vector<float>(n));
    std::uniform_real_distribution<float> jitter(-1, 1);
    for (int q = 0; q < quads; ++q)
        for (int w = 0; w < iw; ++w) {
            const float b = base(w, rng), gx = static_cast<float>(step) * jitter(rng),
                        gy = static_cast<float>(step) * jitter(rng);
            for (int l = 0; l < 4; ++l) in[w][4 * q + l] = b + gx * (l & 1) + gy * (l >> 1);
        }
    // Packed words (Param2us) hold two u16: make them integers.
    for (const ir::Slot& sl : s.program().inputs)
        if (sl.packed)
            for (int l = 0; l < n; ++l) {
                const uint32_t v = (l * 7u) | ((l * 3u) << 16);
                std::memcpy(&in[sl.word][l], &v, 4);
            }
    std::vector<const float*> ip;
    std::vector<float*> op;
    for (auto& a : in) ip.push_back(a.data());
    for (auto& a : out) op.push_back(a.data());
    const UniformSnapshot u = k.uniforms();
    k.run(ip.data(), op.data(), n, u.data());
    ir::Interpreter oracle(s.program());
    const int oc = oracle.output_components();
    std::vector<double> range(oc, 0), error(oc, 0);
    std::vector<uint32_t> packets(4 * iw);
    std::vector<double> res(4 * oc);
    for (int q = 0; q < quads; ++q) {
        const uint32_t* pin[4];
        double* pout[4];
        for (int l = 0; l < 4; ++l) {
            for (int w = 0; w < iw; ++w) std::memcpy(&packets[l * iw + w], &in[w][4 * q + l], 4);
            pin[l] = &packets[l * iw];
            pout[l] = &res[l * oc];
        }
        oracle.run_quad(pin, u.data(), pout);
        for (int l = 0; l < 4; ++l)
            for (size_t o = 0; o < s.program().outputs.size(); ++o) {
                const ir::Slot& sl = s.program().outputs[o];
                for (int c = 0; c < sl.width; ++c) {
                    const int comp = oracle.component_offset(static_cast<int>(o)) + c;
                    double got;
                    if (sl.packed) {
                        uint32_t word;
                        std::memcpy(&word, &out[sl.word][4 * q + l], 4);
                        got = c == 0 ? (word & 0xffff) : (word >> 16);
                    } else {
                        got = out[sl.word + c][4 * q + l];
                    }
                    ASSERT_TRUE(std::isfinite(got)) << s.name() << " output " << sl.name;
                    range[comp] = std::max(range[comp], std::abs(pout[l][comp]));
                    error[comp] = std::max(error[comp], std::abs(got - pout[l][comp]));
                }
            }
    }
    for (int c = 0; c < oc; ++c)
        EXPECT_LE(error[c], bound * std::max(range[c], 1e-30))
            << s.name() << " component " << c << " range " << range[c];
}

}  // namespace

TEST(PaperShaders, PhongFragmentShader) {
    examples::PhongMaterial m;
    fill(m.phong_kd, 256, 256, 1, [](int x, int y, int, int c) {
        const float a[3] = {232, 216, 180}, b[3] = {204, 64, 40};
        return (((x >> 5) ^ (y >> 5)) & 1 ? a[c] : b[c]) / 255.0f;
    });
    fill(m.phong_ks, 256, 256, 1, [](int x, int, int, int) { return ((x >> 3) & 1 ? 40 : 240) / 255.0f; });
    m.phong_exp = 40.0f;
    SmShader phong1 = examples::phong_fragment_shader(m);
    EXPECT_EQ(phong1.program().textures.size(), 2u);
    std::mt19937 rng(1);
    std::uniform_real_distribution<float> d(-1, 1), uv(0, 1);
    // Inputs: hv(3) u(2) nv(3) ec(3) pdz pdxy.
    expect_matches(phong1, 500, 0.002, 2e-5, rng,
                   [&](int w, std::mt19937& r) { return w == 3 || w == 4 ? uv(r) : d(r); });
}

TEST(PaperShaders, SeparableBrdfWithMaterialMapping) {
    examples::PhongAttributes a;
    set_scene(a);
    const int M = 2;
    examples::BrdfMaterials b(M);
    for (int m = 0; m < M; ++m) {
        fill(b.hf_mat[m], 32, 32, 1,
             [m](int x, int y, int, int) { return 0.5f + 0.5f * std::sin(0.3f * x + 0.2f * y + m); });
        auto smooth = [m](int x, int y, int f, int c) {
            return 0.6f + 0.3f * std::cos(0.4f * x + 0.3f * y + f + c + m);
        };
        fill(b.hf_p[m], 16, 16, 6, smooth);
        fill(b.hf_q[m], 16, 16, 6, smooth);
        b.hf_alpha[m] = 1.0f / (m + 1);
    }
    SmShader hf0 = examples::brdf_vertex_shader(a);
    SmShader hf1 = examples::brdf_fragment_shader(b);
    EXPECT_EQ(hf1.program().textures.size(), 3u * M);
    std::mt19937 rng(2);
    std::uniform_real_distribution<float> d(-1, 1), uv(0, 1);
    expect_matches(hf0, 300, 0.01, 2e-5, rng, [&](int, std::mt19937& r) { return d(r); });
    expect_matches(hf1, 300, 0.01, 2e-5, rng, [&](int w, std::mt19937& r) { return w == 9 || w == 10 ? uv(r) : d(r); });
}

TEST(PaperShaders, MarbleAndItsVertexShader) {
    examples::PhongAttributes a;
    set_scene(a);
    examples::MarbleParameters mp;
    glm::mat4 q(0.0f);
    q[0][0] = 1.0f, q[1][1] = 0.5f, q[2][2] = 0.25f, q[0][1] = q[1][0] = 0.4f, q[1][2] = q[2][1] = 0.2f;
    mp.quadric_coefficients = q;
    for (int i = 0; i < 4; ++i) mp.pnm_alpha[i] = std::pow(0.5f, i);
    std::vector<float> cd(256 * 3), cs(256 * 3);
    for (int i = 0; i < 256; ++i) {
        const float s = 0.5f + 0.5f * std::sin(2 * 3.14159265f * (i + 0.5f) / 256);
        const float kd[3] = {0.25f + 0.70f * s, 0.22f + 0.66f * s, 0.30f + 0.58f * s};
        for (int c = 0; c < 3; ++c) cd[3 * i + c] = kd[c], cs[3 * i + c] = 0.10f + 0.60f * s;
    }
    mp.pnm_cd.load(cd.data(), 256);
    mp.pnm_cs.load(cs.data(), 256);
    mp.phong_exp = 40.0f;
    SmShader pnm0 = examples::marble_vertex_shader(a, mp);
    SmShader pnm1 = examples::marble_fragment_shader(mp);
    std::mt19937 rng(3);
    std::uniform_real_distribution<float> d(-1, 1);
    expect_matches(pnm0, 300, 0.01, 2e-5, rng, [&](int, std::mt19937& r) { return d(r); });
    // x's w component is 1 (projnorm); the others are unit-scale.
    expect_matches(pnm1, 300, 0.002, 5e-5, rng, [&](int w, std::mt19937& r) { return w == 7 ? 1.0f : d(r); });
}
