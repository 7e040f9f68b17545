// `marble`: Hart et al.'s parameterised solid texture (7.1, 7.2) on the peer sphere:
// u = x^T A x + turbulence(x), A a 4x4 whose 4th row and column hold the linear term that marble
// needs (plus a weak quadratic part that bends the veins), turbulence weights 1.4 * 0.5^i over 4
// octaves, colour tables of white marble with dark veins as 1D MIP-mapped textures, Blinn-Phong on
// top. The sphere is radius model_radius in model space and model_scale * model_radius = 0.75 in
// the world (see marble.cpp for why).
#pragma once

#include <cstdint>
#include <vector>

#include "sphere.hpp"

namespace smash::examples {

class MarbleScene : public SphereSceneBase {
public:
    static constexpr int table_size = 256;
    static constexpr int octaves = 4;
    static constexpr float exponent = 40.0f;
    static constexpr float model_radius = 3.0f, model_scale = 0.75f / model_radius;
    static constexpr float turbulence = 1.4f;  // pnm_alpha[i] = turbulence * 0.5^i
    MarbleParameters params;
    glm::mat4 quadric{0.0f};                    // the A loaded into quadric_coefficients
    std::vector<uint8_t> cd_texels, cs_texels;  // RGB8 colour tables, table_size texels each

    explicit MarbleScene(ir::Tier tier);
    void bind(pipeline::Context& ctx) override;
    // Sets `model` = rotation by t about y * scale(model_scale), and the matrices.
    void prepare(const View& view) override;
    std::string description() const override;

    // For scenes that combine several objects: sets model = world * scale(model_scale) and the
    // matrices for `view`; draw() binds the shaders and arrays and draws (no clear, no finish).
    void place(const View& view, const glm::mat4& world);
    void draw(pipeline::Context& ctx);
};

std::unique_ptr<Scene> make_marble_scene(ir::Tier tier);

}  // namespace smash::examples
