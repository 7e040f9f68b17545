// The docs/peer-scene.md sphere shared by the `phong` and `marble` scenes: 201x250 UV sphere of
// radius 0.75 at the origin, light at (2,2,2) in eye space with colour (10,10,10), depth test
// GL_LESS, no culling, cleared to (0,0,0,0) and depth 1. The model turns by t radians about y.
#pragma once

#include "../sphere_scene.hpp"
#include "scene.hpp"

namespace smash::examples {

class SphereSceneBase : public Scene {
public:
    PhongAttributes attrs;
    SphereMesh mesh = make_sphere();
    SmShader vertex_shader, fragment_shader;
    // The model matrix of the last prepare() (rotation by t about y).
    glm::mat4 model{1.0f};

    SphereSceneBase();
    void prepare(const View& view) override;
    void frame(pipeline::Context& ctx) override;
    size_t triangles() const override { return mesh.indices.size() / 3; }
    std::vector<SmShader*> shaders() override { return {&vertex_shader, &fragment_shader}; }

protected:
    void set_tier(ir::Tier tier);
    // Shaders and GL state; the scene then points the vertex arrays at its shader's inputs.
    void bind_state(pipeline::Context& ctx);
};

}  // namespace smash::examples
