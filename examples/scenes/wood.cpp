#include "wood.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

namespace smash::examples {

namespace {

uint8_t quantise(double v) { return uint8_t(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); }

double smoothstep(double a, double b, double x) {
    const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
    return t * t * (3 - 2 * t);
}

}  // namespace

WoodScene::WoodScene(ir::Tier tier) {
    // u = k ((y - y0)^2 + (z - z0)^2) = x^T A x for x = (x, y, z, 1): the squares on the diagonal,
    // the cross terms -k y0, -k z0 in the 4th row and column, k (y0^2 + z0^2) in the corner.
    const float k = rings_per_unit2;
    quadric[1][1] = quadric[2][2] = k;
    quadric[1][3] = quadric[3][1] = -k * axis_y;
    quadric[2][3] = quadric[3][2] = -k * axis_z;
    quadric[3][3] = k * (axis_y * axis_y + axis_z * axis_z);
    params.quadric_coefficients = quadric;
    // A weak turbulence (a fraction of a ring) wobbles the rings without breaking them.
    for (int i = 0; i < octaves; ++i) alpha[i] = 0.35f * std::ldexp(1.0f, -i), params.pnm_alpha[i] = alpha[i];

    // One ring per unit of u (the tables repeat): light earlywood darkening gradually into a band
    // of latewood, which ends sharply where the next year's growth starts.
    cd_texels.resize(table_size * 3);
    cs_texels.resize(table_size * 3);
    const double light[3] = {0.88, 0.60, 0.32}, dark[3] = {0.46, 0.21, 0.07};
    for (int i = 0; i < table_size; ++i) {
        const double t = (i + 0.5) / table_size;
        const double d = smoothstep(0.45, 0.85, t) * (1 - smoothstep(0.93, 1.0, t));
        for (int c = 0; c < 3; ++c) cd_texels[3 * i + c] = quantise(light[c] + (dark[c] - light[c]) * d);
        // Dense latewood is the shinier part (the paper's reason for two tables).
        cs_texels[3 * i + 0] = cs_texels[3 * i + 1] = cs_texels[3 * i + 2] = quantise(0.06 + 0.30 * d);
    }
    params.pnm_cd.load(cd_texels.data(), table_size);
    params.pnm_cs.load(cs_texels.data(), table_size);
    params.phong_exp = exponent;
    params.phong_exp.constant(true);  // fixed: kernels take pow(x, n) by repeated squaring

    attrs.light_color = glm::vec3(24, 24, 24);
    attrs.light_position = glm::vec3(2, 2, 2);
    vertex_shader = marble_vertex_shader(attrs, params);
    fragment_shader = marble_fragment_shader(params);
    vertex_shader.set_tier(tier);
    fragment_shader.set_tier(tier);
    prepare(View{.camera = default_camera()});
}

Camera WoodScene::default_camera() const {
    Camera c;
    c.eye = {2.5f, 1.5f, 2.2f};
    c.target = {0, -0.05f, 0};
    return c;
}

void WoodScene::place(const View& view, const glm::mat4& world) {
    // Turbulence reads the model-space position unscaled (x in the paper's shader), so its
    // features are about one model unit across: the block is 4 model units long to get several
    // of them along it, and scaled to 2 world units here.
    model = glm::scale(world, glm::vec3(model_scale));
    attrs.modelview = view.camera.view() * model;
    attrs.perspective = view.camera.projection(view.width, view.height);
}

void WoodScene::prepare(const View& view) { place(view, turn(view.t)); }

void WoodScene::bind(pipeline::Context& ctx) { bind_scene_state(ctx); }

void WoodScene::draw(pipeline::Context& ctx) {
    ctx.bind(vertex_shader);
    ctx.bind(fragment_shader);
    // pnm0's inputs: nm (normal), pm (position).
    const size_t stride = Mesh::stride * sizeof(float);
    const size_t n = mesh.vertex_count();  // vertices: draws are checked against it
    ctx.param_pointer(0, 3, stride, mesh.at(Mesh::normal), n);
    ctx.param_pointer(1, 3, stride, mesh.at(Mesh::position), n);
    ctx.draw_elements(pipeline::Primitive::Triangles, int(mesh.indices.size()), mesh.indices.data());
}

void WoodScene::frame(pipeline::Context& ctx) {
    ctx.clear(true, true);
    draw(ctx);
    ctx.finish();
}

std::string WoodScene::description() const {
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "scene=wood box=%gx%gx%g (model) scale=%g quads/face=%d vertex=pnm0 fragment=pnm1 "
                  "A=cylinder axis=x through (y,z)=(%g,%g) rings=%g/unit^2 octaves=%d alpha0=%g exp=%g",
                  2 * half_x, 2 * half_y, 2 * half_z, model_scale, face_quads * face_quads, axis_y, axis_z,
                  rings_per_unit2, octaves, alpha[0], exponent);
    return buf;
}

std::unique_ptr<Scene> make_wood_scene(ir::Tier tier) { return std::make_unique<WoodScene>(tier); }

}  // namespace smash::examples
