// Each misuse of the DSL gives a smash::Error whose message names the problem and the fix.
#include <gtest/gtest.h>

#include <glm/glm.hpp>

#include <smash/error.hpp>
#include <smash/frontend/attribute.hpp>
#include <smash/frontend/control.hpp>
#include <smash/frontend/operators.hpp>
#include <smash/frontend/shader.hpp>
#include <smash/frontend/value.hpp>
#include <smash/frontend/variable.hpp>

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

// Leaves no capture open after a failing test body.
void end_if_open() {
    try {
        SmEndShader();
    } catch (const Error&) {}
}

}  // namespace

TEST(DslErrors, InputOutsideShader) {
    expect_error([] { SmInputNormal3f n; }, {"outside a shader", "SmBeginShader"});
    expect_error([] { SmOutputColor3f c; }, {"outside a shader"});
    expect_error([] { SmRegParam1f r; }, {"outside a shader"});
}

TEST(DslErrors, NestedBeginShader) {
    SmBeginShader(0, "outer");
    expect_error([] { SmBeginShader(1, "inner"); }, {"outer", "do not nest", "SmEndShader"});
    SmOutputParam1f o;
    SmEndShader();
}

TEST(DslErrors, EndWithoutBegin) {
    expect_error([] { SmEndShader(); }, {"without SmBeginShader"});
}

TEST(DslErrors, RegisterUsedInAnotherShader) {
    SmShader a = SmBeginShader(0, "first");
    SmInputParam1f x;
    SmOutputParam1f o;
    SmExpr<SmKind::Param, 1> kept = x * 2.0;
    o = kept;
    SmEndShader();
    SmBeginShader(0, "second");
    {
        SmOutputParam1f o2;
        expect_error([&] { o2 = kept + 1.0; }, {"second", "another shader"});
    }
    end_if_open();
}

TEST(DslErrors, VariableOfAnotherShader) {
    SmBeginShader(0, "owner");
    SmInputParam3f v;
    SmOutputParam3f o;
    o = v;
    SmEndShader();
    SmBeginShader(0, "thief");
    {
        SmInputParam3f w;  // slot 0 here too: the check is by shader, not by index
        SmOutputParam3f o2;
        expect_error([&] { o2 = v; }, {"thief", "another shader"});
        expect_error([&] { o = w; }, {"thief", "another shader"});
    }
    end_if_open();
}

TEST(DslErrors, VariableReadAfterItsShaderEnded) {
    SmBeginShader(0, "owner");
    SmInputParam3f v;
    SmOutputParam3f o;
    o = v;
    SmEndShader();
    expect_error([&] { [[maybe_unused]] SmExpr<SmKind::Param, 3> e = v; }, {"outside a shader"});
}

TEST(DslErrors, MoreThan255Words) {
    SmBeginShader(0, "wide");
    std::vector<std::unique_ptr<SmInputParam4f>> inputs;
    for (int i = 0; i < 63; ++i) inputs.push_back(std::make_unique<SmInputParam4f>());  // 252 words
    SmInputParam3f last3;                                                               // 255 words: fine
    expect_error([] { SmInputParam1f one_more; }, {"wide", "255", "Param2us"});
    end_if_open();
}

TEST(DslErrors, BadSwizzleComponent) {
    SmBeginShader(0, "swz");
    SmInputParam2f x;
    SmOutputParam1f o;
    expect_error([&] { o = x(2); }, {"swz", "component 2", "does not exist"});
    end_if_open();
}

TEST(DslErrors, UsingAnUnfinishedShader) {
    SmShader s = SmBeginShader(0, "open");
    expect_error([&] { s.program(); }, {"open", "before SmEndShader"});
    SmOutputParam1f o;
    SmEndShader();
    expect_error([] { SmShader().program(); }, {"empty SmShader"});
}
