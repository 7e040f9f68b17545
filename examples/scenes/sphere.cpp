#include "sphere.hpp"

namespace smash::examples {

SphereSceneBase::SphereSceneBase() {
    attrs.light_color = glm::vec3(10, 10, 10);
    attrs.light_position = glm::vec3(2, 2, 2);
    prepare(View{});
}

void SphereSceneBase::prepare(const View& view) {
    model = turn(view.t);
    attrs.modelview = view.camera.view() * model;
    attrs.perspective = view.camera.projection(view.width, view.height);
}

void SphereSceneBase::set_tier(ir::Tier tier) {
    vertex_shader.set_tier(tier);
    fragment_shader.set_tier(tier);
}

void SphereSceneBase::bind_state(pipeline::Context& ctx) {
    ctx.bind(vertex_shader);
    ctx.bind(fragment_shader);
    bind_scene_state(ctx);
}

void SphereSceneBase::frame(pipeline::Context& ctx) {
    ctx.clear(true, true);
    ctx.draw_elements(pipeline::Primitive::Triangles, int(mesh.indices.size()), mesh.indices.data());
    ctx.finish();
}

}  // namespace smash::examples
