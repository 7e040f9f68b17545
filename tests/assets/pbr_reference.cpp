#include "pbr_reference.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include "paper_shaders.hpp"

namespace smash::reference {

namespace {

glm::dvec3 vec3(const std::array<float, 3>& a) { return {a[0], a[1], a[2]}; }

double srgb_decode(uint8_t v) {
    const double c = v / 255.0;
    return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

// A material texture as GL samples it (trilinear, repeat: the sampler the tests' files give).
std::shared_ptr<const Texture> texture(const assets::Texture& t) {
    std::vector<float> f(t.rgba8.size());
    for (size_t i = 0; i < f.size(); ++i)
        f[i] = float(t.srgb && i % 4 != 3 ? srgb_decode(t.rgba8[i]) : t.rgba8[i] / 255.0);
    const Wrap wrap = t.wrap_s == ir::Wrap::Clamp ? Wrap::Clamp : Wrap::Repeat;
    return std::make_shared<Texture>(f.data(), t.width, t.height, 4,
                                     TextureFormat{wrap, t.mip != ir::MipFilter::None, false});
}

struct Light {
    bool directional, spot, ranged;
    glm::dvec3 position_or_direction, color, spot_direction;
    double inv_range2, spot_scale, spot_offset;
};

}  // namespace

Draw pbr_draw(const examples::AssetScene& scene, size_t mesh_index, int width, int height) {
    const assets::Mesh& mesh = scene.asset.meshes[mesh_index];
    const examples::AssetScene::Pass& pass = scene.passes[size_t(scene.mesh_pass[mesh_index])];
    const examples::PbrMaterial& m = *pass.pbr;
    const glm::dmat4 modelview(scene.pbr_attrs.modelview.value()), perspective(scene.pbr_attrs.perspective.value());
    const glm::dmat3 normal_matrix = glm::transpose(glm::inverse(glm::dmat3(modelview)));
    const bool textured = pass.textured, tangents = pass.tangents, uv1 = pass.uv1, colored = pass.colored;
    const glm::dmat3 linear(modelview);

    // Varyings: (uv), (uv1), (tv, w), (rgba), nv, pv.
    const int o_uv1 = textured ? 2 : 0, o_t = o_uv1 + (uv1 ? 2 : 0), o_c = o_t + (tangents ? 4 : 0),
              o = o_c + (colored ? 4 : 0);
    Draw d;
    d.varyings = o + 6;
    d.indices = mesh.indices;
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        const float* p = &mesh.positions[3 * v];
        const float* n = &mesh.normals[3 * v];
        const glm::dvec3 pv(modelview * glm::dvec4(p[0], p[1], p[2], 1));
        d.vertices.push_back(to_window(perspective * glm::dvec4(pv, 1), width, height));
        const glm::dvec3 nv = glm::normalize(normal_matrix * glm::dvec3(n[0], n[1], n[2]));
        if (textured)
            d.attributes.insert(d.attributes.end(), {mesh.uvs.empty() ? 0.0 : mesh.uvs[2 * v],
                                                     mesh.uvs.empty() ? 0.0 : mesh.uvs[2 * v + 1]});
        if (uv1)
            d.attributes.insert(d.attributes.end(), {mesh.uvs1.empty() ? 0.0 : mesh.uvs1[2 * v],
                                                     mesh.uvs1.empty() ? 0.0 : mesh.uvs1[2 * v + 1]});
        if (tangents) {
            const float* t = &mesh.tangents[4 * v];
            const glm::dvec3 tv = glm::normalize(linear * glm::dvec3(t[0], t[1], t[2]));
            d.attributes.insert(d.attributes.end(), {tv.x, tv.y, tv.z, double(t[3])});
        }
        if (colored)
            for (int k = 0; k < 4; ++k)
                d.attributes.push_back(mesh.colors.empty() ? 1.0 : double(mesh.colors[4 * v + size_t(k)]));
        d.attributes.insert(d.attributes.end(), {nv.x, nv.y, nv.z, pv.x, pv.y, pv.z});
    }

