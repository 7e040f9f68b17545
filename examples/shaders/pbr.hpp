// glTF 2.0's metallic-roughness material as smash shaders, with the BRDF of the glTF
// specification's appendix B: a Lambertian diffuse lobe and a GGX (Trowbridge-Reitz) microfacet
// specular lobe with the separable Smith-GGX visibility term, weighted by Schlick's Fresnel term.
//
//   f = (1 - F) c_diff / pi + F D V
//   F = F0 + (1 - F0) (1 - |V.H|)^5,  F0 = lerp(0.04, base, metallic),  c_diff = lerp(base, 0, metallic)
//   D = a^2 / (pi ((N.H)^2 (a^2 - 1) + 1)^2),  a = roughness^2
//   V = 1 / ((|N.L| + sqrt(a^2 + (1 - a^2)(N.L)^2)) (|N.V| + sqrt(a^2 + (1 - a^2)(N.V)^2)))
//
// Outgoing radiance: the sum over the lights of f * radiance * max(N.L, 0), plus an ambient term
// ambient * c_diff * occlusion and the emissive colour. The material is captured once per material
// with C++ ifs deciding what the shader reads: a material without a texture samples none. Its
// factors are attributes, so materials with the same maps share one kernel (a caller may mark
// them constant to fold them in, at one kernel per material). Roughness is clamped below at 0.05
// (a^2 >= 6.25e-6), so that a mirror-like material's D and V stay finite. The shaded normal is
// turned towards the viewer (every face is treated as double-sided; nothing is culled).
//
// Vertex colours (COLOR_0, glTF 3.9.2) multiply the base colour and its alpha; each map reads
// texture coordinate set 0 or 1 (its textureInfo's texCoord). Both are captured: the kernel of a
// material depends on which maps it has, which set each reads and whether its meshes have
// colours, never on its factors.
//
// Alpha (glTF 3.9.4): a = baseColorFactor.a x baseColorTexture.a x COLOR_0.a. An opaque material outputs RGB
// (alpha 1); a MASK material RGBA with alpha 1 where a >= alphaCutoff and 0 below it, for the
// compositor's alpha test (Context::alpha_test, ref 0.5) to discard; a BLEND material RGBA
// premultiplied, (RGB a, a), for "over" (blend_func(One, OneMinusSrcAlpha)).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <smash/smash.hpp>

namespace smash::examples {

// The vertex stage's attributes, shared by every material of a scene.
struct PbrAttributes {
    SmAttributeAffXform3x4f modelview{"pbr_modelview"};
    SmAttributeProjXform4x4f perspective{"pbr_perspective"};
};

// Up to max_lights lights in eye space (VCS): a point light has a position and the intensity
// colour * intensity (radiance falls off as 1 / d^2, times KHR_lights_punctual's window
// clamp(1 - (d / range)^4, 0, 1) where it has a range); a spot light is a point light times
// clamp(cos(angle to its axis) * scale + offset, 0, 1)^2, scale = 1 / (cos inner - cos outer),
// offset = -cos outer * scale; a directional light has a unit vector towards the light and its
// irradiance. The fragment shader is captured for a fixed set of lights.
struct PbrLights {
    static constexpr int max_lights = 4;
    struct One {
        bool directional = true, spot = false, ranged = false;
        std::unique_ptr<SmAttributePoint3f> position;    // point and spot lights: VCS position
        std::unique_ptr<SmAttributeVector3f> direction;  // directional: unit VCS vector towards the light;
                                                         // spot: unit VCS vector along which it shines
        std::unique_ptr<SmAttributeColor3f> color;       // colour times intensity
        std::unique_ptr<SmAttributeParam1f> inv_range2;  // ranged: 1 / range^2
        std::unique_ptr<SmAttributeParam1f> spot_scale, spot_offset;
    };
    std::vector<One> lights;
    SmAttributeColor3f ambient{"pbr_ambient"};

