// `wood`: Hart et al.'s parameterised solid texture (7.1, 7.2) with the paper's pnm0/pnm1 shaders
// as wood: u = x^T A x + turbulence(x), A a cylinder round an axis parallel to the model's x axis
// and off the block's centre (so the quadric has linear terms), light and dark wood colour tables
// as 1D MIP-mapped textures that repeat every ring, Blinn-Phong on top. The mesh is a block cut
// from a log: its end faces show the rings as arcs, its long faces as stripes.
#pragma once

#include <cstdint>
#include <vector>

#include "../shaders.hpp"
#include "mesh.hpp"
#include "scene.hpp"

namespace smash::examples {

class WoodScene : public Scene {
public:
    static constexpr int table_size = 256;
    static constexpr int octaves = 4;
    static constexpr float exponent = 30.0f;
    // The block in model space, half extents (model units); the model matrix scales it by
    // model_scale into the world (see wood.cpp for why the model space is larger than the world).
    static constexpr float half_x = 2.0f, half_y = 1.2f, half_z = 1.2f;
    static constexpr int face_quads = 32;  // per face edge
    static constexpr float model_scale = 0.5f;
    // The rings' axis: parallel to x through (y, z) = (axis_y, axis_z), rings_per_unit2 rings per
    // unit of squared distance from it (u = rings_per_unit2 * r^2 + turbulence).
    static constexpr float axis_y = -1.7f, axis_z = -1.5f, rings_per_unit2 = 0.55f;

    PhongAttributes attrs;
    MarbleParameters params;                    // pnm0/pnm1's attributes and colour tables
    glm::mat4 quadric{0.0f};                    // the A loaded into quadric_coefficients
    float alpha[octaves] = {};                  // the turbulence weights loaded into pnm_alpha
    std::vector<uint8_t> cd_texels, cs_texels;  // RGB8 colour tables, table_size texels each
    Mesh mesh = make_box({half_x, half_y, half_z}, face_quads);
    SmShader vertex_shader, fragment_shader;
    glm::mat4 model{1.0f};  // of the last prepare() or place(): world * scale(model_scale)

    explicit WoodScene(ir::Tier tier);
    Camera default_camera() const override;
    void bind(pipeline::Context& ctx) override;
    void prepare(const View& view) override;  // place(view, rotation by t about y)
    void frame(pipeline::Context& ctx) override;
    std::string description() const override;
    size_t triangles() const override { return mesh.triangles(); }
    std::vector<SmShader*> shaders() override { return {&vertex_shader, &fragment_shader}; }

    // For scenes that combine several objects: sets model = world * scale(model_scale) and the
    // matrices for `view`; draw() binds the shaders and arrays and draws (no clear, no finish).
    void place(const View& view, const glm::mat4& world);
    void draw(pipeline::Context& ctx);
};

std::unique_ptr<Scene> make_wood_scene(ir::Tier tier);

}  // namespace smash::examples