    // The material: factors as the scene loaded them, maps from the file's texels.
    const int mat = scene.mesh_pass[mesh_index];
    const assets::Material material =
        size_t(mat) < scene.asset.materials.size() ? scene.asset.materials[size_t(mat)] : assets::Material{};
    auto map = [&](int index) { return index >= 0 ? texture(scene.asset.textures[size_t(index)]) : nullptr; };
    const bool mtl = material.model == assets::Material::Model::Phong;
    const auto base_map = map(mtl ? material.kd_texture : material.base_color_texture);
    const auto mr_map = mtl ? nullptr : map(material.metallic_roughness_texture);
    const auto ao_map = mtl ? nullptr : map(material.occlusion_texture);
    const auto emissive_map = mtl ? nullptr : map(material.emissive_texture);
    const auto normal_map = map(material.normal_texture);  // MTL: norm or map_Bump
    const int base_uv = mtl ? 0 : material.base_color_uv, mr_uv = material.metallic_roughness_uv,
              ao_uv = material.occlusion_uv, emissive_uv = material.emissive_uv,
              normal_uv = mtl ? 0 : material.normal_uv;
    const double normal_scale = m.normal_scale.value()[0];
    const glm::dvec3 base_factor = vec3(m.base_color.value()), emissive_factor = vec3(m.emissive.value());
    const double metallic_factor = m.metallic.value()[0], roughness_factor = m.roughness.value()[0];
    const double ao_strength = m.occlusion_strength.value()[0];
    std::vector<Light> lights;
    for (const examples::PbrLights::One& l : scene.lights.lights)
        lights.push_back(
            {l.directional, l.spot, l.ranged, vec3(l.directional ? l.direction->value() : l.position->value()),
             vec3(l.color->value()), l.spot ? vec3(l.direction->value()) : glm::dvec3(0),
             l.ranged ? double(l.inv_range2->value()[0]) : 0.0, l.spot ? double(l.spot_scale->value()[0]) : 0.0,
             l.spot ? double(l.spot_offset->value()[0]) : 0.0});
    const glm::dvec3 ambient = vec3(scene.lights.ambient.value());

