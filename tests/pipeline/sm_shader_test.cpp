// The C shader API (<smash/sm_shader.h>): the paper's shaders written with the C calls give the
// C++ definitions' optimised IR and frames, control tokens record what SmIF .. SmFOR record,
// shader files round-trip, and every misuse returns its code and a message naming the fix.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <stdexcept>
#include <string>

#include <glm/gtc/matrix_transform.hpp>

#include <smash/ir/ir.hpp>

#include "shaders.hpp"
#include "smash/sm.h"
#include "sphere_scene.hpp"

using namespace smash;

namespace {

// Ends the test with the C API's message when a call the test relies on fails.
void ok(int rc) {
    if (rc != SM_OK) throw std::runtime_error("C API error " + std::to_string(rc) + ": " + smGetErrorString());
}

unsigned declare(unsigned storage, unsigned semantic, int n) {
    unsigned v;
    ok(smDeclare(storage, semantic, n, nullptr, &v));
    return v;
}
unsigned op(unsigned code, unsigned a) {
    unsigned v;
    ok(smOp1(code, a, &v));
    return v;
}
unsigned op(unsigned code, unsigned a, unsigned b) {
    unsigned v;
    ok(smOp2(code, a, b, &v));
    return v;
}
unsigned number(float x) {
    unsigned v;
    ok(smConstant1f(x, &v));
    return v;
}
unsigned attribute(const char* name) {
    unsigned v;
    ok(smReadAttribute(name, &v));
    return v;
}
unsigned times(const char* m, unsigned form, unsigned x) {
    unsigned v;
    ok(smMatrixTimes(m, form, x, &v));
    return v;
}
unsigned texture(const char* t, unsigned u) {
    unsigned v;
    ok(smTexture(t, u, &v));
    return v;
}
// A register initialised from a value, as SmRegPoint3f pv = ...; declares it after the value.
unsigned reg(unsigned semantic, int n, unsigned value) {
    const unsigned r = declare(SM_REGISTER, semantic, n);
    ok(smAssign(r, value));
    return r;
}
unsigned end(unsigned shader) {
    ok(smEndShader());
    return shader;
}

std::string text(unsigned shader) {
    size_t n = 0;
    ok(smGetShaderText(shader, nullptr, 0, &n));
    std::string s(n + 1, '\0');
    ok(smGetShaderText(shader, s.data(), s.size(), nullptr));
    s.resize(n);
    return s;
}

// Section 5.1, call for call as examples/shaders.hpp's phong_vertex_shader.
unsigned c_phong_vertex() {
    unsigned s;
    ok(smBeginShader(0, "phong0", &s));
    const unsigned ui = declare(SM_INPUT, SM_TEXCOORD, 2), nm = declare(SM_INPUT, SM_NORMAL, 3),
                   pm = declare(SM_INPUT, SM_POINT, 3);
    const unsigned hv = declare(SM_OUTPUT, SM_VECTOR, 3), uo = declare(SM_OUTPUT, SM_TEXCOORD, 2),
                   nv = declare(SM_OUTPUT, SM_NORMAL, 3), ec = declare(SM_OUTPUT, SM_COLOR, 3),
                   pd = declare(SM_OUTPUT, SM_POINT, 4);
    const unsigned pv = reg(SM_POINT, 3, times("modelview", SM_MATRIX_PLAIN, pm));
    ok(smAssign(pd, times("perspective", SM_MATRIX_PLAIN, pv)));
    unsigned n;
    ok(smTimesMatrix(nm, "modelview", SM_MATRIX_INVERSE, &n));
    ok(smAssign(nv, op(SM_OP_NORMALIZE, n)));
    const unsigned lvv = reg(SM_VECTOR, 3, op(SM_OP_SUB, attribute("light_position"), pv));
    const unsigned rsq = reg(SM_PARAM, 1, op(SM_OP_DIV, number(1), op(SM_OP_DOT, lvv, lvv)));
    ok(smAssign(lvv, op(SM_OP_MUL, lvv, op(SM_OP_SQRT, rsq))));
    const unsigned ct = reg(SM_PARAM, 1, op(SM_OP_MAX, number(0), op(SM_OP_DOT, nv, lvv)));
    ok(smAssign(ec, op(SM_OP_MUL, op(SM_OP_MUL, attribute("light_color"), rsq), ct)));
    const unsigned vv = reg(SM_VECTOR, 3, op(SM_OP_NEG, op(SM_OP_NORMALIZE, pv)));
    ok(smAssign(hv, op(SM_OP_NORMALIZE, op(SM_OP_ADD, lvv, vv))));
    ok(smAssign(uo, ui));
    return end(s);
}

// Section 5.2.
unsigned c_phong_fragment() {
    unsigned s;
    ok(smBeginShader(1, "phong1", &s));
    const unsigned hv = declare(SM_INPUT, SM_VECTOR, 3), u = declare(SM_INPUT, SM_TEXCOORD, 2),
                   nv = declare(SM_INPUT, SM_NORMAL, 3), ec = declare(SM_INPUT, SM_COLOR, 3),
                   pdz = declare(SM_INPUT, SM_PARAM, 1), pdxy = declare(SM_INPUT, SM_PARAM2US, 2);
    const unsigned fc = declare(SM_OUTPUT, SM_COLOR, 3), fpdz = declare(SM_OUTPUT, SM_PARAM, 1),
                   fpdxy = declare(SM_OUTPUT, SM_PARAM2US, 2);
    ok(smAssign(fc, texture("phong_kd", u)));
    const unsigned spec =
        op(SM_OP_POW, op(SM_OP_DOT, op(SM_OP_NORMALIZE, hv), op(SM_OP_NORMALIZE, nv)), attribute("phong_exp"));
    ok(smAssign(fc, op(SM_OP_ADD, fc, op(SM_OP_MUL, texture("phong_ks", u), spec))));
    ok(smAssign(fc, op(SM_OP_MUL, fc, ec)));
    ok(smAssign(fpdz, pdz));
    ok(smAssign(fpdxy, pdxy));
    return end(s);
}

// Section 7.1.
unsigned c_marble_vertex() {
    unsigned s;
    ok(smBeginShader(0, "pnm0", &s));
    const unsigned nm = declare(SM_INPUT, SM_NORMAL, 3), pm = declare(SM_INPUT, SM_POINT, 3);
    const unsigned ax = declare(SM_OUTPUT, SM_POINT, 4), x = declare(SM_OUTPUT, SM_POINT, 4),
                   hv = declare(SM_OUTPUT, SM_VECTOR, 3), nv = declare(SM_OUTPUT, SM_VECTOR, 3),
                   ec = declare(SM_OUTPUT, SM_COLOR, 3), pd = declare(SM_OUTPUT, SM_POINT, 4);
    const unsigned pv = reg(SM_POINT, 3, times("modelview", SM_MATRIX_PLAIN, pm));
    ok(smAssign(pd, times("perspective", SM_MATRIX_PLAIN, pv)));
    unsigned n;
    ok(smTimesMatrix(nm, "modelview", SM_MATRIX_INVERSE, &n));
    ok(smAssign(nv, op(SM_OP_NORMALIZE, n)));
    const unsigned lvv = reg(SM_VECTOR, 3, op(SM_OP_SUB, attribute("light_position"), pv));
    const unsigned rsq = reg(SM_PARAM, 1, op(SM_OP_DIV, number(1), op(SM_OP_DOT, lvv, lvv)));
    ok(smAssign(lvv, op(SM_OP_MUL, lvv, op(SM_OP_SQRT, rsq))));
    const unsigned ct = reg(SM_PARAM, 1, op(SM_OP_MAX, number(0), op(SM_OP_DOT, nv, lvv)));
    ok(smAssign(ec, op(SM_OP_MUL, op(SM_OP_MUL, attribute("light_color"), rsq), ct)));
    const unsigned vv = reg(SM_VECTOR, 3, op(SM_OP_NEG, op(SM_OP_NORMALIZE, pv)));
    ok(smAssign(hv, op(SM_OP_NORMALIZE, op(SM_OP_ADD, lvv, vv))));
    ok(smAssign(x, op(SM_OP_PROJNORM, pm)));
    ok(smAssign(ax, times("quadric_coefficients", SM_MATRIX_PLAIN, x)));
    return end(s);
}

// Section 7.2, with turbulence() unrolled by a C loop as the C++ template unrolls it.
unsigned c_marble_fragment() {
    unsigned s;
    ok(smBeginShader(1, "pnm1", &s));
    const unsigned ax = declare(SM_INPUT, SM_POINT, 4), x = declare(SM_INPUT, SM_POINT, 4),
                   hv = declare(SM_INPUT, SM_VECTOR, 3), nv = declare(SM_INPUT, SM_VECTOR, 3),
                   ec = declare(SM_INPUT, SM_COLOR, 3), pdz = declare(SM_INPUT, SM_PARAM, 1),
                   pdxy = declare(SM_INPUT, SM_PARAM2US, 2);
    const unsigned fc = declare(SM_OUTPUT, SM_COLOR, 3), fpdz = declare(SM_OUTPUT, SM_PARAM, 1),
                   fpdxy = declare(SM_OUTPUT, SM_PARAM2US, 2);
    const unsigned quadric = op(SM_OP_DOT, x, ax);
    unsigned sum = op(SM_OP_MUL, attribute("pnm_alpha[0]"), op(SM_OP_ABS, op(SM_OP_NOISE, x)));
    for (int i = 1; i < 4; ++i) {
        const unsigned p = op(SM_OP_MUL, x, number(float(1u << i)));
        const std::string alpha = "pnm_alpha[" + std::to_string(i) + "]";
        sum = op(SM_OP_ADD, sum, op(SM_OP_MUL, attribute(alpha.c_str()), op(SM_OP_ABS, op(SM_OP_NOISE, p))));
    }
    const unsigned u = reg(SM_TEXCOORD, 1, op(SM_OP_ADD, quadric, sum));
    const unsigned kd = reg(SM_COLOR, 3, texture("pnm_cd", u));
    const unsigned ks = reg(SM_COLOR, 3, texture("pnm_cs", u));
    ok(smAssign(fc, op(SM_OP_ADD, fc, kd)));
    const unsigned spec =
        op(SM_OP_POW, op(SM_OP_DOT, op(SM_OP_NORMALIZE, hv), op(SM_OP_NORMALIZE, nv)), attribute("phong_exp"));
    ok(smAssign(fc, op(SM_OP_ADD, fc, op(SM_OP_MUL, ks, spec))));
    ok(smAssign(fc, op(SM_OP_MUL, fc, ec)));
    ok(smAssign(fpdz, pdz));
    ok(smAssign(fpdxy, pdxy));
    return end(s);
}

void set_matrix(const char* name, const glm::mat4& m) {
    float rows[16];
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) rows[4 * r + c] = m[c][r];
    ok(smSetAttributefv(name, 16, rows));
}

