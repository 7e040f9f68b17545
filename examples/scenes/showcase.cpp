#include "showcase.hpp"

#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

namespace smash::examples {

namespace {

// translate(position) * rotate(angle about y) * scale(s).
glm::mat4 stand(const glm::vec3& position, double angle, float s = 1.0f) {
    const glm::mat4 m = glm::rotate(glm::translate(glm::mat4(1), position), float(angle), glm::vec3(0, 1, 0));
    return glm::scale(m, glm::vec3(s));
}

}  // namespace

ShowcaseScene::ShowcaseScene(ir::Tier tier)
    : brdf(tier, torus_rings, torus_sides), marble(tier), wood(tier), phong(tier) {
    // Stone tiles, 2 x 2 of them a texture (one per world unit), each its own shade, with grout.
    const int n = ground_texture_size, grout = 6;
    ground_kd_texels.resize(size_t(n) * n * 3);
    ground_ks_texels.resize(size_t(n) * n * 3);
    const uint8_t shade[4][3] = {{178, 170, 156}, {150, 146, 138}, {164, 160, 150}, {140, 132, 122}};
    for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
            const size_t i = 3 * (size_t(y) * n + x);
            const int cx = x % (n / 2), cy = y % (n / 2);
            const bool is_grout =
                cx < grout / 2 || cx >= n / 2 - grout / 2 || cy < grout / 2 || cy >= n / 2 - grout / 2;
            const uint8_t* c = shade[(y >= n / 2) * 2 + (x >= n / 2)];
            for (int k = 0; k < 3; ++k) ground_kd_texels[i + k] = is_grout ? uint8_t(c[k] / 3) : c[k];
            const uint8_t s = is_grout ? 10 : 60;
            ground_ks_texels[i + 0] = ground_ks_texels[i + 1] = ground_ks_texels[i + 2] = s;
        }
    ground_material.phong_kd.load(ground_kd_texels.data(), n, n);
    ground_material.phong_ks.load(ground_ks_texels.data(), n, n);
    ground_material.phong_exp = ground_exponent;
    ground_material.phong_exp.constant(true);  // fixed: pow by repeated squaring
    ground_vertex_shader = phong_vertex_shader(ground_attrs);
    ground_fragment_shader = phong_fragment_shader(ground_material);
    ground_vertex_shader.set_tier(tier);
    ground_fragment_shader.set_tier(tier);

    for (PhongAttributes* a : {&ground_attrs, &brdf.attrs, &marble.attrs, &wood.attrs, &phong.attrs}) {
        a->light_position = light_position;
        a->light_color = light_color;
    }
    prepare(View{.camera = default_camera()});
}

Camera ShowcaseScene::default_camera() const {
    Camera c;
    c.eye = {0, 2.8f, 5.8f};
    c.target = {0, 0.5f, -0.5f};
    return c;
}

void ShowcaseScene::prepare(const View& view) {
    // The objects stand on the ground (y = 0) at their own turn, plus t.
    brdf_world = stand({0, 1.4f * BrdfScene::minor_radius, -0.4f}, 0.3 + view.t, 1.4f);
    marble_world = stand({-1.9f, 0.75f, 0.4f}, view.t);
    wood_world = stand({1.95f, WoodScene::half_y * WoodScene::model_scale, 0.5f}, 0.8 + view.t);
    phong_world = stand({0.9f, 0.75f, -2.3f}, view.t);
    brdf.place(view, brdf_world);
    marble.place(view, marble_world);
    wood.place(view, wood_world);
    // PhongScene has no place(): its model is the world matrix itself.
    phong.model = phong_world;
    phong.attrs.modelview = view.camera.view() * phong.model;
    phong.attrs.perspective = view.camera.projection(view.width, view.height);
    ground_attrs.modelview = view.camera.view() * ground_model;
    ground_attrs.perspective = view.camera.projection(view.width, view.height);
}

std::vector<SmShader*> ShowcaseScene::shaders() {
    std::vector<SmShader*> out{&ground_vertex_shader, &ground_fragment_shader};
    for (Scene* s : std::initializer_list<Scene*>{&brdf, &marble, &wood, &phong})
        for (SmShader* x : s->shaders()) out.push_back(x);
    return out;
}

void ShowcaseScene::bind(pipeline::Context& ctx) {
    bind_scene_state(ctx, pipeline::CullMode::Back);  // every mesh is closed (the ground is seen from above)
}

void ShowcaseScene::frame(pipeline::Context& ctx) {
    ctx.clear(true, true);
    // Each draw binds its own shader pair and arrays: program packets reload the units between
    // draws, and every draw snapshots the attributes of its shaders.
    brdf.draw(ctx);
    marble.draw(ctx);
    wood.draw(ctx);
    phong.bind(ctx);
    ctx.cull(pipeline::CullMode::Back);  // phong.bind set the peer scene's state, culling off
    ctx.draw_elements(pipeline::Primitive::Triangles, int(phong.mesh.indices.size()), phong.mesh.indices.data());
    ctx.bind(ground_vertex_shader);
    ctx.bind(ground_fragment_shader);
    // phong0's inputs: ui (uv), nm (normal), pm (position).
    const size_t stride = Mesh::stride * sizeof(float);
    const size_t n = ground.vertex_count();  // vertices: draws are checked against it
    ctx.param_pointer(0, 2, stride, ground.at(Mesh::uv), n);
    ctx.param_pointer(1, 3, stride, ground.at(Mesh::normal), n);
    ctx.param_pointer(2, 3, stride, ground.at(Mesh::position), n);
    ctx.draw_elements(pipeline::Primitive::Triangles, int(ground.indices.size()), ground.indices.data());
    ctx.finish();
}

size_t ShowcaseScene::triangles() const {
    return brdf.triangles() + marble.triangles() + wood.triangles() + phong.triangles() + ground.triangles();
}

std::string ShowcaseScene::description() const {
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "scene=showcase triangles=%zu draws=5: torus %dx%d hf0/hf1 (cook-torrance + ward), sphere pnm0/pnm1 "
                  "marble, box pnm0/pnm1 wood, sphere phong0/phong1 checker, ground %dx%d phong0/phong1 tiles; "
                  "light (%g,%g,%g) x %g (eye space)",
                  triangles(), brdf.rings, brdf.sides, ground_quads_x, ground_quads_z, light_position.x,
                  light_position.y, light_position.z, light_color.x);
    return buf;
}

std::unique_ptr<Scene> make_showcase_scene(ir::Tier tier) { return std::make_unique<ShowcaseScene>(tier); }

}  // namespace smash::examples