    const double alpha_factor = m.alpha.value()[0], cutoff = m.alpha_cutoff.value()[0];
    // The outgoing radiance and glTF's alpha (baseColorFactor.a x baseColorTexture.a).
    const auto rgba = [=](const Fragment& f) {
        // A map's texture coordinates (set 0 or 1) and their screen derivatives.
        auto sample = [&](const std::shared_ptr<const Texture>& t, int set) {
            const int k = set == 1 ? o_uv1 : 0;
            const glm::dvec2 uv(f.v[k], f.v[k + 1]), uv_dx(f.dx[k], f.dx[k + 1]), uv_dy(f.dy[k], f.dy[k + 1]);
            return t->sample(uv, t->lambda(uv_dx, uv_dy));
        };
        const glm::dvec3 pv(f.v[o + 3], f.v[o + 4], f.v[o + 5]);
        const glm::dvec3 v = -glm::normalize(pv);
        glm::dvec3 n = glm::normalize(glm::dvec3(f.v[o], f.v[o + 1], f.v[o + 2]));
        if (normal_map) {  // glTF 3.9.3: tangent space from the interpolated tangent and normal
            const glm::dvec3 tv(f.v[o_t], f.v[o_t + 1], f.v[o_t + 2]);
            const glm::dvec3 t = glm::normalize(tv - n * glm::dot(n, tv)), b = glm::cross(n, t) * f.v[o_t + 3];
            const glm::dvec4 c = sample(normal_map, normal_uv);
            n = glm::normalize(t * ((2 * c.x - 1) * normal_scale) + b * ((2 * c.y - 1) * normal_scale) +
                               n * (2 * c.z - 1));
        }
        if (glm::dot(n, v) < 0) n = -n;
        glm::dvec3 base = base_factor;
        double alpha = alpha_factor;
        if (base_map) {
            const glm::dvec4 texel = sample(base_map, base_uv);
            base *= glm::dvec3(texel), alpha *= texel.a;
        }
        if (colored) {  // COLOR_0 (glTF 3.9.2)
            base *= glm::dvec3(f.v[o_c], f.v[o_c + 1], f.v[o_c + 2]);
            alpha *= f.v[o_c + 3];
        }
        double metallic = metallic_factor, roughness = roughness_factor;
        if (mr_map) {
            const glm::dvec4 mr = sample(mr_map, mr_uv);
            roughness *= mr.y, metallic *= mr.z;
        }
        roughness = std::max(roughness, examples::pbr_min_roughness);
        const double a2 = std::pow(roughness, 4);
        const glm::dvec3 f0 = glm::mix(glm::dvec3(0.04), base, metallic), c_diff = base * (1 - metallic);
        const double n_v = std::max(0.0, glm::dot(n, v));
        double occlusion = 1;
        if (ao_map) occlusion = 1 + ao_strength * (sample(ao_map, ao_uv).x - 1);
        glm::dvec3 c = ambient * c_diff * occlusion;
        for (const Light& light : lights) {
            glm::dvec3 l, radiance;
            if (light.directional) {
                l = light.position_or_direction, radiance = light.color;
            } else {
                const glm::dvec3 dl = light.position_or_direction - pv;
                l = glm::normalize(dl), radiance = light.color / glm::dot(dl, dl);
                // KHR_lights_punctual: the range's window and the spot's smooth cone.
                if (light.ranged) {
                    const double q = glm::dot(dl, dl) * light.inv_range2;
                    radiance *= std::clamp(1 - q * q, 0.0, 1.0);
                }
                if (light.spot) {
                    const double a =
                        std::clamp(glm::dot(light.spot_direction, -l) * light.spot_scale + light.spot_offset, 0.0, 1.0);
                    radiance *= a * a;
                }
            }
            const glm::dvec3 h = glm::normalize(l + v);
            const double n_l = std::max(0.0, glm::dot(n, l)), n_h = std::max(0.0, glm::dot(n, h)),
                         v_h = std::max(0.0, glm::dot(v, h));
            // glTF 2.0 appendix B.
            const glm::dvec3 fresnel = f0 + (1.0 - f0) * std::pow(1 - v_h, 5);
            const double q = n_h * n_h * (a2 - 1) + 1;
            const double D = a2 / (M_PI * q * q);
            const double V =
                1 / ((n_l + std::sqrt(a2 + (1 - a2) * n_l * n_l)) * (n_v + std::sqrt(a2 + (1 - a2) * n_v * n_v)));
            const glm::dvec3 brdf = (1.0 - fresnel) * c_diff / M_PI + fresnel * D * V;
            c += brdf * radiance * n_l;
        }
        glm::dvec3 emissive = emissive_factor;
        if (emissive_map) emissive *= glm::dvec3(sample(emissive_map, emissive_uv));
        return glm::dvec4(c + emissive, alpha);
    };
    // Opaque and MASK draws write the colour (MASK where alpha >= the cutoff); BLEND draws go
    // "over" with premultiplied colour.
    switch (m.alpha_mode) {
    case examples::PbrMaterial::Alpha::Opaque: d.shade = [=](const Fragment& f) { return glm::dvec3(rgba(f)); }; break;
    case examples::PbrMaterial::Alpha::Mask:
        d.shade = [=](const Fragment& f) { return glm::dvec3(rgba(f)); };
        d.keep = [=](const Fragment& f) { return !(rgba(f).a < cutoff); };
        break;
    case examples::PbrMaterial::Alpha::Blend:
        d.shade_over = [=](const Fragment& f) {
            const glm::dvec4 c = rgba(f);
            return glm::dvec4(glm::dvec3(c) * c.a, c.a);
        };
        break;
    }
    return d;
}

Draw asset_phong_draw(const examples::AssetScene& scene, size_t mesh_index, int width, int height) {
    const assets::Mesh& mesh = scene.asset.meshes[mesh_index];
    const examples::AssetScene::Pass& pass = scene.passes[size_t(scene.mesh_pass[mesh_index])];
    // phong_draw reads interleaved vertices: position, normal, uv.
    static thread_local std::vector<float> interleaved;
    interleaved.clear();
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        for (int k = 0; k < 3; ++k) interleaved.push_back(mesh.positions[3 * v + k]);
        for (int k = 0; k < 3; ++k) interleaved.push_back(mesh.normals[3 * v + k]);
        interleaved.push_back(mesh.uvs.empty() ? 0.0f : mesh.uvs[2 * v]);
        interleaved.push_back(mesh.uvs.empty() ? 0.0f : mesh.uvs[2 * v + 1]);
    }
    const Vertices vs{interleaved.data(), mesh.vertex_count(), 8, 0, 3, 6};
    const TextureFormat rgba8_repeat{Wrap::Repeat, true, true};
    auto kd = std::make_shared<Texture>(pass.kd_rgb8.data(), pass.kd_width, pass.kd_height, 3, rgba8_repeat);
    auto ks = std::make_shared<Texture>(pass.ks_rgb8.data(), pass.ks_width, pass.ks_height, 3, rgba8_repeat);
    return phong_draw(scene.phong_attrs, pass.exponent, kd, ks, vs, mesh.indices, width, height);
}