// A 16x16 RGB texture, the same texels for the C++ and the C object.
std::vector<float> texels(int n, int channels, float seed) {
    std::vector<float> t(size_t(n) * n * channels);
    for (size_t i = 0; i < t.size(); ++i) t[i] = 0.5f + 0.5f * std::sin(seed * float(i) + 0.3f);
    return t;
}

// The C++ example objects and C objects of the same names and values, for both shader pairs.
struct SmShaderApi : ::testing::Test {
    const glm::mat4 modelview =
        glm::rotate(glm::translate(glm::mat4(1), glm::vec3(0, 0, -3)), 0.4f, glm::vec3(0.3f, 1, 0.2f));
    const glm::mat4 perspective = glm::perspective(glm::radians(45.0f), 1.0f, 0.1f, 100.0f);
    const glm::mat4 quadric = glm::mat4(glm::vec4(1, 0.2f, 0, 0), glm::vec4(0.2f, 2, 0, 0), glm::vec4(0, 0, 0.5f, 0.1f),
                                        glm::vec4(0, 0, 0.1f, -1));
    const float light_color[3] = {10, 9, 8}, light_position[3] = {2, 2, 2}, phong_exp = 30,
                alpha[4] = {0.5f, 0.25f, 0.125f, 0.0625f};
    std::vector<float> kd = texels(16, 3, 0.7f), ks = texels(16, 3, 1.3f), cd = texels(16, 3, 0.2f),
                       cs = texels(16, 3, 0.9f);

