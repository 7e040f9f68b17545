#include "asset.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

namespace smash::examples {

namespace {

uint8_t to_byte(double v) { return uint8_t(std::lround(std::clamp(v, 0.0, 1.0) * 255.0)); }

}  // namespace

std::shared_ptr<SmTexture2D<4>> AssetScene::pbr_texture(int index) {
    if (index < 0) return nullptr;
    if (pbr_textures_[size_t(index)]) return pbr_textures_[size_t(index)];
    const assets::Texture& t = asset.textures[size_t(index)];
    SmSampler s;
    s.wrap[0] = t.wrap_s, s.wrap[1] = t.wrap_t;
    s.filter = t.filter, s.mip = t.mip;
    auto tex = std::make_shared<SmTexture2D<4>>(("asset_texture" + std::to_string(index)).c_str(), s);
    // Colour maps decoded from sRGB to linear light before the MIP levels are built; data maps
    // (metallic-roughness, occlusion) as stored.
    if (t.srgb) tex->load_srgb(t.rgba8.data(), t.width, t.height);
    else tex->load(t.rgba8.data(), t.width, t.height);
    return pbr_textures_[size_t(index)] = tex;
}

AssetScene::AssetScene(assets::Asset a, ir::Tier tier, const std::string& shader, int camera, int anim)
    : asset(std::move(a)), camera_index(camera), animation(anim) {
    if (anim >= int(asset.animations.size()))
        throw Error("--animation " + std::to_string(anim) + ": " + asset.path + " has " +
                    std::to_string(asset.animations.size()) + " animation(s)" +
                    (asset.animations.empty() ? "" : ", numbered from 0"));
    if (!shader.empty() && shader != "pbr" && shader != "phong" && shader != "marble" && shader != "wood")
        throw Error("--shader: '" + shader + "' is not a shader an asset can be drawn with (" + shader_names() + ")");
    if (camera >= int(asset.cameras.size()))
        throw Error("--camera " + std::to_string(camera) + ": " + asset.path + " has " +
                    std::to_string(asset.cameras.size()) + " camera(s)" +
                    (asset.cameras.empty() ? "; leave --camera out to frame the scene" : ", numbered from 0"));
    asset.bounding_sphere(centre, radius);
    if (!(radius > 0)) radius = 1;
    pbr_textures_.resize(asset.textures.size());

    // Lights: the file's (KHR_lights_punctual) or a key and a fill light fixed to the camera.
    const size_t n_lights = asset.lights.empty() ? 2 : std::min<size_t>(asset.lights.size(), PbrLights::max_lights);
    if (asset.lights.size() > n_lights)
        asset.notes.push_back("lit by the first " + std::to_string(n_lights) + " of " +
                              std::to_string(asset.lights.size()) + " lights");
    for (size_t i = 0; i < n_lights; ++i) {
        if (asset.lights.empty()) {
            lights.add(true);
            continue;
        }
        const assets::Light& f = asset.lights[i];
        lights.add(f.type == assets::Light::Type::Directional, f.type == assets::Light::Type::Spot, f.range > 0);
    }
    lights.ambient = glm::vec3(0.03f);

    for (const assets::Mesh& m : asset.meshes) {
        glm::vec3 lo(INFINITY), hi(-INFINITY);
        for (size_t v = 0; v < m.vertex_count(); ++v) {
            const glm::vec3 p(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
            lo = glm::min(lo, p), hi = glm::max(hi, p);
        }
        mesh_centre.push_back(m.vertex_count() ? 0.5f * (lo + hi) : glm::vec3(0.0f));
    }
    const size_t n_passes = asset.materials.size() + 1;
    passes.resize(n_passes);
    // A pass reads colours where any of its meshes has them (the others get white).
    for (const assets::Mesh& m : asset.meshes)
        if (!m.colors.empty()) passes[m.material >= 0 ? size_t(m.material) : n_passes - 1].colored = true;
    if (shader == "marble" || shader == "wood") {
        // The solid texture reads the model-space position unscaled (its features are about one
        // model unit across): the model goes into the example's model space, its size there
        // the example object's (the marble sphere's radius, the wood block's half diagonal).
        if (shader == "marble") {
            marble = std::make_unique<MarbleScene>(tier);
            solid = {&marble->attrs,         &marble->params,          &marble->cd_texels,       &marble->cs_texels,
                     &marble->vertex_shader, &marble->fragment_shader, MarbleScene::model_radius};
        } else {
            wood = std::make_unique<WoodScene>(tier);
            solid = {&wood->attrs,
                     &wood->params,
                     &wood->cd_texels,
                     &wood->cs_texels,
                     &wood->vertex_shader,
                     &wood->fragment_shader,
                     glm::length(glm::vec3(WoodScene::half_x, WoodScene::half_y, WoodScene::half_z))};
        }
        const float k = solid.radius / radius;
        solid_to_world = glm::translate(glm::mat4(1), centre) * glm::scale(glm::mat4(1), glm::vec3(1 / k));
        for (const assets::Mesh& m : asset.meshes) {
            std::vector<float> p(m.positions.size());
            for (size_t i = 0; i < p.size(); ++i) p[i] = (m.positions[i] - centre[i % 3]) * k;
            solid_positions.push_back(std::move(p));
        }
        for (Pass& pass : passes) pass.shading = Shading::Solid;
        for (const assets::Mesh& m : asset.meshes)
            mesh_pass.push_back(m.material >= 0 ? m.material : int(n_passes) - 1);
        prepare(View{.camera = default_camera()});
        return;
    }
    for (size_t p = 0; p < n_passes; ++p) {
        Pass& pass = passes[p];
        const assets::Material mat = p < asset.materials.size() ? asset.materials[p] : assets::Material{};
        const bool mtl = mat.model == assets::Material::Model::Phong;
        pass.shading = shader == "pbr"                                                          ? Shading::Pbr
                       : shader == "phong" || (shader.empty() && mtl && mat.normal_texture < 0) ? Shading::Phong
                                                                                                : Shading::Pbr;
        if (pass.shading == Shading::Pbr) {
            auto m = std::make_unique<PbrMaterial>();
            if (mtl) {  // MTL through PBR: a dielectric of roughness sqrt(2 / (Ns + 2)) (Blinn-Phong's equivalent)
                m->base_color = mat.kd, m->metallic = 0.0f, m->roughness = std::sqrt(2.0f / (mat.ns + 2.0f));
                m->base_color_map = pbr_texture(mat.kd_texture);
                m->normal_map = pbr_texture(mat.normal_texture);
                m->normal_scale = mat.normal_scale;
            } else {
                m->base_color = glm::vec3(mat.base_color), m->metallic = mat.metallic, m->roughness = mat.roughness;
                m->base_color_map = pbr_texture(mat.base_color_texture);
                m->metallic_roughness_map = pbr_texture(mat.metallic_roughness_texture);
                m->occlusion_map = pbr_texture(mat.occlusion_texture);
                m->emissive_map = pbr_texture(mat.emissive_texture);
                m->normal_map = pbr_texture(mat.normal_texture);
                m->normal_scale = mat.normal_scale;
                m->base_color_uv = mat.base_color_uv, m->metallic_roughness_uv = mat.metallic_roughness_uv;
                m->occlusion_uv = mat.occlusion_uv, m->emissive_uv = mat.emissive_uv, m->normal_uv = mat.normal_uv;
                m->alpha = mat.base_color.a, m->alpha_cutoff = mat.alpha_cutoff;
                pass.alpha = mat.alpha_mode;
                m->alpha_mode = mat.alpha_mode == assets::Material::Alpha::Mask    ? PbrMaterial::Alpha::Mask
                                : mat.alpha_mode == assets::Material::Alpha::Blend ? PbrMaterial::Alpha::Blend
                                                                                   : PbrMaterial::Alpha::Opaque;
            }
            m->emissive = mat.emissive, m->occlusion_strength = mat.occlusion_strength;
            // The factors stay attributes (not constants folded into the kernel): materials that
            // differ only in their factors then share one compiled kernel.
            m->vertex_color = pass.colored;
            pass.textured = m->textured();
            pass.tangents = m->normal_map != nullptr;
            pass.uv1 = m->uses_uv1();
            pass.vertex_shader = pbr_vertex_shader(pbr_attrs, pass.textured, pass.tangents, pass.uv1, pass.colored);
            pass.fragment_shader = pbr_fragment_shader(*m, lights);
            pass.pbr = std::move(m);
        } else {
            // The paper's Phong: kd = Kd (x map_Kd), ks = Ks, exponent Ns; a glTF material through
            // it takes its base colour (x base colour map), ks 0.25 and exponent 40.
            const bool gltf = !mtl;
            const glm::vec3 kd = gltf ? glm::vec3(mat.base_color) : mat.kd, ks = gltf ? glm::vec3(0.25f) : mat.ks;
            const int map = gltf ? mat.base_color_texture : mat.kd_texture;
            pass.exponent = gltf ? 40.0f : std::max(mat.ns, 1.0f);
            if (map >= 0) {
                const assets::Texture& t = asset.textures[size_t(map)];
                pass.kd_width = t.width, pass.kd_height = t.height;
                pass.kd_rgb8.resize(size_t(3) * t.width * t.height);
                for (size_t i = 0; i < size_t(t.width) * t.height; ++i)
                    for (int c = 0; c < 3; ++c) pass.kd_rgb8[3 * i + c] = to_byte(t.rgba8[4 * i + c] / 255.0 * kd[c]);
            } else {
                pass.kd_rgb8 = {to_byte(kd.r), to_byte(kd.g), to_byte(kd.b)};
            }
            if (!gltf && mat.ks_texture >= 0) {  // map_Ks x Ks
                const assets::Texture& t = asset.textures[size_t(mat.ks_texture)];
                pass.ks_width = t.width, pass.ks_height = t.height;
                pass.ks_rgb8.resize(size_t(3) * t.width * t.height);
                for (size_t i = 0; i < size_t(t.width) * t.height; ++i)
                    for (int c = 0; c < 3; ++c) pass.ks_rgb8[3 * i + c] = to_byte(t.rgba8[4 * i + c] / 255.0 * ks[c]);
            } else {
                pass.ks_rgb8 = {to_byte(ks.r), to_byte(ks.g), to_byte(ks.b)};
            }
            pass.colored = false;  // the paper's Phong takes no vertex colour
            auto m = std::make_unique<PhongMaterial>();
            m->phong_kd.load(pass.kd_rgb8.data(), pass.kd_width, pass.kd_height);
            m->phong_ks.load(pass.ks_rgb8.data(), pass.ks_width, pass.ks_height);
            m->phong_exp = pass.exponent;
            m->phong_exp.constant(true);
            pass.textured = true;  // phong0 always reads uv
            pass.vertex_shader = phong_vertex_shader(phong_attrs);
            pass.fragment_shader = phong_fragment_shader(*m);
            pass.phong = std::move(m);
        }
        pass.vertex_shader.set_tier(tier);
        pass.fragment_shader.set_tier(tier);
    }
    zero_uvs_.resize(2 * asset.meshes.size());
    white_.resize(asset.meshes.size());
    for (size_t i = 0; i < asset.meshes.size(); ++i) {
        const assets::Mesh& m = asset.meshes[i];
        const int p = m.material >= 0 ? m.material : int(n_passes) - 1;
        mesh_pass.push_back(p);
        if (passes[size_t(p)].textured && m.uvs.empty()) zero_uvs_[2 * i].assign(2 * m.vertex_count(), 0.0f);
        if (passes[size_t(p)].uv1 && m.uvs1.empty()) zero_uvs_[2 * i + 1].assign(2 * m.vertex_count(), 0.0f);
        if (passes[size_t(p)].colored && m.colors.empty()) white_[i].assign(4 * m.vertex_count(), 1.0f);
    }
    prepare(View{.camera = default_camera()});
}

Camera AssetScene::default_camera() const {
    Camera c;
    if (camera_index >= 0) {
        const assets::Camera& f = asset.cameras[size_t(camera_index)];
        c.eye = glm::vec3(f.world * glm::vec4(0, 0, 0, 1));
        c.target = c.eye + glm::vec3(f.world * glm::vec4(0, 0, -1, 0));
        c.up = glm::vec3(f.world * glm::vec4(0, 1, 0, 0));
        c.fov_y_degrees = glm::degrees(f.yfov_radians);
        c.near_plane = f.znear;
        c.far_plane = f.zfar > 0 ? f.zfar : std::max(1000.0f * f.znear, glm::length(c.eye - centre) + 4 * radius);
        return c;
    }
    // The bounding sphere fills the view's height: at distance r / sin(fov / 2), a little back.
    c.fov_y_degrees = 40;
    const float d = 1.15f * radius / std::sin(glm::radians(c.fov_y_degrees) / 2);
    c.target = centre;
    c.eye = centre + d * glm::normalize(glm::vec3(0, 0.35f, 1));
    c.near_plane = std::max(1e-4f * d, 0.5f * (d - radius));
    c.far_plane = 3 * (d + radius);  // room for cameras moved back from this one
    return c;
}

void AssetScene::bind(pipeline::Context& ctx) { bind_scene_state(ctx); }

void AssetScene::prepare(const View& view) {
    if (animation >= 0) {  // the pose at t seconds; same meshes, same vertex counts
        assets::pose(asset, animation, view.t);
        for (size_t i = 0; i < asset.meshes.size(); ++i) {
            const assets::Mesh& m = asset.meshes[i];
            glm::vec3 lo(INFINITY), hi(-INFINITY);
            for (size_t v = 0; v < m.vertex_count(); ++v) {
                const glm::vec3 p(m.positions[3 * v], m.positions[3 * v + 1], m.positions[3 * v + 2]);
                lo = glm::min(lo, p), hi = glm::max(hi, p);
            }
            mesh_centre[i] = m.vertex_count() ? 0.5f * (lo + hi) : glm::vec3(0.0f);
            if (solid.attrs) {
                const float k = solid.radius / radius;
                for (size_t j = 0; j < m.positions.size(); ++j)
                    solid_positions[i][j] = (m.positions[j] - centre[j % 3]) * k;
            }
        }
    }
    // Turn about the vertical axis through the bounding sphere's centre (not while an animation plays).
    model = animation >= 0
                ? glm::mat4(1.0f)
                : glm::translate(glm::mat4(1), centre) * turn(view.t) * glm::translate(glm::mat4(1), -centre);
    const glm::mat4 v = view.camera.view();
    // Opaque and MASK meshes first, in file order; then BLEND ones farthest first (eye-space
    // distance of their box centres; stable, so equal distances keep file order).
    draw_order.clear();
    std::vector<std::pair<float, size_t>> blended;
    for (size_t i = 0; i < mesh_pass.size(); ++i) {
        if (passes[size_t(mesh_pass[i])].alpha != assets::Material::Alpha::Blend) {
            draw_order.push_back(i);
            continue;
        }
        blended.emplace_back(glm::length(glm::vec3(v * model * glm::vec4(mesh_centre[i], 1))), i);
    }
    std::stable_sort(blended.begin(), blended.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
    for (const auto& b : blended) draw_order.push_back(b.second);
    pbr_attrs.modelview = v * model;
    pbr_attrs.perspective = view.camera.projection(view.width, view.height);
    phong_attrs.modelview = v * model;
    phong_attrs.perspective = view.camera.projection(view.width, view.height);
    for (size_t i = 0; i < lights.lights.size(); ++i) {
        PbrLights::One& l = lights.lights[i];
        if (asset.lights.empty()) {  // key light above left, fill light right, both from the camera's side
            const glm::vec3 key = glm::normalize(glm::vec3(-0.4f, 0.6f, 0.7f)),
                            fill = glm::normalize(glm::vec3(0.6f, 0.1f, 0.5f));
            *l.direction = i == 0 ? key : fill;
            *l.color = i == 0 ? glm::vec3(3.0f) : glm::vec3(0.8f);
            continue;
        }
        const assets::Light& f = asset.lights[i];
        *l.color = f.color * f.intensity;
        if (l.directional) *l.direction = glm::normalize(glm::mat3(v) * -f.direction);
        else *l.position = glm::vec3(v * glm::vec4(f.position, 1));
        if (l.ranged) *l.inv_range2 = 1 / (f.range * f.range);
        if (l.spot) {
            *l.direction = glm::normalize(glm::mat3(v) * f.direction);
            const float scale = 1 / std::max(0.001f, std::cos(f.inner_cone) - std::cos(f.outer_cone));
            *l.spot_scale = scale;
            *l.spot_offset = -std::cos(f.outer_cone) * scale;
        }
    }
    // The paper's Phong lights one point: above left of the camera, its irradiance about 1.5 at the model.
    const float d = glm::length(view.camera.eye - centre);
    phong_attrs.light_position = glm::vec3(-0.5f * d, 0.6f * d, 0.2f * d);
    phong_attrs.light_color = glm::vec3(1.5f * d * d);
    if (solid.attrs) {
        solid.attrs->modelview = v * model * solid_to_world;
        solid.attrs->perspective = view.camera.projection(view.width, view.height);
        solid.attrs->light_position = glm::vec3(-0.5f * d, 0.6f * d, 0.2f * d);
        solid.attrs->light_color = glm::vec3(1.5f * d * d);
    }
}

void AssetScene::frame(pipeline::Context& ctx) {
    ctx.clear(true, true);
    if (solid.attrs) {  // pnm0's inputs: nm (normal), pm (position, in the solid texture's model space)
        ctx.bind(*solid.vertex_shader);
        ctx.bind(*solid.fragment_shader);
        for (size_t i = 0; i < asset.meshes.size(); ++i) {
            const assets::Mesh& m = asset.meshes[i];
            ctx.param_pointer(0, 3, 3 * sizeof(float), m.normals.data(), m.vertex_count());
            ctx.param_pointer(1, 3, 3 * sizeof(float), solid_positions[i].data(), m.vertex_count());
            ctx.draw_elements(pipeline::Primitive::Triangles, int(m.indices.size()), m.indices.data());
        }
        ctx.finish();
        return;
    }
    for (const size_t i : draw_order) {
        const assets::Mesh& m = asset.meshes[i];
        const Pass& pass = passes[size_t(mesh_pass[i])];
        const bool mask = pass.alpha == assets::Material::Alpha::Mask;
        const bool blend = pass.alpha == assets::Material::Alpha::Blend;
        // MASK: the shader's alpha is 1 (kept) or 0 (discarded by the alpha test).
        ctx.alpha_test(mask);
        ctx.alpha_ref(0.5f);
        ctx.blend(blend);
        ctx.blend_func(pipeline::BlendFactor::One, pipeline::BlendFactor::OneMinusSrcAlpha);
        ctx.depth_write(!blend);
        ctx.bind(pass.vertex_shader);
        ctx.bind(pass.fragment_shader);
        const size_t n = m.vertex_count();
        int k = 0;
        if (pass.textured)
            ctx.param_pointer(k++, 2, 2 * sizeof(float), m.uvs.empty() ? zero_uvs_[2 * i].data() : m.uvs.data(), n);
        if (pass.uv1)
            ctx.param_pointer(k++, 2, 2 * sizeof(float), m.uvs1.empty() ? zero_uvs_[2 * i + 1].data() : m.uvs1.data(),
                              n);
        if (pass.tangents) {  // tangent xyz, then its handedness w
            ctx.param_pointer(k++, 3, 4 * sizeof(float), m.tangents.data(), n);
            ctx.param_pointer(k++, 1, 4 * sizeof(float), m.tangents.data() + 3, n);
        }
        if (pass.colored)
            ctx.param_pointer(k++, 4, 4 * sizeof(float), m.colors.empty() ? white_[i].data() : m.colors.data(), n);
        ctx.param_pointer(k++, 3, 3 * sizeof(float), m.normals.data(), n);
        ctx.param_pointer(k++, 3, 3 * sizeof(float), m.positions.data(), n);
        ctx.draw_elements(pipeline::Primitive::Triangles, int(m.indices.size()), m.indices.data());
    }
    ctx.alpha_test(false);
    ctx.blend(false);
    ctx.depth_write(true);
    ctx.finish();
}

std::vector<SmShader*> AssetScene::shaders() {
    std::vector<SmShader*> out;
    if (solid.attrs) return {solid.vertex_shader, solid.fragment_shader};
    for (Pass& p : passes) out.push_back(&p.vertex_shader), out.push_back(&p.fragment_shader);
    return out;
}

std::string AssetScene::description() const {
    char buf[512];
    // No times here: the same file and options give the same EXR, byte for byte.
    std::snprintf(buf, sizeof buf, "asset=%s meshes=%zu triangles=%zu materials=%zu textures=%zu lights=%zu%s",
                  asset.path.c_str(), asset.meshes.size(), asset.triangles(), asset.materials.size(),
                  asset.textures.size(), asset.lights.size(), asset.lights.empty() ? " (default rig)" : "");
    return buf;
}

}  // namespace smash::examples
