// Checked mode (the paper's "test mode"): parameter calls against the bound vertex shader's
// declared inputs, first mismatch reported; the default mode trusts the calls.
#include <gtest/gtest.h>

#include <cstdlib>

#include "pipeline/pipeline_helpers.hpp"
#include "sphere_scene.hpp"

using namespace smash;
using namespace smash::pipeline;

namespace {

using ir::Semantic;

struct Checked : ::testing::Test {
    examples::SphereScene scene{4, 4};  // phong0: TexCoord2f ui, Normal3f nm, Point3f pm
    std::unique_ptr<Context> make(bool checked) {
        ContextOptions o;
        o.width = o.height = 32;
        o.checked = checked;
        auto c = std::make_unique<Context>(o);
        scene.bind(*c);
        return c;
    }
    const float uv[2] = {0.5f, 0.5f}, n[3] = {0, 0, 1}, p[3] = {0, 0, 0}, p4[4] = {0, 0, 0, 1};
};

std::string message(const std::function<void()>& f) {
    try {
        f();
    } catch (const Error& e) {
        return e.what();
    }
    return "";
}

}  // namespace

TEST_F(Checked, ReportsAWrongKindAtTheFirstMismatchingCall) {
    auto c = make(true);
    c->begin(Primitive::Triangles);
    const std::string m = message([&] { c->param(n, 3, Semantic::Normal, "smNormal3fv"); });
    EXPECT_NE(m.find("checked mode"), std::string::npos) << m;
    EXPECT_NE(m.find("vertex 0"), std::string::npos) << m;
    EXPECT_NE(m.find("smNormal3fv"), std::string::npos) << m;
    EXPECT_NE(m.find("phong0"), std::string::npos) << m;
    EXPECT_NE(m.find("input 0"), std::string::npos) << m;
    EXPECT_NE(m.find("TexCoord2f"), std::string::npos) << m;

    // The failed call changed nothing: the right sequence goes on from there.
    c->param(uv, 2, Semantic::TexCoord, "smTexCoord2fv");
    const std::string m2 = message([&] { c->param(n, 3, Semantic::Color, "smColor3fv"); });
    EXPECT_NE(m2.find("input 1"), std::string::npos) << m2;
    EXPECT_NE(m2.find("Normal3f"), std::string::npos) << m2;
    EXPECT_NE(m2.find("Color3f"), std::string::npos) << m2;
    c->param(n, 3, Semantic::Param, "smParam3fv");  // the generic call matches any kind
    const std::string m3 = message([&] { c->vertex(p4, 4, "smVertex4fv"); });
    EXPECT_NE(m3.find("Point3f"), std::string::npos) << m3;
    EXPECT_NE(m3.find("Point4f"), std::string::npos) << m3;
    c->vertex(p, 3, "smVertex3fv");
    EXPECT_EQ(message([&] { c->param(uv, 2, Semantic::TexCoord, "smTexCoord2fv"); }), "");
}

TEST_F(Checked, ReportsTooFewAndTooManyParameters) {
    auto c = make(true);
    c->begin(Primitive::Triangles);
    c->param(uv, 2, Semantic::TexCoord, "smTexCoord2fv");
    const std::string few = message([&] { c->vertex(p, 3, "smVertex3fv"); });
    EXPECT_NE(few.find("2 parameter input(s)"), std::string::npos) << few;
    EXPECT_NE(few.find("1 parameter call(s)"), std::string::npos) << few;
    c->param(n, 3, Semantic::Normal, "smNormal3fv");
    const std::string many = message([&] { c->param(n, 3, Semantic::Vector, "smVector3fv"); });
    EXPECT_NE(many.find("parameter call 3"), std::string::npos) << many;
}