    void add(bool directional, bool spot = false, bool ranged = false) {
        One l;
        l.directional = directional, l.spot = spot && !directional, l.ranged = ranged && !directional;
        const std::string k = std::to_string(lights.size());
        if (directional || l.spot)
            l.direction = std::make_unique<SmAttributeVector3f>(("pbr_light_direction" + k).c_str());
        if (!directional) l.position = std::make_unique<SmAttributePoint3f>(("pbr_light_position" + k).c_str());
        if (l.ranged) l.inv_range2 = std::make_unique<SmAttributeParam1f>(("pbr_light_inv_range2_" + k).c_str());
        if (l.spot) {
            l.spot_scale = std::make_unique<SmAttributeParam1f>(("pbr_spot_scale" + k).c_str());
            l.spot_offset = std::make_unique<SmAttributeParam1f>(("pbr_spot_offset" + k).c_str());
        }
        l.color = std::make_unique<SmAttributeColor3f>(("pbr_light_color" + k).c_str());
        lights.push_back(std::move(l));
    }
};

// One material's factors and textures. Textures are RGBA float texels (colour textures already
// decoded from sRGB to linear); a null texture is not read.
struct PbrMaterial {
    SmAttributeColor3f base_color{"pbr_base_color"};
    SmAttributeParam1f metallic{"pbr_metallic"}, roughness{"pbr_roughness"};
    SmAttributeColor3f emissive{"pbr_emissive"};
    SmAttributeParam1f occlusion_strength{"pbr_occlusion_strength"}, normal_scale{"pbr_normal_scale"};
    std::shared_ptr<SmTexture2D<4>> base_color_map, metallic_roughness_map, occlusion_map, emissive_map, normal_map;
    // Captured with the shader (it decides the colour output); alpha and its cutoff are attributes.
    enum class Alpha { Opaque, Mask, Blend };
    Alpha alpha_mode = Alpha::Opaque;
    SmAttributeParam1f alpha{"pbr_alpha"}, alpha_cutoff{"pbr_alpha_cutoff"};

    // The texture coordinate set (0 or 1) each map reads, and whether COLOR_0 is an input: captured.
    int base_color_uv = 0, metallic_roughness_uv = 0, occlusion_uv = 0, emissive_uv = 0, normal_uv = 0;
    bool vertex_color = false;

