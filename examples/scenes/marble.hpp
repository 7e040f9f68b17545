// `marble`: Hart et al.'s parameterised solid texture (7.1, 7.2) on the peer sphere:
// u = x^T A x + turbulence(x) with A in the upper-left 3x3 of a 4x4, turbulence weights 0.5^i
// over 4 octaves, the PEER_SCENE.md colour tables as 1D MIP-mapped textures, Blinn-Phong on top.
#pragma once

#include <cstdint>
#include <vector>

#include "sphere.hpp"

namespace smash::examples {

class MarbleScene : public SphereSceneBase {
public:
    static constexpr int table_size = 256;
    MarbleParameters params;
    glm::mat4 quadric{0.0f};                    // the A loaded into quadric_coefficients
    std::vector<uint8_t> cd_texels, cs_texels;  // RGB8 colour tables, table_size texels each
    static constexpr int octaves = 4;
    static constexpr float exponent = 40.0f;

    explicit MarbleScene(ir::Tier tier);
    void bind(pipeline::Context& ctx) override;
    std::string description() const override;
};

std::unique_ptr<Scene> make_marble_scene(ir::Tier tier);

}  // namespace smash::examples