    std::unique_ptr<examples::PhongAttributes> cpp_attrs;
    std::unique_ptr<examples::PhongMaterial> cpp_material;
    std::unique_ptr<examples::MarbleParameters> cpp_marble;

    void make_cpp_objects() {
        cpp_attrs = std::make_unique<examples::PhongAttributes>();
        cpp_material = std::make_unique<examples::PhongMaterial>();
        cpp_marble = std::make_unique<examples::MarbleParameters>();
        cpp_attrs->modelview = modelview;
        cpp_attrs->perspective = perspective;
        cpp_attrs->light_color = glm::vec3(light_color[0], light_color[1], light_color[2]);
        cpp_attrs->light_position = glm::vec3(light_position[0], light_position[1], light_position[2]);
        cpp_material->phong_exp = phong_exp;
        cpp_material->phong_kd.load(kd.data(), 16, 16);
        cpp_material->phong_ks.load(ks.data(), 16, 16);
        cpp_marble->quadric_coefficients = quadric;
        for (int i = 0; i < 4; ++i) cpp_marble->pnm_alpha[i] = alpha[i];
        cpp_marble->pnm_cd.load(cd.data(), 16);
        cpp_marble->pnm_cs.load(cs.data(), 16);
        cpp_marble->phong_exp = phong_exp;
    }

    void SetUp() override {
        ok(smCreateMatrixAttribute("modelview", SM_AFFINE_3X4));
        ok(smCreateMatrixAttribute("perspective", SM_PROJECTIVE_4X4));
        ok(smCreateMatrixAttribute("quadric_coefficients", SM_MATRIX_4X4));
        ok(smCreateAttribute("light_color", SM_COLOR, 3));
        ok(smCreateAttribute("light_position", SM_POINT, 3));
        ok(smCreateAttribute("phong_exp", SM_PARAM, 1));
        ok(smCreateAttributeArray("pnm_alpha", SM_PARAM, 1, 4));
        set_matrix("modelview", modelview);
        set_matrix("perspective", perspective);
        set_matrix("quadric_coefficients", quadric);
        ok(smSetAttributefv("light_color", 3, light_color));
        ok(smSetAttributefv("light_position", 3, light_position));
        ok(smSetAttributefv("phong_exp", 1, &phong_exp));
        for (int i = 0; i < 4; ++i)
            ok(smSetAttributefv(("pnm_alpha[" + std::to_string(i) + "]").c_str(), 1, &alpha[i]));
        const SmTextureSampler unorm8 = {{SM_REPEAT, SM_REPEAT, SM_REPEAT}, SM_LINEAR, SM_MIP_LINEAR, SM_TEXELS_UNORM8};
        ok(smCreateTexture("phong_kd", SM_TEXTURE_2D, 3, &unorm8));
        ok(smCreateTexture("phong_ks", SM_TEXTURE_2D, 3, &unorm8));
        ok(smCreateTexture("pnm_cd", SM_TEXTURE_1D, 3, nullptr));
        ok(smCreateTexture("pnm_cs", SM_TEXTURE_1D, 3, nullptr));
        ok(smTexImagef("phong_kd", 16, 16, 1, kd.data()));
        ok(smTexImagef("phong_ks", 16, 16, 1, ks.data()));
        ok(smTexImagef("pnm_cd", 16, 0, 0, cd.data()));
        ok(smTexImagef("pnm_cs", 16, 0, 0, cs.data()));
    }
    void TearDown() override {
        for (const char* a : {"modelview", "perspective", "quadric_coefficients", "light_color", "light_position",
                              "phong_exp", "pnm_alpha"})
            EXPECT_EQ(smDestroyAttribute(a), SM_OK) << smGetErrorString();
        for (const char* t : {"phong_kd", "phong_ks", "pnm_cd", "pnm_cs"})
            EXPECT_EQ(smDestroyTexture(t), SM_OK) << smGetErrorString();
    }

