// A thin glass shell as smash shaders, drawn blended over what is behind it: its reflectance is
// Schlick's Fresnel term F = f0 + (1 - f0) (1 - |N.V|)^5, which is also its coverage (alpha),
// and its colour, premultiplied as the framebuffer and OpenEXR keep it, is F times a tint plus a
// Blinn-Phong highlight of the light (added light, so it is not multiplied by alpha). Drawn with
// blend_func(One, OneMinusSrcAlpha) ("over"), back faces first, then front faces, without depth
// writes: each pixel shows the glass in front of it over the far wall of the glass over the
// scene. |N.V| makes the inner face (seen from inside) as reflective as the outer.
#pragma once

#include <smash/smash.hpp>

#include "../shaders.hpp"

namespace smash::examples {

struct GlassMaterial {
    SmAttributeColor3f glass_tint{"glass_tint"};            // reflected colour
    SmAttributeParam1f glass_f0{"glass_f0"};                // reflectance facing the viewer
    SmAttributeColor3f glass_highlight{"glass_highlight"};  // the highlight's colour
};

inline constexpr int glass_exponent = 60;  // the highlight's Blinn-Phong exponent

// Inputs nm, pm; outputs the VCS normal, the view vector (to the eye) and the half vector.
inline SmShader glass_vertex_shader(const PhongAttributes& a) {
    const auto& modelview = a.modelview;
    const auto& perspective = a.perspective;
    const auto& light_position = a.light_position;
    // clang-format off
    SmShader glass0 = SmBeginShader(0, "glass0"); {
        SmInputNormal3f nm;
        SmInputPoint3f pm;
        SmOutputNormal3f nv;
        SmOutputVector3f vv;
        SmOutputVector3f hv;
        SmOutputPoint4f pd;
        SmRegPoint3f pv = modelview * pm;
        pd = perspective * pv;
        nv = normalize(nm * inverse(modelview));
        vv = -normalize(pv);
        hv = normalize(normalize(light_position - pv) + vv);
    } SmEndShader();
    // clang-format on
    return glass0;
}

inline SmShader glass_fragment_shader(const GlassMaterial& m) {
    const auto& glass_tint = m.glass_tint;
    const auto& glass_f0 = m.glass_f0;
    const auto& glass_highlight = m.glass_highlight;
    // clang-format off
    SmShader glass1 = SmBeginShader(1, "glass1"); {
        SmInputNormal3f nv;
        SmInputVector3f vv;
        SmInputVector3f hv;
        SmInputParam1f pdz;
        SmInputParam2us pdxy;
        SmOutputColor4f fc;
        SmOutputParam1f fpdz;
        SmOutputParam2us fpdxy;
        SmRegNormal3f n = normalize(nv);
        SmRegParam1f facing = abs(n | normalize(vv));
        SmRegParam1f fresnel = glass_f0 + (1 - glass_f0) * pow(1 - facing, 5);
        SmRegColor3f c = glass_tint * fresnel + glass_highlight * pow(max(0, n | normalize(hv)), glass_exponent);
        fc = SmRegColor4f(c.x(), c.y(), c.z(), fresnel);
        fpdz = pdz;
        fpdxy = pdxy;
    } SmEndShader();
    // clang-format on
    return glass1;
}

}  // namespace smash::examples
