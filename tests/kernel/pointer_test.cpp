// Operators and functions on pointers to attributes and values (frontend/pointers.hpp): a shader
// written with pointers records the same program as the one written with the objects.
#include <gtest/gtest.h>

#include <memory>
#include <string>

#include "smash/smash.hpp"

namespace smash {
namespace {

struct Objects {
    SmAttributeAffXform3x4f modelview{"pt_modelview"};
    SmAttributeProjXform4x4f perspective{"pt_perspective"};
    SmAttributeColor3f light_color{"pt_light_color"};
    SmAttributePoint3f light_position{"pt_light_position"};
    SmAttributeParam1f exponent{"pt_exponent"};
};

// The paper's Phong vertex shader (5.1) plus a little of everything, once with the objects and
// once with pointers to them in every place C++ allows.
template <bool Pointers>
SmShader shader(Objects& o) {
    auto* mv = &o.modelview;
    auto* persp = &o.perspective;
    auto* lc = &o.light_color;
    auto* lp = &o.light_position;
    auto* ex = &o.exponent;
    auto pick = [](auto* p) -> decltype(auto) {
        if constexpr (Pointers) return p;
        else return (*p);
    };
    SmShader s = SmBeginShader(0, Pointers ? "with_pointers" : "with_objects");
    {
        SmInputNormal3f nm;
        SmInputPoint3f pm;
        SmOutputColor3f ec;
        SmOutputNormal3f nv;
        SmOutputParam1f k;
        SmOutputPoint4f pd;
        SmRegPoint3f pv = pick(mv) * pm;
        pd = pick(persp) * pv;
        nv = normalize(nm * inverse(pick(mv)));
        SmRegVector3f lvv = pick(lp) - pv;
        SmRegParam1f rsq = 1.0 / (lvv | lvv);
        lvv *= sqrt(rsq);
        SmRegParam1f ct = max(0, (nv | lvv));
        ec = pick(lc) * rsq * ct;
        ec += pick(lc);
        SmRegColor3f copy = pick(lc);
        ec *= copy;
        k = pow(pick(ex), 2.0) + clamp(ct, 0.0, pick(ex)) + length(pick(lp)) + (pick(lp) | lvv);
        k += pick(ex);
    }
    SmEndShader();
    return s;
}

std::string body(const SmShader& s) {
    const std::string d = s.dump();
    return d.substr(d.find('\n'));  // without the name line
}

TEST(Pointers, RecordTheSameProgramAsTheObjects) {
    Objects o;
    const std::string objects = body(shader<false>(o)), pointers = body(shader<true>(o));
    EXPECT_EQ(pointers, objects);
    EXPECT_NE(objects.find("uniform"), std::string::npos);
}

TEST(Pointers, AttributesMadeWithNew) {
    auto tint = std::make_unique<SmAttributeColor3f>("pt_tint");
    SmAttributeColor3f* raw = tint.get();
    SmShader s = SmBeginShader(0, "tinted");
    {
        SmInputColor3f c;
        SmOutputColor3f o;
        o = raw * c;
        o = c * raw;
    }
    SmEndShader();
    *raw = glm::vec3(1, 2, 3);
    const ShaderKernel k = s.compile();
    const float x[3] = {2, 3, 4};
    float r[3] = {};
    const float* in[3] = {&x[0], &x[1], &x[2]};
    float* out[3] = {&r[0], &r[1], &r[2]};
    const UniformSnapshot u = k.uniforms();
    k.run(in, out, 1, u.data());
    EXPECT_EQ(r[0], 2.0f);
    EXPECT_EQ(r[1], 6.0f);
    EXPECT_EQ(r[2], 12.0f);
}

TEST(Pointers, NullIsAnError) {
    SmAttributeColor3f* none = nullptr;
    SmShader s = SmBeginShader(0, "null");
    SmInputColor3f c;
    SmOutputColor3f o;
    EXPECT_THROW(o = none * c, Error);
    EXPECT_THROW(o = none, Error);
    o = c;
    SmEndShader();
}

}  // namespace
}  // namespace smash