    // The sphere mesh drawn once with whatever is bound: position, normal, uv arrays as the
    // vertex shader's inputs ask (phong: ui nm pm; marble: nm pm).
    std::vector<float> draw(bool marble) {
        const examples::SphereMesh mesh = examples::make_sphere(12, 16);
        SmContext* ctx = nullptr;
        ok(smCreateContext(48, 48, 2, 0, &ctx));
        ok(smMakeCurrent(ctx));
        ok(smClearColor(0, 0, 0, 0));
        ok(smClear(SM_COLOR_BUFFER_BIT | SM_DEPTH_BUFFER_BIT));
        ok(smEnable(SM_DEPTH_TEST));
        const size_t stride = 8 * sizeof(float), count = mesh.vertex_count();
        const float* v = mesh.vertices.data();
        unsigned k = 0;
        if (!marble) ok(smParamArray(k++, 2, stride, count, v + 6));
        ok(smParamArray(k++, 3, stride, count, v + 3));
        ok(smParamArray(k++, 3, stride, count, v));
        ok(smDrawElements(SM_TRIANGLES, int(mesh.indices.size()), mesh.indices.data()));
        std::vector<float> rgba(48 * 48 * 4);
        ok(smReadColor(rgba.data()));
        smMakeCurrent(nullptr);
        smDestroyContext(ctx);
        return rgba;
    }
};

// Section 6.1, call for call as examples/shaders.hpp's brdf_vertex_shader.
unsigned c_brdf_vertex() {
    unsigned s;
    ok(smBeginShader(0, "hf0", &s));
    const unsigned ui = declare(SM_INPUT, SM_TEXCOORD, 2), t1 = declare(SM_INPUT, SM_VECTOR, 3),
                   t2 = declare(SM_INPUT, SM_VECTOR, 3), pm = declare(SM_INPUT, SM_POINT, 3);
    const unsigned vvs = declare(SM_OUTPUT, SM_VECTOR, 3), hvs = declare(SM_OUTPUT, SM_VECTOR, 3),
                   lvs = declare(SM_OUTPUT, SM_VECTOR, 3), uo = declare(SM_OUTPUT, SM_TEXCOORD, 2),
                   ec = declare(SM_OUTPUT, SM_COLOR, 3), pd = declare(SM_OUTPUT, SM_POINT, 4);
    const unsigned pv = reg(SM_POINT, 3, times("modelview", SM_MATRIX_PLAIN, pm));
    ok(smAssign(pd, times("perspective", SM_MATRIX_PLAIN, pv)));
    ok(smAssign(t1, op(SM_OP_NORMALIZE, times("modelview", SM_MATRIX_PLAIN, t1))));
    ok(smAssign(t2, op(SM_OP_NORMALIZE, times("modelview", SM_MATRIX_PLAIN, t2))));
    const unsigned nv = reg(SM_NORMAL, 3, op(SM_OP_NORMALIZE, op(SM_OP_CROSS, t1, t2)));
    const unsigned lvv = reg(SM_VECTOR, 3, op(SM_OP_SUB, attribute("light_position"), pv));
    const unsigned rsq = reg(SM_PARAM, 1, op(SM_OP_DIV, number(1), op(SM_OP_DOT, lvv, lvv)));
    ok(smAssign(lvv, op(SM_OP_MUL, lvv, op(SM_OP_SQRT, rsq))));
    const unsigned ct = reg(SM_PARAM, 1, op(SM_OP_MAX, number(0), op(SM_OP_DOT, nv, lvv)));
    ok(smAssign(ec, op(SM_OP_MUL, op(SM_OP_MUL, attribute("light_color"), rsq), ct)));
    const unsigned vv = reg(SM_VECTOR, 3, op(SM_OP_NEG, op(SM_OP_NORMALIZE, pv)));
    const unsigned hv = reg(SM_VECTOR, 3, op(SM_OP_NORMALIZE, op(SM_OP_ADD, lvv, vv)));
    // vvs = SmRegVector3f((vv|t1), (vv|t2), (vv|nv)) and likewise hvs, lvs.
    auto project = [&](unsigned out, unsigned x) {
        const unsigned parts[3] = {op(SM_OP_DOT, x, t1), op(SM_OP_DOT, x, t2), op(SM_OP_DOT, x, nv)};
        unsigned v;
        ok(smConstruct(SM_VECTOR, 3, parts, &v));
        ok(smAssign(out, reg(SM_VECTOR, 3, v)));
    };
    project(vvs, vv);
    project(hvs, hv);
    project(lvs, lvv);
    ok(smAssign(uo, ui));
    return end(s);
}