TEST_F(Checked, DefaultModeTrustsKindsButNotPacketSizes) {
    auto c = make(false);
    EXPECT_FALSE(c->checked());
    c->clear(true, true);
    c->begin(Primitive::Triangles);
    const float a[3] = {-1, -1, -1.5f}, b[3] = {1, -1, -1.5f}, d[3] = {0, 1, -1.5f};
    for (const float* q : {a, b, d}) {
        c->param(uv, 2, Semantic::Color, "smParam2fv");
        c->param(n, 3, Semantic::Vector, "smVector3fv");  // wrong kind, right width: trusted
        c->vertex(q, 3, "smVertex3fv");
    }
    c->end();
    EXPECT_EQ(c->stats().triangles_in, 1u);
    EXPECT_GT(c->stats().fragments_written, 0u);
    c->begin(Primitive::Triangles);
    c->param(uv, 2, Semantic::TexCoord, "smTexCoord2fv");
    const std::string m = message([&] { c->vertex(p, 3, "smVertex3fv"); });
    EXPECT_NE(m.find("SMASH_CHECKED=1"), std::string::npos) << m;
}

TEST_F(Checked, EnvironmentVariableAndCApiFlagTurnItOn) {
    ::setenv("SMASH_CHECKED", "1", 1);
    EXPECT_TRUE(make(false)->checked());
    ::unsetenv("SMASH_CHECKED");
    EXPECT_FALSE(make(false)->checked());

    // The C API's contexts draw with the shaders SmBindShader bound.
    SmBindShader(scene.vertex_shader);
    SmBindShader(scene.fragment_shader);
    SmContext* ctx = nullptr;
    ASSERT_EQ(smCreateContext(16, 16, 1, SM_CONTEXT_CHECKED, &ctx), SM_OK);
    smMakeCurrent(ctx);
    ASSERT_EQ(smBegin(SM_TRIANGLES), SM_OK);
    EXPECT_EQ(smNormal3fv(n), SM_SHADER_ERROR);
    EXPECT_NE(std::string(smGetErrorString()).find("TexCoord2f"), std::string::npos) << smGetErrorString();
    EXPECT_EQ(smTexCoord2fv(uv), SM_OK);
    smDestroyContext(ctx);
}

TEST_F(Checked, VertexArraysMustMatchTheInputs) {
    auto c = make(true);
    c->param_pointer(3, 2, 0, scene.mesh.vertices.data());  // a fourth array for a shader with 3 inputs
    const std::string m = message([&] { c->draw_arrays(Primitive::Triangles, 0, 3); });
    EXPECT_NE(m.find("3 input(s)"), std::string::npos) << m;
    auto u = make(false);
    u->param_pointer(1, 2, 32, scene.mesh.vertices.data());  // a Normal3f input fed 2 floats
    const std::string m2 = message([&] { u->draw_arrays(Primitive::Triangles, 0, 3); });
    EXPECT_NE(m2.find("Normal3f"), std::string::npos) << m2;
}

// An array an earlier draw set and this one's shader does not read is left alone, as GL leaves an
// enabled array no shader reads: a scene drawing a 3-input shader, then a 2-input one, draws in
// checked mode (the showcase did not). Set again for the 2-input draw, it is refused.
TEST_F(Checked, ArraysAnEarlierDrawLeftAreNotThisDrawsMistake) {
    auto c = make(true);
    scene.frame(*c);                      // phong0: arrays 0, 1 and 2
    c->bind(test::pass_vertex_shader());  // TexCoord2f, Point4f
    c->bind(test::uv_fragment_shader());
    const float tri[3][6] = {{0, 0, -1, -1, 0, 1}, {1, 0, 1, -1, 0, 1}, {0, 1, -1, 1, 0, 1}};
    auto two_arrays = [&] {
        c->param_pointer(0, 2, sizeof tri[0], &tri[0][0], 3);
        c->param_pointer(1, 4, sizeof tri[0], &tri[0][2], 3);
    };
    two_arrays();
    EXPECT_EQ(message([&] { c->draw_arrays(Primitive::Triangles, 0, 3); }), "") << "array 2 is phong0's, left over";
    two_arrays();
    c->param_pointer(2, 2, sizeof tri[0], &tri[0][0], 3);
    const std::string m = message([&] { c->draw_arrays(Primitive::Triangles, 0, 3); });
    EXPECT_NE(m.find("set array 2 for this draw"), std::string::npos) << m;
}
