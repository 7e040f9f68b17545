// `glass`: the marble sphere inside a glass shell (examples/shaders/glass.hpp), the transparent
// example: the shell is drawn after the marble, blended "over" (premultiplied alpha, OpenEXR's
// convention) without depth writes, its back faces first and then its front faces, so every
// pixel composites back to front: marble (or nothing), the far wall, the near wall.
#pragma once

#include "../shaders/glass.hpp"
#include "marble.hpp"

namespace smash::examples {

class GlassScene : public Scene {
public:
    static constexpr float shell_radius = 0.95f;  // world units, about the marble's 0.75
    static constexpr int shell_stacks = 101, shell_slices = 126;
    MarbleScene marble;
    PhongAttributes shell_attrs{"glass_"};  // the shell's matrices and light (the marble's light)
    GlassMaterial material;
    SphereMesh shell = make_sphere(shell_stacks, shell_slices, shell_radius);
    SmShader shell_vertex_shader, shell_fragment_shader;
    glm::mat4 shell_model{1.0f};

    explicit GlassScene(ir::Tier tier);
    void bind(pipeline::Context& ctx) override;
    void prepare(const View& view) override;
    // The marble, then the shell's back and front faces blended over it.
    void frame(pipeline::Context& ctx) override;
    std::string description() const override;
    size_t triangles() const override { return marble.triangles() + 2 * shell.indices.size() / 3; }
    std::vector<SmShader*> shaders() override;
};

std::unique_ptr<Scene> make_glass_scene(ir::Tier tier);

}  // namespace smash::examples