// Section 6.2 with M = 2 materials: the C++ host loop unrolled by the C caller's loop.
unsigned c_brdf_fragment(int materials) {
    unsigned s;
    ok(smBeginShader(1, "hf1", &s));
    const unsigned vv = declare(SM_INPUT, SM_VECTOR, 3), hv = declare(SM_INPUT, SM_VECTOR, 3),
                   lv = declare(SM_INPUT, SM_VECTOR, 3), u = declare(SM_INPUT, SM_TEXCOORD, 2),
                   ec = declare(SM_INPUT, SM_COLOR, 3), pdz = declare(SM_INPUT, SM_PARAM, 1),
                   pdxy = declare(SM_INPUT, SM_PARAM2US, 2);
    const unsigned fc = declare(SM_OUTPUT, SM_COLOR, 3), fpdz = declare(SM_OUTPUT, SM_PARAM, 1),
                   fpdxy = declare(SM_OUTPUT, SM_PARAM2US, 2);
    const float black[3] = {0, 0, 0};
    unsigned zero;
    ok(smConstant(SM_COLOR, 3, black, &zero));
    ok(smAssign(fc, zero));
    for (int m = 0; m < materials; ++m) {
        const std::string i = "[" + std::to_string(m) + "]";
        unsigned term = op(SM_OP_MUL, texture(("hf_mat" + i).c_str(), u), attribute(("hf_alpha" + i).c_str()));
        term = op(SM_OP_MUL, term, texture(("hf_p" + i).c_str(), vv));
        term = op(SM_OP_MUL, term, texture(("hf_q" + i).c_str(), hv));
        term = op(SM_OP_MUL, term, texture(("hf_p" + i).c_str(), lv));
        ok(smAssign(fc, op(SM_OP_ADD, fc, term)));
    }
    ok(smAssign(fc, op(SM_OP_MUL, fc, ec)));
    ok(smAssign(fpdz, pdz));
    ok(smAssign(fpdxy, pdxy));
    return end(s);
}

// How many pixels differ from the clear colour: a frame of nothing would equal any other.
int covered(const std::vector<float>& rgba) {
    int n = 0;
    for (size_t i = 0; i < rgba.size(); i += 4) n += rgba[i] != 0 || rgba[i + 1] != 0 || rgba[i + 2] != 0;
    return n;
}

}  // namespace

TEST_F(SmShaderApi, PhongGivesTheCppShadersIrAndFrame) {
    make_cpp_objects();
    const SmShader v = examples::phong_vertex_shader(*cpp_attrs), f = examples::phong_fragment_shader(*cpp_material);
    const unsigned cv = c_phong_vertex(), cf = c_phong_fragment();
    EXPECT_EQ(text(cv), v.dump());
    EXPECT_EQ(text(cf), f.dump());

    SmBindShader(v);
    SmBindShader(f);
    const std::vector<float> cpp_frame = draw(false);
    ok(smBindShader(cv));
    ok(smBindShader(cf));
    const std::vector<float> c_frame = draw(false);
    EXPECT_GT(covered(cpp_frame), 300);
    ASSERT_EQ(c_frame.size(), cpp_frame.size());
    EXPECT_EQ(std::memcmp(c_frame.data(), cpp_frame.data(), c_frame.size() * sizeof(float)), 0);
    ok(smDeleteShader(cv));
    ok(smDeleteShader(cf));
}

TEST_F(SmShaderApi, MarbleGivesTheCppShadersIrAndFrame) {
    make_cpp_objects();
    const SmShader v = examples::marble_vertex_shader(*cpp_attrs, *cpp_marble);
    SmShader f = examples::marble_fragment_shader(*cpp_marble);
    const unsigned cv = c_marble_vertex(), cf = c_marble_fragment();
    EXPECT_EQ(text(cv), v.dump());
    // C++'s turbulence() records its octaves as ops the pipeline band-limits; the C loop writes
    // them out, which is what they expand to (and, band limiting off, what the C++ shader draws).
    ir::Program expanded = f.program();
    EXPECT_TRUE(ir::expand_octaves(expanded));
    ir::optimize(expanded);
    EXPECT_EQ(text(cf), ir::print(expanded));
    f.set_band_limit(false);

    SmBindShader(v);
    SmBindShader(f);
    const std::vector<float> cpp_frame = draw(true);
    ok(smBindShader(cv));
    ok(smBindShader(cf));
    const std::vector<float> c_frame = draw(true);
    EXPECT_GT(covered(cpp_frame), 300);
    EXPECT_EQ(std::memcmp(c_frame.data(), cpp_frame.data(), c_frame.size() * sizeof(float)), 0);
    // The attributes are read when a shader is bound: changing one changes the C shaders' frame.
    const float dim[3] = {1, 1, 1};
    ok(smSetAttributefv("light_color", 3, dim));
    ok(smBindShader(cv));
    EXPECT_NE(std::memcmp(draw(true).data(), cpp_frame.data(), c_frame.size() * sizeof(float)), 0);
    ok(smDeleteShader(cv));
    ok(smDeleteShader(cf));
}

