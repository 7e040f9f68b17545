// Misuse found when a shader is compiled or its uniforms are loaded: a smash::Error whose message
// names the problem and the fix.
#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <smash/smash.hpp>

using namespace smash;

namespace {

// Runs f, expects a smash::Error whose message contains every fragment.
template <class F>
void expect_error(F&& f, std::initializer_list<const char*> fragments) {
    try {
        f();
        ADD_FAILURE() << "no smash::Error thrown";
    } catch (const Error& e) {
        const std::string m = e.what();
        for (const char* frag : fragments) EXPECT_NE(m.find(frag), std::string::npos) << "message: " << m;
    }
}

}  // namespace

TEST(DslErrors, DestroyedAttribute) {
    auto attr = std::make_unique<SmAttributeParam1f>("gone");
    SmShader s = SmBeginShader(0, "uses_gone");
    {
        SmInputParam1f x;
        SmOutputParam1f o;
        o = x * *attr;
    }
    SmEndShader();
    ShaderKernel k = s.compile();
    attr.reset();
    expect_error([&] { k.uniforms(); }, {"uses_gone", "destroyed"});
}

TEST(DslErrors, SingularInverse) {
    SmAttributeMatrix4x4f m("flat");
    m = glm::mat4(0.0f);
    SmShader s = SmBeginShader(0, "inv");
    {
        SmInputParam4f v;
        SmOutputParam4f o;
        o = inverse(m) * v;
    }
    SmEndShader();
    expect_error([&] { s.compile().uniforms(); }, {"inv", "flat", "singular"});
}

TEST(DslErrors, UnsupportedWidth) {
    SmShader s = SmBeginShader(0, "w");
    {
        SmInputParam1f x;
        SmOutputParam1f o;
        o = x;
    }
    SmEndShader();
    expect_error([&] { s.compile({5}); }, {"width 5", "not supported"});
}
