// A scene from a glTF or OBJ file (smash::assets): every mesh drawn with its material as smash
// shaders. glTF metallic-roughness materials get the PBR shaders of shaders/pbr.hpp, OBJ/MTL
// materials the paper's Phong shaders (5.1, 5.2) with kd = Kd x map_Kd and ks = Ks as 8-bit maps
// and exponent Ns; `shader` overrides every material ("pbr" or "phong"). The model turns by t
// radians about the vertical axis through its bounding sphere's centre.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <smash/assets/asset.hpp>

#include "../shaders.hpp"
#include "../shaders/pbr.hpp"
#include "scene.hpp"

namespace smash::examples {

class AssetScene : public Scene {
public:
    enum class Shading { Pbr, Phong };
    // One shader pair and what it reads, per material (the last one: meshes without a material).
    struct Pass {
        Shading shading = Shading::Pbr;
        std::unique_ptr<PbrMaterial> pbr;
        std::unique_ptr<PhongMaterial> phong;
        std::vector<uint8_t> kd_rgb8, ks_rgb8;  // Phong: the maps loaded (RGB8)
        int kd_width = 1, kd_height = 1;
        float exponent = 1;
        bool textured = false;
        SmShader vertex_shader, fragment_shader;
    };

    // `shader`: "" (each material's own), "pbr" or "phong"; `camera`: a file camera's index, or
    // -1 for the default framing of the bounding sphere.
    AssetScene(assets::Asset asset, ir::Tier tier, const std::string& shader = "", int camera = -1);

    static const char* shader_names() { return "pbr, phong"; }

    Camera default_camera() const override;
    void bind(pipeline::Context& ctx) override;
    void prepare(const View& view) override;
    void frame(pipeline::Context& ctx) override;
    std::string description() const override;
    size_t triangles() const override { return asset.triangles(); }
    std::vector<SmShader*> shaders() override;

    // Public for the tests' references: the asset, its passes (materials.size() + 1), each mesh's
    // pass, and the last prepare()'s matrices and eye-space lights.
    assets::Asset asset;
    std::vector<Pass> passes;
    std::vector<int> mesh_pass;
    PbrAttributes pbr_attrs;
    PbrLights lights;
    PhongAttributes phong_attrs;
    glm::mat4 model{1.0f};
    glm::vec3 centre{0.0f};
    float radius = 1;
    int camera_index = -1;

private:
    std::vector<std::vector<float>> zero_uvs_;  // for meshes without uvs that a pass needs them for
    std::vector<std::shared_ptr<SmTexture2D<4>>> pbr_textures_;
    std::shared_ptr<SmTexture2D<4>> pbr_texture(int index);
};

}  // namespace smash::examples