Draw asset_solid_draw(const examples::AssetScene& scene, size_t mesh_index, int width, int height) {
    const assets::Mesh& mesh = scene.asset.meshes[mesh_index];
    const examples::AssetScene::Solid& s = scene.solid;
    // solid_texture_draw reads interleaved vertices: the model-space position, the normal.
    std::vector<float> interleaved;
    for (size_t v = 0; v < mesh.vertex_count(); ++v) {
        for (int k = 0; k < 3; ++k) interleaved.push_back(scene.solid_positions[mesh_index][3 * v + k]);
        for (int k = 0; k < 3; ++k) interleaved.push_back(mesh.normals[3 * v + k]);
    }
    const Vertices vs{interleaved.data(), mesh.vertex_count(), 6, 0, 3};
    const int n = examples::MarbleScene::table_size;
    return solid_texture_draw(*s.attrs, *s.params, solid_table(*s.cd_texels, n), solid_table(*s.cs_texels, n), vs,
                              mesh.indices, width, height);
}

std::vector<size_t> asset_draw_order(const examples::AssetScene& scene) {
    std::vector<size_t> order, blended;
    std::vector<double> distance(scene.asset.meshes.size());
    const glm::dmat4 modelview(scene.pbr_attrs.modelview.value());
    for (size_t i = 0; i < scene.asset.meshes.size(); ++i) {
        const examples::AssetScene::Pass& pass = scene.passes[size_t(scene.mesh_pass[i])];
        if (scene.solid.attrs || pass.shading != examples::AssetScene::Shading::Pbr ||
            pass.pbr->alpha_mode != examples::PbrMaterial::Alpha::Blend) {
            order.push_back(i);
            continue;
        }
        const assets::Mesh& mesh = scene.asset.meshes[i];
        glm::dvec3 lo(INFINITY), hi(-INFINITY);
        for (size_t v = 0; v < mesh.vertex_count(); ++v) {
            const glm::dvec3 p(mesh.positions[3 * v], mesh.positions[3 * v + 1], mesh.positions[3 * v + 2]);
            lo = glm::min(lo, p), hi = glm::max(hi, p);
        }
        distance[i] = glm::length(glm::dvec3(modelview * glm::dvec4(0.5 * (lo + hi), 1)));
        blended.push_back(i);
    }
    // Farthest first; equal distances in file order.
    std::sort(blended.begin(), blended.end(),
              [&](size_t a, size_t b) { return distance[a] != distance[b] ? distance[a] > distance[b] : a < b; });
    order.insert(order.end(), blended.begin(), blended.end());
    return order;
}

Frame asset_reference(const examples::AssetScene& scene, int width, int height) {
    std::vector<Draw> draws;
    for (const size_t i : asset_draw_order(scene)) {
        if (scene.solid.attrs) {
            draws.push_back(asset_solid_draw(scene, i, width, height));
            continue;
        }
        const auto& pass = scene.passes[size_t(scene.mesh_pass[i])];
        draws.push_back(pass.shading == examples::AssetScene::Shading::Pbr ? pbr_draw(scene, i, width, height)
                                                                           : asset_phong_draw(scene, i, width, height));
    }
    return render(width, height, draws);
}

}  // namespace smash::reference
