// `showcase`: the library's materials side by side on a tiled ground: a high-resolution torus with
// the separable BRDFs (brdf), a marble sphere, a wood block and the textured Phong sphere, over
// 1 M triangles in five draws with different shaders bound between them. t turns every object
// about its own vertical axis; the ground stays put.
#pragma once

#include <cstdint>
#include <vector>

#include "../shaders.hpp"
#include "brdf.hpp"
#include "marble.hpp"
#include "mesh.hpp"
#include "phong.hpp"
#include "scene.hpp"
#include "wood.hpp"

namespace smash::examples {

class ShowcaseScene : public Scene {
public:
    // One point light for every object, in eye space (the paper's shaders take it in VCS).
    glm::vec3 light_position{2, 4, 2}, light_color{100, 100, 100};

    // The ground: the Phong shaders of 5.1, 5.2 on a grid, kd a tile pattern, ks uniform.
    static constexpr int ground_texture_size = 256;
    static constexpr float ground_half_x = 4.5f, ground_half_z = 3.5f, ground_tile = 2.0f;  // 2x2 tiles a texture
    static constexpr int ground_quads_x = 288, ground_quads_z = 224;
    static constexpr float ground_exponent = 20.0f;
    PhongAttributes ground_attrs;
    PhongMaterial ground_material;
    std::vector<uint8_t> ground_kd_texels, ground_ks_texels;  // RGB8, ground_texture_size^2 each
    Mesh ground = make_ground(ground_half_x, ground_half_z, ground_quads_x, ground_quads_z, ground_tile);
    SmShader ground_vertex_shader, ground_fragment_shader;
    glm::mat4 ground_model{1.0f};

    // The objects, each a scene of the library with its own shaders and attributes; after
    // prepare() each one's `model` and `attrs` hold its matrices for the frame. Drawn in this
    // order, the ground last (so that early z skips the ground behind them).
    static constexpr int torus_rings = 1024, torus_sides = 384;
    BrdfScene brdf;
    MarbleScene marble;
    WoodScene wood;
    PhongScene phong;
    // Where each object stands: translate(position) * rotate(turn + t, y) (* scale), by prepare().
    glm::mat4 brdf_world{1.0f}, marble_world{1.0f}, wood_world{1.0f}, phong_world{1.0f};

    explicit ShowcaseScene(ir::Tier tier);
    Camera default_camera() const override;
    void bind(pipeline::Context& ctx) override;
    void prepare(const View& view) override;
    void frame(pipeline::Context& ctx) override;
    std::string description() const override;
    std::vector<SmShader*> shaders() override;
    size_t triangles() const override;
};

std::unique_ptr<Scene> make_showcase_scene(ir::Tier tier);

}  // namespace smash::examples
