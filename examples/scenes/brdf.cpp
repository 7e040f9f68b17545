#include "brdf.hpp"

#include <cstdio>

namespace smash::examples {

BrdfScene::BrdfScene(ir::Tier tier, int rings, int sides)
    : rings(rings), sides(sides), mesh(make_torus(rings, sides, major_radius, minor_radius)) {
    // The factorisation's defaults (16 x 16 texels a face, fitted on a 16 x 16 hemisphere grid)
    // take about 0.1 s a BRDF; brdf_factor_test measures their errors.
    const Brdf brdfs[materials] = {cook_torrance, ward};
    for (int m = 0; m < materials; ++m) {
        factors[m] = factorise(brdfs[m], factor_options);
        errors[m] = factor_error(brdfs[m], factors[m]);
        hf.hf_p[m].load(factors[m].p.data(), factors[m].size);
        hf.hf_q[m].load(factors[m].q.data(), factors[m].size);
        hf.hf_alpha[m] = float(factors[m].alpha);
    }

    // The material map: a map_cells_u x map_cells_v checker over the torus's (u, v), brushed
    // blue Ward in the odd cells and gold Cook-Torrance in the even ones.
    for (auto& t : mat_texels) t.resize(size_t(map_size) * map_size);
    for (int y = 0; y < map_size; ++y)
        for (int x = 0; x < map_size; ++x) {
            const bool odd = ((x * map_cells_u / map_size) + (y * map_cells_v / map_size)) & 1;
            mat_texels[0][size_t(y) * map_size + x] = odd ? 0.0f : 1.0f;
            mat_texels[1][size_t(y) * map_size + x] = odd ? 1.0f : 0.0f;
        }
    for (int m = 0; m < materials; ++m) hf.hf_mat[m].load(mat_texels[m].data(), map_size, map_size);

    // A bright light: a metal's BRDF is mostly its lobe, so the rest of the torus is dark.
    attrs.light_color = glm::vec3(60, 60, 60);
    attrs.light_position = glm::vec3(2.5f, 3.0f, 1.0f);
    vertex_shader = brdf_vertex_shader(attrs);
    fragment_shader = brdf_fragment_shader(hf);
    vertex_shader.set_tier(tier);
    fragment_shader.set_tier(tier);
    prepare(View{.camera = default_camera()});
}

Camera BrdfScene::default_camera() const {
    Camera c;
    c.eye = {0, 1.45f, 2.2f};
    c.target = {0, -0.05f, 0};
    return c;
}

void BrdfScene::place(const View& view, const glm::mat4& world) {
    model = world;
    attrs.modelview = view.camera.view() * model;
    attrs.perspective = view.camera.projection(view.width, view.height);
}

void BrdfScene::prepare(const View& view) { place(view, turn(view.t)); }

void BrdfScene::bind(pipeline::Context& ctx) { bind_scene_state(ctx); }

void BrdfScene::draw(pipeline::Context& ctx) {
    ctx.bind(vertex_shader);
    ctx.bind(fragment_shader);
    // hf0's inputs: ui (uv), t1, t2 (tangents), pm (position).
    const size_t stride = Mesh::stride * sizeof(float);
    const size_t n = mesh.vertex_count();  // vertices: draws are checked against it
    ctx.param_pointer(0, 2, stride, mesh.at(Mesh::uv), n);
    ctx.param_pointer(1, 3, stride, mesh.at(Mesh::tangent), n);
    ctx.param_pointer(2, 3, stride, mesh.at(Mesh::bitangent), n);
    ctx.param_pointer(3, 3, stride, mesh.at(Mesh::position), n);
    ctx.draw_elements(pipeline::Primitive::Triangles, int(mesh.indices.size()), mesh.indices.data());
}

void BrdfScene::frame(pipeline::Context& ctx) {
    ctx.clear(true, true);
    draw(ctx);
    ctx.finish();
}

std::string BrdfScene::description() const {
    char buf[320];
    std::snprintf(buf, sizeof buf,
                  "scene=brdf torus=%zux%zu R=%g r=%g vertex=hf0 fragment=hf1 M=2 (cook-torrance m=%g, ward ax=%g "
                  "ay=%g) cube=%d mat=checker%dx%d factor-rms: cook-torrance %.4f, ward %.4f (relative)",
                  size_t(rings), size_t(sides), major_radius, minor_radius, cook_torrance.m, ward.alpha_x, ward.alpha_y,
                  factors[0].size, map_cells_u, map_cells_v, errors[0].gpu.relative_rms, errors[1].gpu.relative_rms);
    return buf;
}

std::unique_ptr<Scene> make_brdf_scene(ir::Tier tier) { return std::make_unique<BrdfScene>(tier); }

}  // namespace smash::examples