TEST_F(SmShaderApi, SeparableBrdfGivesTheCppShadersIr) {
    // The section 6 objects in both APIs, two materials: textures and attributes by the same names.
    constexpr int materials = 2;
    ok(smCreateAttributeArray("hf_alpha", SM_PARAM, 1, materials));
    const SmTextureSampler factor = {{SM_CLAMP, SM_CLAMP, SM_CLAMP}, SM_LINEAR, SM_MIP_NONE, SM_TEXELS_FLOAT32};
    for (int m = 0; m < materials; ++m) {
        const std::string i = "[" + std::to_string(m) + "]";
        ok(smCreateTexture(("hf_mat" + i).c_str(), SM_TEXTURE_2D, 1, nullptr));
        ok(smCreateTexture(("hf_p" + i).c_str(), SM_TEXTURE_CUBE, 3, &factor));
        ok(smCreateTexture(("hf_q" + i).c_str(), SM_TEXTURE_CUBE, 3, &factor));
    }
    make_cpp_objects();
    examples::BrdfMaterials cpp_brdf(materials);
    const SmShader v = examples::brdf_vertex_shader(*cpp_attrs), f = examples::brdf_fragment_shader(cpp_brdf);
    const unsigned cv = c_brdf_vertex(), cf = c_brdf_fragment(materials);
    EXPECT_EQ(text(cv), v.dump());
    EXPECT_EQ(text(cf), f.dump());
    // Not a vacuous match: the fragment program reads every material's three textures.
    for (const char* t : {"hf_mat[1]", "hf_p[1]", "hf_q[1]"}) EXPECT_NE(text(cf).find(t), std::string::npos) << t;
    ok(smDeleteShader(cv));
    ok(smDeleteShader(cf));
    ok(smDestroyAttribute("hf_alpha"));
    for (int m = 0; m < materials; ++m)
        for (const char* t : {"hf_mat", "hf_p", "hf_q"})
            ok(smDestroyTexture((t + ("[" + std::to_string(m) + "]")).c_str()));
}

// Control tokens: the C calls record what SmIF .. SmFOR record.
TEST_F(SmShaderApi, ControlFlowGivesTheCppShadersIr) {
    // clang-format off
    SmShader cpp = SmBeginShader(0, "loops"); {
        SmInputParam1f a;
        SmOutputParam1f o;
        SmRegParam1f acc = 0.0;
        SmRegParam1f i = 0.0;
        SmFOR([&] { i = 0.0; }, [&] { return i < a; }, [&] { i = i + 1.0; });
            SmIF(acc > 10.0); SmBREAK(); SmENDIF();
            SmIF(i == 2.0); SmCONTINUE(); SmENDIF();
            acc = acc + i;
        SmENDFOR();
        SmIF(acc < 5.0); o = acc;
        SmELSEIF(acc < 20.0); o = acc * 2.0;
        SmELSE(); o = -acc;
        SmENDIF();
        SmRegParam1f k = 0.0;
        SmWHILE(k < a); k = k + 1.0; SmENDWHILE();
        SmDO(); k = k - 0.5; SmUNTIL(k < 1.0 || !(k < 100.0));
        o = o + cond(k > 2.0, k, 0.0);
    } SmEndShader();
    // clang-format on

    unsigned s;
    ok(smBeginShader(0, "loops", &s));
    const unsigned a = declare(SM_INPUT, SM_PARAM, 1), o = declare(SM_OUTPUT, SM_PARAM, 1);
    const unsigned acc = reg(SM_PARAM, 1, number(0)), i = reg(SM_PARAM, 1, number(0));
    ok(smAssign(i, number(0)));
    // clang-format off
    ok(smFor(op(SM_OP_LT, i, a)));
        ok(smIf(op(SM_OP_GT, acc, number(10)))); ok(smBreak()); ok(smEndIf());
        ok(smIf(op(SM_OP_EQ, i, number(2)))); ok(smContinue()); ok(smEndIf());
        ok(smAssign(acc, op(SM_OP_ADD, acc, i)));
    ok(smForStep());
        ok(smAssign(i, op(SM_OP_ADD, i, number(1))));
    ok(smEndFor());
    ok(smIf(op(SM_OP_LT, acc, number(5)))); ok(smAssign(o, acc));
    ok(smElseIf(op(SM_OP_LT, acc, number(20)))); ok(smAssign(o, op(SM_OP_MUL, acc, number(2))));
    ok(smElse()); ok(smAssign(o, op(SM_OP_NEG, acc)));
    ok(smEndIf());
    const unsigned k = reg(SM_PARAM, 1, number(0));
    ok(smWhile(op(SM_OP_LT, k, a))); ok(smAssign(k, op(SM_OP_ADD, k, number(1)))); ok(smEndWhile());
    ok(smDo()); ok(smAssign(k, op(SM_OP_SUB, k, number(0.5f))));
    ok(smUntil(op(SM_OP_OR, op(SM_OP_LT, k, number(1)), op(SM_OP_NOT, op(SM_OP_LT, k, number(100))))));
    // clang-format on
    unsigned sel;
    ok(smOp3(SM_OP_SELECT, op(SM_OP_GT, k, number(2)), k, number(0), &sel));
    ok(smAssign(o, op(SM_OP_ADD, o, sel)));
    ok(smEndShader());
    EXPECT_EQ(text(s), cpp.dump());
    EXPECT_NE(text(s).find("loop"), std::string::npos);
    ok(smDeleteShader(s));
}

