#include "glass.hpp"

#include <cstdio>

namespace smash::examples {

GlassScene::GlassScene(ir::Tier tier) : marble(tier) {
    shell_attrs.light_color = glm::vec3(10, 10, 10);
    shell_attrs.light_position = glm::vec3(2, 2, 2);
    material.glass_tint = glm::vec3(0.55f, 0.75f, 0.9f);
    material.glass_f0 = 0.08f;
    material.glass_highlight = glm::vec3(0.9f, 0.9f, 0.85f);
    shell_vertex_shader = glass_vertex_shader(shell_attrs);
    shell_fragment_shader = glass_fragment_shader(material);
    shell_vertex_shader.set_tier(tier);
    shell_fragment_shader.set_tier(tier);
    prepare(View{});
}

void GlassScene::prepare(const View& view) {
    marble.prepare(view);
    shell_model = turn(view.t);
    shell_attrs.modelview = view.camera.view() * shell_model;
    shell_attrs.perspective = view.camera.projection(view.width, view.height);
}

void GlassScene::bind(pipeline::Context& ctx) { marble.bind(ctx); }

void GlassScene::frame(pipeline::Context& ctx) {
    ctx.clear(true, true);
    marble.draw(ctx);
    ctx.bind(shell_vertex_shader);
    ctx.bind(shell_fragment_shader);
    const size_t stride = 8 * sizeof(float), n = shell.vertex_count();
    ctx.param_pointer(0, 3, stride, shell.vertices.data() + 3, n);  // nm
    ctx.param_pointer(1, 3, stride, shell.vertices.data(), n);      // pm
    ctx.depth_write(false);
    ctx.blend(true);
    ctx.blend_func(pipeline::BlendFactor::One, pipeline::BlendFactor::OneMinusSrcAlpha);
    for (pipeline::CullMode faces : {pipeline::CullMode::Front, pipeline::CullMode::Back}) {
        ctx.cull(faces);  // the far wall first: back to front
        ctx.draw_elements(pipeline::Primitive::Triangles, int(shell.indices.size()), shell.indices.data());
    }
    ctx.blend(false);
    ctx.depth_write(true);
    ctx.cull(pipeline::CullMode::None);
    ctx.finish();
}

std::string GlassScene::description() const {
    char buf[160];
    std::snprintf(buf, sizeof buf, " | shell=%dx%d r=%g vertex=glass0 fragment=glass1 blend=over(premultiplied)",
                  shell_stacks, shell_slices, shell_radius);
    return "scene=glass " + marble.description().substr(6) + buf;
}

std::vector<SmShader*> GlassScene::shaders() {
    return {&marble.vertex_shader, &marble.fragment_shader, &shell_vertex_shader, &shell_fragment_shader};
}

std::unique_ptr<Scene> make_glass_scene(ir::Tier tier) { return std::make_unique<GlassScene>(tier); }

}  // namespace smash::examples
