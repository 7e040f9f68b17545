#include "marble.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include <glm/gtc/matrix_transform.hpp>

namespace smash::examples {

namespace {
uint8_t quantise(double v) { return uint8_t(std::lround(255.0 * std::clamp(v, 0.0, 1.0))); }
}  // namespace

// The paper's shader takes the turbulence of the model-space position unscaled, so the noise's
// features are about one model unit across: on the peer sphere (radius 0.75) that is one broad
// cloud. A scale inside the quadric would only make its bands denser, not the turbulence finer,
// and a scale inside the shader would no longer be the paper's listing. So the sphere is
// model_radius in model space and the model matrix scales it back to 0.75: the picture, camera
// and light stay those of the peer scene, and the veins are model_radius / 0.75 times finer.
MarbleScene::MarbleScene(ir::Tier tier) {
    mesh = make_sphere(201, 250, model_radius);
    // u = b . x + (bending quadratic): marble needs only the linear term (7), which the 4th row
    // and column of A carry since x = projnorm(pm) has w = 1: x^T A x = x3^T A3 x3 + 2 a . x3 + a33.
    // b sets the veins' direction and spacing (one vein per unit of u: |b| * 2 model_radius = 7
    // veins across the sphere). The weak quadratic part bends them; it is the old scene's A
    // divided by (model_radius / 0.75)^2, so it bends the veins as much as it did the old bands.
    const glm::vec3 b(0.95f, 0.55f, 0.35f);
    const float s = 0.75f / model_radius, q = s * s;
    quadric[0][0] = 1.0f * q, quadric[1][1] = 0.5f * q, quadric[2][2] = 0.25f * q;
    quadric[0][1] = quadric[1][0] = 0.4f * q;
    quadric[1][2] = quadric[2][1] = 0.2f * q;
    for (int i = 0; i < 3; ++i) quadric[i][3] = quadric[3][i] = 0.5f * b[i];
    params.quadric_coefficients = quadric;
    for (int i = 0; i < octaves; ++i) params.pnm_alpha[i] = turbulence * std::ldexp(1.0f, -i);

    // White marble with one dark vein per unit of u (at u = 0 mod 1), a soft grey band around it
    // and a faint secondary vein halfway.
    cd_texels.resize(table_size * 3);
    cs_texels.resize(table_size * 3);
    const double pi = 3.14159265358979323846;
    for (int i = 0; i < table_size; ++i) {
        const double t = (i + 0.5) / table_size, s1 = std::abs(std::sin(pi * t)), s2 = std::abs(std::cos(pi * t));
        const double w = std::min(1.0, 0.85 * std::pow(1 - s1, 4) + 0.25 * (1 - s1) + 0.3 * std::pow(1 - s2, 10));
        const double base[3] = {0.93, 0.92, 0.89}, dark[3] = {0.28, 0.30, 0.36};
        for (int c = 0; c < 3; ++c) cd_texels[3 * i + c] = quantise(base[c] + (dark[c] - base[c]) * w);
        // Polished stone: the veins are as shiny as the rest.
        cs_texels[3 * i + 0] = cs_texels[3 * i + 1] = cs_texels[3 * i + 2] = quantise(0.45);
    }
    params.pnm_cd.load(cd_texels.data(), table_size);
    params.pnm_cs.load(cs_texels.data(), table_size);
    params.phong_exp = exponent;
    params.phong_exp.constant(true);  // fixed: kernels take pow(x, n) by repeated squaring
    vertex_shader = marble_vertex_shader(attrs, params);
    fragment_shader = marble_fragment_shader(params);
    set_tier(tier);
    prepare(View{});
}

void MarbleScene::place(const View& view, const glm::mat4& world) {
    model = glm::scale(world, glm::vec3(model_scale));
    attrs.modelview = view.camera.view() * model;
    attrs.perspective = view.camera.projection(view.width, view.height);
}

void MarbleScene::prepare(const View& view) { place(view, turn(view.t)); }

void MarbleScene::bind(pipeline::Context& ctx) {
    bind_state(ctx);
    // pnm0's inputs: nm (normal), pm (position).
    const size_t stride = 8 * sizeof(float);
    const size_t n = mesh.vertices.size() / 8;  // vertices: draws are checked against it
    ctx.param_pointer(0, 3, stride, mesh.vertices.data() + 3, n);
    ctx.param_pointer(1, 3, stride, mesh.vertices.data(), n);
}

void MarbleScene::draw(pipeline::Context& ctx) {
    bind(ctx);
    ctx.draw_elements(pipeline::Primitive::Triangles, int(mesh.indices.size()), mesh.indices.data());
}

std::string MarbleScene::description() const {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "scene=marble sphere=201x250 r=%g (model) scale=%g vertex=pnm0 fragment=pnm1 "
                  "A=[[1,.4,0],[.4,.5,.2],[0,.2,.25]]*%g linear=(%g,%g,%g) octaves=%d alpha=%g*0.5^i exp=%g",
                  model_radius, model_scale, quadric[0][0], 2 * quadric[0][3], 2 * quadric[1][3], 2 * quadric[2][3],
                  octaves, turbulence, exponent);
    return buf;
}

std::unique_ptr<Scene> make_marble_scene(ir::Tier tier) { return std::make_unique<MarbleScene>(tier); }

}  // namespace smash::examples