// smSaveShader / smLoadShader: the loaded shader has the same program and draws the same frame.
TEST_F(SmShaderApi, SavedAndLoadedShadersDrawTheSameFrame) {
    const unsigned cv = c_phong_vertex(), cf = c_phong_fragment();
    ok(smBindShader(cv));
    ok(smBindShader(cf));
    const std::vector<float> frame = draw(false);
    const std::string dir = ::testing::TempDir() + "/sm_shader_files";
    std::filesystem::create_directories(dir);
    ok(smSaveShader(cv, (dir + "/v.smsh").c_str()));
    ok(smSaveShader(cf, (dir + "/f.smsh").c_str()));
    unsigned lv, lf;
    ok(smLoadShader((dir + "/v.smsh").c_str(), &lv));
    ok(smLoadShader((dir + "/f.smsh").c_str(), &lf));
    EXPECT_EQ(text(lv), text(cv));
    ok(smBindShader(lv));
    ok(smBindShader(lf));
    EXPECT_EQ(draw(false), frame);
    EXPECT_EQ(smLoadShader((dir + "/missing.smsh").c_str(), &lv), SM_IO_ERROR);
    EXPECT_NE(std::string(smGetErrorString()).find("missing.smsh"), std::string::npos) << smGetErrorString();
    // A file naming an attribute this program no longer has: a name error, not an I/O one.
    {
        SmAttributeColor3f gone("sm_gone_tint");
        SmShader s = SmBeginShader(1, "sm_gone");
        {
            SmInputColor3f x;
            SmOutputColor3f c;
            c = gone * x;
        }
        SmEndShader();
        s.save(dir + "/gone.smsh");
    }
    EXPECT_EQ(smLoadShader((dir + "/gone.smsh").c_str(), &lv), SM_INVALID_NAME);
    EXPECT_NE(std::string(smGetErrorString()).find("'sm_gone_tint'"), std::string::npos) << smGetErrorString();
    for (unsigned h : {cv, cf, lv, lf}) ok(smDeleteShader(h));
    std::filesystem::remove_all(dir);
}

namespace {

// One misuse: the call (inside an open shader when `in_shader`), its code, and words its message
// must hold.
struct Misuse {
    const char* what;
    std::function<int()> call;
    int code;
    std::vector<std::string> words;
};

}  // namespace

