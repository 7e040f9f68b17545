// `phong`: the paper's modified Blinn-Phong shaders (5.1, 5.2) on the peer sphere, with a
// texture-mapped kd (256x256 checker of 32-texel squares) and ks (8-texel stripes), exponent 40.
#pragma once

#include <cstdint>
#include <vector>

#include "sphere.hpp"

namespace smash::examples {

class PhongScene : public SphereSceneBase {
public:
    static constexpr int texture_size = 256;
    PhongMaterial material;
    std::vector<uint8_t> kd_texels, ks_texels;  // RGB8, row-major, texture_size^2 each
    static constexpr float exponent = 40.0f;

    explicit PhongScene(ir::Tier tier);
    void bind(pipeline::Context& ctx) override;
    std::string description() const override;
};

std::unique_ptr<Scene> make_phong_scene(ir::Tier tier);

}  // namespace smash::examples
