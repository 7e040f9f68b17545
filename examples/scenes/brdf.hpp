// `brdf`: separable BRDFs with material mapping (the paper's 6.1, 6.2) on a torus: two analytic
// BRDFs (Cook-Torrance gold, Ward anisotropic blue) factorised homomorphically into cube maps p
// and q (brdf_factor.hpp), blended by a material map of regions, lit by one point light.
#pragma once

#include <vector>

#include "../brdf_factor.hpp"
#include "../shaders.hpp"
#include "mesh.hpp"
#include "scene.hpp"

namespace smash::examples {

class BrdfScene : public Scene {
public:
    static constexpr int materials = 2;
    static constexpr int map_size = 256;                               // the material map, map_size^2 texels
    static constexpr int map_cells_u = 12, map_cells_v = 4;            // its checker of regions
    static constexpr float major_radius = 0.62f, minor_radius = 0.3f;  // the torus, round y

    CookTorrance cook_torrance;  // material 0
    Ward ward;                   // material 1: lobe narrower along t1 (round the ring) than t2
    FactorOptions factor_options;
    Factorisation factors[materials];
    // Of each factorisation against its analytic BRDF (factor_error's defaults: 20000 random
    // cosine-weighted pairs); gpu.relative_rms is the figure description() prints.
    FactorError errors[materials];
    // t_m(u): one channel, map_size^2 texels each, t_0 + t_1 = 1 everywhere.
    std::vector<float> mat_texels[materials];

    PhongAttributes attrs;
    BrdfMaterials hf{materials};
    int rings, sides;  // the torus's quads round y and round the tube
    Mesh mesh;
    SmShader vertex_shader, fragment_shader;
    glm::mat4 model{1.0f};  // of the last prepare() or place()

    explicit BrdfScene(ir::Tier tier, int rings = 256, int sides = 128);
    Camera default_camera() const override;
    void bind(pipeline::Context& ctx) override;
    void prepare(const View& view) override;  // place(view, rotation by t about y)
    void frame(pipeline::Context& ctx) override;
    std::string description() const override;
    size_t triangles() const override { return mesh.triangles(); }
    std::vector<SmShader*> shaders() override { return {&vertex_shader, &fragment_shader}; }

    // For scenes that combine several objects: sets model = world and the matrices for `view`;
    // draw() binds the shaders and arrays and draws (no clear, no finish).
    void place(const View& view, const glm::mat4& world);
    void draw(pipeline::Context& ctx);
};

std::unique_ptr<Scene> make_brdf_scene(ir::Tier tier);

}  // namespace smash::examples