    bool textured() const {
        return base_color_map || metallic_roughness_map || occlusion_map || emissive_map || normal_map;
    }
    // Whether some map reads set 1 (the stages then pass a second uv).
    bool uses_uv1() const {
        return (base_color_map && base_color_uv == 1) || (metallic_roughness_map && metallic_roughness_uv == 1) ||
               (occlusion_map && occlusion_uv == 1) || (emissive_map && emissive_uv == 1) ||
               (normal_map && normal_uv == 1);
    }
};

inline constexpr double pbr_min_roughness = 0.05;

// Vertex stage: inputs (uv if textured), (the second uv if uv1), (tangent and handedness if
// normal-mapped), (RGBA colour if colored), normal, position (world = model space here);
// outputs (uv), (uv1), (the VCS tangent, the handedness), (the colour), the VCS normal, the VCS
// position, and the clip-space position.
inline SmShader pbr_vertex_shader(const PbrAttributes& a, bool textured, bool tangents = false, bool uv1 = false,
                                  bool colored = false) {
    const auto& modelview = a.modelview;
    const auto& perspective = a.perspective;
    const std::string name = std::string(tangents   ? "pbr0_tangent"
                                         : textured ? "pbr0_uv"
                                                    : "pbr0") +
                             (uv1 ? "_uv1" : "") + (colored ? "_color" : "");
    // clang-format off
    SmShader s = SmBeginShader(0, name.c_str()); {
        std::unique_ptr<SmInputTexCoord2f> ui, ui1;
        if (textured) ui = std::make_unique<SmInputTexCoord2f>();
        if (uv1) ui1 = std::make_unique<SmInputTexCoord2f>();
        std::unique_ptr<SmInputVector3f> tm;
        std::unique_ptr<SmInputParam1f> tw;
        if (tangents) tm = std::make_unique<SmInputVector3f>(), tw = std::make_unique<SmInputParam1f>();
        std::unique_ptr<SmInputColor4f> ci;
        if (colored) ci = std::make_unique<SmInputColor4f>();
        SmInputNormal3f nm;
        SmInputPoint3f pm;
        std::unique_ptr<SmOutputTexCoord2f> uo, uo1;
        if (textured) uo = std::make_unique<SmOutputTexCoord2f>();
        if (uv1) uo1 = std::make_unique<SmOutputTexCoord2f>();
        std::unique_ptr<SmOutputVector3f> tv;
        std::unique_ptr<SmOutputParam1f> two;
        if (tangents) tv = std::make_unique<SmOutputVector3f>(), two = std::make_unique<SmOutputParam1f>();
        std::unique_ptr<SmOutputColor4f> co;
        if (colored) co = std::make_unique<SmOutputColor4f>();
        SmOutputNormal3f nv;
        SmOutputPoint3f pvo;
        SmOutputPoint4f pd;
        SmRegPoint3f pv = modelview * pm;
        pd = perspective * pv;
        nv = normalize(nm * inverse(modelview));
        pvo = pv;
        if (textured) *uo = *ui;
        if (uv1) *uo1 = *ui1;
        if (tangents) {
            *tv = normalize(modelview * *tm);  // a Vector: the matrix's linear part
            *two = *tw;
        }
        if (colored) *co = *ci;
    } SmEndShader();
    // clang-format on
    return s;
}

// Fragment stage for one material under `lights`.
inline SmShader pbr_fragment_shader(const PbrMaterial& m, const PbrLights& lights) {
    const double pi = 3.14159265358979323846;
    const bool textured = m.textured();
    const char* suffix = m.alpha_mode == PbrMaterial::Alpha::Mask    ? "_mask"
                         : m.alpha_mode == PbrMaterial::Alpha::Blend ? "_blend"
                                                                     : "";
    const bool uv1 = m.uses_uv1();
    // The maps' sets in the name too: "pbr1_tex_uv01000" reads the metallic-roughness map with set 1.
    std::string sets;
    if (uv1)
        for (int set : {m.base_color_uv, m.metallic_roughness_uv, m.occlusion_uv, m.emissive_uv, m.normal_uv})
            sets += char('0' + set);
    const std::string name = std::string(textured ? "pbr1_tex" : "pbr1") + (uv1 ? "_uv" + sets : "") +
                             (m.vertex_color ? "_color" : "") + suffix;
    // clang-format off
    SmShader s = SmBeginShader(1, name.c_str()); {
        std::unique_ptr<SmInputTexCoord2f> u, u1;
        if (textured) u = std::make_unique<SmInputTexCoord2f>();
        if (uv1) u1 = std::make_unique<SmInputTexCoord2f>();
        std::unique_ptr<SmInputVector3f> tv;
        std::unique_ptr<SmInputParam1f> tw;
        if (m.normal_map) tv = std::make_unique<SmInputVector3f>(), tw = std::make_unique<SmInputParam1f>();
        std::unique_ptr<SmInputColor4f> col;
        if (m.vertex_color) col = std::make_unique<SmInputColor4f>();
        SmInputNormal3f nv;
        SmInputPoint3f pv;
        SmInputParam1f pdz;
        SmInputParam2us pdxy;
        // The colour output: RGB for an opaque material, RGBA for the others (its first output either way).
        std::unique_ptr<SmOutputColor3f> fc3;
        std::unique_ptr<SmOutputColor4f> fc4;
        if (m.alpha_mode == PbrMaterial::Alpha::Opaque) fc3 = std::make_unique<SmOutputColor3f>();
        else fc4 = std::make_unique<SmOutputColor4f>();
        SmOutputParam1f fpdz;
        SmOutputParam2us fpdxy;

        // A map's texture coordinates: set 0 or set 1.
        auto uv = [&](int set) -> const SmInputTexCoord2f& { return set == 1 ? *u1 : *u; };
        SmRegVector3f v = -normalize(pv);
        SmRegNormal3f n0 = normalize(nv);
        if (m.normal_map) {
            // Tangent space (glTF 3.9.3): the interpolated tangent made orthogonal to the normal,
            // the bitangent cross(n, t) * w; the map's texel 2c - 1, x and y scaled.
            SmRegVector3f t = normalize(*tv - n0 * (n0 | *tv));
            SmRegVector3f b = (n0 & t) * *tw;
            SmRegColor4f c = (*m.normal_map)[uv(m.normal_uv)];
            n0 = normalize(t * ((c.x() * 2 - 1) * m.normal_scale) + b * ((c.y() * 2 - 1) * m.normal_scale) +
                           n0 * (c.z() * 2 - 1));
        }
        SmRegNormal3f n = cond((n0 | v) < 0, -n0, n0);  // double-sided: face the viewer
        SmRegColor3f base = m.base_color;
        if (m.base_color_map) base = base * (*m.base_color_map)[uv(m.base_color_uv)](0, 1, 2);
        if (m.vertex_color) base = base * (*col)(0, 1, 2);
        SmRegParam1f metallic = m.metallic, roughness = m.roughness;
        if (m.metallic_roughness_map) {
            SmRegColor4f mr = (*m.metallic_roughness_map)[uv(m.metallic_roughness_uv)];
            roughness = roughness * mr.y();
            metallic = metallic * mr.z();
        }
        roughness = max(roughness, pbr_min_roughness);
        SmRegParam1f alpha = roughness * roughness;
        SmRegParam1f a2 = alpha * alpha;
        SmRegColor3f f0 = SmColor3f(0.04, 0.04, 0.04) * (1 - metallic) + base * metallic;
        SmRegColor3f c_diff = base * (1 - metallic);
        SmRegParam1f n_v = max(0, (n | v));
        SmRegParam1f vis_v = n_v + sqrt(a2 + (1 - a2) * n_v * n_v);
        SmRegParam1f occlusion = 1;
        if (m.occlusion_map) occlusion = 1 + m.occlusion_strength * ((*m.occlusion_map)[uv(m.occlusion_uv)].x() - 1);
        SmRegColor3f fc = lights.ambient * c_diff * occlusion;
        for (const PbrLights::One& light : lights.lights) {  // unrolled: one block per light
            SmRegVector3f l;
            SmRegColor3f radiance;
            if (light.directional) {
                l = *light.direction;
                radiance = *light.color;
            } else {
                SmRegVector3f d = *light.position - pv;
                SmRegParam1f inv_d2 = 1.0 / (d | d);
                l = d * sqrt(inv_d2);
                radiance = *light.color * inv_d2;
                if (light.ranged) {
                    SmRegParam1f q = (d | d) * *light.inv_range2;  // (d / range)^2
                    radiance = radiance * clamp(1 - q * q, 0, 1);
                }
                if (light.spot) {
                    SmRegParam1f a = clamp(-(*light.direction | l) * *light.spot_scale + *light.spot_offset, 0, 1);
                    radiance = radiance * (a * a);
                }
            }
            SmRegVector3f h = normalize(l + v);
            SmRegParam1f n_l = max(0, (n | l));
            SmRegParam1f n_h = max(0, (n | h));
            SmRegParam1f v_h = max(0, (v | h));
            SmRegColor3f fresnel = f0 + (SmColor3f(1, 1, 1) - f0) * pow(1 - v_h, 5);
            SmRegParam1f q = n_h * n_h * (a2 - 1) + 1;
            SmRegParam1f dist = a2 / (pi * q * q);
            SmRegParam1f vis = 1.0 / ((n_l + sqrt(a2 + (1 - a2) * n_l * n_l)) * vis_v);
            SmRegColor3f f = (SmColor3f(1, 1, 1) - fresnel) * c_diff * (1 / pi) + fresnel * (dist * vis);
            fc += f * radiance * n_l;
        }
        SmRegColor3f emissive = m.emissive;
        if (m.emissive_map) emissive = emissive * (*m.emissive_map)[uv(m.emissive_uv)](0, 1, 2);
        fc += emissive;
        if (fc3) {
            *fc3 = fc;
        } else {
            SmRegParam1f a = m.alpha;
            if (m.base_color_map) a = a * (*m.base_color_map)[uv(m.base_color_uv)].w();
            if (m.vertex_color) a = a * (*col).w();
            if (m.alpha_mode == PbrMaterial::Alpha::Mask) {
                SmRegParam1f kept = 1, dropped = 0;
                *fc4 = SmRegColor4f(fc.x(), fc.y(), fc.z(), cond(a < m.alpha_cutoff, dropped, kept));
            } else {
                *fc4 = SmRegColor4f(fc.x() * a, fc.y() * a, fc.z() * a, a);
            }
        }
        fpdz = pdz;
        fpdxy = pdxy;
    } SmEndShader();
    // clang-format on
    return s;
}

}  // namespace smash::examples