TEST_F(SmShaderApi, MisuseReturnsTheCodeAndAMessageNamingTheFix) {
    unsigned other;
    ok(smBeginShader(0, "other", &other));
    const unsigned foreign = declare(SM_INPUT, SM_POINT, 3);
    ok(smEndShader());

    unsigned s;
    ok(smBeginShader(0, "misused", &s));
    const unsigned p = declare(SM_INPUT, SM_POINT, 3), n = declare(SM_INPUT, SM_NORMAL, 3),
                   t = declare(SM_INPUT, SM_TEXCOORD, 2);
    const unsigned out = declare(SM_OUTPUT, SM_COLOR, 3);
    const unsigned c = op(SM_OP_LT, op(SM_OP_DOT, p, p), number(1));
    unsigned r = 0;
    const int two = 2;
    const unsigned pt[] = {p, t};
    // A table, a case a row.
    // clang-format off
    const std::vector<Misuse> cases = {
        {"unknown opcode", [&] { return smOp1(12345, p, &r); }, SM_INVALID_ENUM, {"misused", "12345", "not an opcode"}},
        {"operand count", [&] { return smOp1(SM_OP_ADD, p, &r); }, SM_INVALID_VALUE, {"misused", "smOp1(SM_OP_ADD)", "takes 2 operand(s), got 1"}},
        {"widths", [&] { return smOp2(SM_OP_ADD, p, t, &r); }, SM_INVALID_TYPE, {"misused", "smOp2(SM_OP_ADD)", "operand 2 has 2 components and another 3", "smSwizzle"}},
        {"point + point", [&] { return smOp2(SM_OP_ADD, p, p, &r); }, SM_INVALID_TYPE, {"adding two Points", "subtract"}},
        {"condition as value", [&] { return smOp2(SM_OP_MUL, c, p, &r); }, SM_INVALID_TYPE, {"operand 1", "condition", "SM_OP_SELECT"}},
        {"value as condition", [&] { return smIf(p); }, SM_INVALID_TYPE, {"smIf", "3-component Point", "comparisons"}},
        {"dot widths", [&] { return smOp2(SM_OP_DOT, p, t, &r); }, SM_INVALID_TYPE, {"dot product", "one width"}},
        {"cross widths", [&] { return smOp2(SM_OP_CROSS, t, t, &r); }, SM_INVALID_TYPE, {"cross product", "3-component"}},
        {"value of another shader", [&] { return smOp1(SM_OP_NEG, foreign, &r); }, SM_INVALID_OPERATION, {"misused", "belongs to shader 'other'", "make it again"}},
        {"shader as value", [&] { return smOp1(SM_OP_NEG, other, &r); }, SM_INVALID_VALUE, {"shader handle, not a value"}},
        {"not a handle", [&] { return smOp1(SM_OP_NEG, 0xfffffff0u, &r); }, SM_INVALID_VALUE, {"not a value or variable handle"}},
        {"null result", [&] { return smOp1(SM_OP_NEG, p, nullptr); }, SM_INVALID_VALUE, {"null result pointer"}},
        {"assign to a value", [&] { return smAssign(c, p); }, SM_INVALID_VALUE, {"smAssign", "assign to a variable"}},
        {"assign widths", [&] { return smAssign(out, t); }, SM_INVALID_TYPE, {"2-component value", "3-component variable"}},
        {"swizzle component", [&] { return smSwizzle(t, 1, &two, &r); }, SM_INVALID_VALUE, {"component 2", "0..1"}},
        {"construct width", [&] { return smConstruct(SM_COLOR, 2, pt, &r); }, SM_INVALID_TYPE, {"5 components", "at most 4"}},
        {"unknown attribute", [&] { return smReadAttribute("nope", &r); }, SM_INVALID_NAME, {"misused", "smReadAttribute", "'nope'", "create it first"}},
        {"matrix read as tuple", [&] { return smReadAttribute("modelview", &r); }, SM_INVALID_TYPE, {"is a matrix", "smMatrixTimes"}},
        {"array read whole", [&] { return smReadAttribute("pnm_alpha", &r); }, SM_INVALID_NAME, {"an array", "pnm_alpha[0]"}},
        {"normal on the right", [&] { return smMatrixTimes("modelview", SM_MATRIX_PLAIN, n, &r); }, SM_INVALID_TYPE, {"Normal on the right", "smTimesMatrix"}},
        {"tuple as matrix", [&] { return smMatrixTimes("light_color", SM_MATRIX_PLAIN, p, &r); }, SM_INVALID_TYPE, {"not a matrix"}},
        {"bad form", [&] { return smMatrixTimes("modelview", 7, p, &r); }, SM_INVALID_ENUM, {"the form must be"}},
        {"texture coordinate", [&] { return smTexture("phong_kd", p, &r); }, SM_INVALID_TYPE, {"'phong_kd'", "2-component coordinate"}},
        {"unknown texture", [&] { return smTexture("nope", t, &r); }, SM_INVALID_NAME, {"no texture named 'nope'"}},
        {"else without if", [&] { return smElse(); }, SM_INVALID_OPERATION, {"misused", "smElse without a matching smIf"}},
        {"endwhile without while", [&] { return smEndWhile(); }, SM_INVALID_OPERATION, {"smEndWhile without a matching smWhile"}},
        {"break outside a loop", [&] { return smBreak(); }, SM_INVALID_OPERATION, {"smBreak outside a loop"}},
        {"nested shader", [&] { return smBeginShader(1, "inner", &r); }, SM_INVALID_OPERATION, {"inside shader 'misused'", "smEndShader"}},
        {"bind while capturing", [&] { return smBindShader(s); }, SM_INVALID_OPERATION, {"misused", "before smEndShader"}},
        {"bad storage", [&] { return smDeclare(SM_POINT, SM_POINT, 3, nullptr, &r); }, SM_INVALID_ENUM, {"storage kind"}},
        {"packed register", [&] { return smDeclare(SM_REGISTER, SM_PARAM2US, 2, nullptr, &r); }, SM_INVALID_VALUE, {"SM_PARAM2US", "inputs and outputs only"}},
        {"five components", [&] { return smDeclare(SM_INPUT, SM_POINT, 5, nullptr, &r); }, SM_INVALID_VALUE, {"1 to 4"}},
    };
    // clang-format on
    for (const Misuse& m : cases) {
        r = 0;
        EXPECT_EQ(m.call(), m.code) << m.what << ": " << smGetErrorString();
        const std::string message = smGetErrorString();
        for (const std::string& w : m.words)
            EXPECT_NE(message.find(w), std::string::npos) << m.what << ": '" << w << "' not in: " << message;
        EXPECT_EQ(r, 0u) << m.what << ": a result was written";
    }
    // Unbalanced tokens at the end: refused, and the shader stays open to be finished.
    ok(smIf(c));
    ok(smAssign(out, p));
    EXPECT_EQ(smEndShader(), SM_INVALID_OPERATION);
    EXPECT_NE(std::string(smGetErrorString()).find("smIf (close it with smEndIf) still open"), std::string::npos)
        << smGetErrorString();
    EXPECT_EQ(smEndIf(), SM_OK);
    ok(smEndShader());
    EXPECT_NE(text(s).find("if"), std::string::npos);

    // Outside a shader.
    EXPECT_EQ(smOp1(SM_OP_NEG, p, &r), SM_INVALID_OPERATION);
    EXPECT_NE(std::string(smGetErrorString()).find("outside a shader"), std::string::npos);
    EXPECT_EQ(smEndShader(), SM_INVALID_OPERATION);
    EXPECT_EQ(smIf(c), SM_INVALID_OPERATION);
    // A value of a finished shader, used in a new one.
    unsigned again;
    ok(smBeginShader(0, "again", &again));
    EXPECT_EQ(smOp1(SM_OP_NEG, p, &r), SM_INVALID_OPERATION);
    EXPECT_NE(std::string(smGetErrorString()).find("belongs to shader 'misused'"), std::string::npos)
        << smGetErrorString();
    // Deleting the shader being captured abandons it: a new one can begin.
    ok(smDeleteShader(again));
    EXPECT_EQ(smBindShader(again), SM_INVALID_VALUE);
    ok(smBeginShader(0, "after", &again));
    ok(smEndShader());
    // A parse error (a MIP-mapped lookup under control flow) ends the capture without a program.
    unsigned bad;
    ok(smBeginShader(1, "mip_under_if", &bad));
    const unsigned u = declare(SM_INPUT, SM_TEXCOORD, 2), fc = declare(SM_OUTPUT, SM_COLOR, 3);
    ok(smIf(op(SM_OP_LT, op(SM_OP_DOT, u, u), number(1))));
    ok(smAssign(fc, texture("phong_kd", u)));
    ok(smEndIf());
    EXPECT_EQ(smEndShader(), SM_SHADER_ERROR);
    EXPECT_NE(std::string(smGetErrorString()).find("mip_under_if"), std::string::npos) << smGetErrorString();
    EXPECT_EQ(smBindShader(bad), SM_SHADER_ERROR);
    EXPECT_NE(std::string(smGetErrorString()).find("define it again"), std::string::npos) << smGetErrorString();
    for (unsigned h : {other, s, again, bad}) ok(smDeleteShader(h));
    EXPECT_EQ(smDeleteShader(s), SM_INVALID_VALUE);
}
