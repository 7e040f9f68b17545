// A scene from a glTF or OBJ file (smash::assets): every mesh drawn with its material as smash
// shaders. glTF metallic-roughness materials get the PBR shaders of shaders/pbr.hpp, OBJ/MTL
// materials the paper's Phong shaders (5.1, 5.2) with kd = Kd x map_Kd and ks = Ks as 8-bit maps
// and exponent Ns; `shader` overrides every material ("pbr", "phong", or the paper's solid
// textures "marble" and "wood" (7.1, 7.2), borrowed from their example scenes, on the model
// scaled into their model space). The model turns by t radians about the vertical axis through
// its bounding sphere's centre, or, with an animation, the animation plays: each prepare() poses
// the asset at the view's t seconds (assets::pose), the camera framing the pose as loaded.
//
// Vertex colours (COLOR_0) and texture coordinate set 1 are read by the PBR shaders only; an MTL
// material with a normal map (`norm`, or `map_Bump` taken as one) is drawn by the PBR shaders
// (a dielectric of roughness sqrt(2 / (Ns + 2))), since the paper's Phong shaders have no
// tangent space.
//
// glTF alpha modes (PBR shading only; --shader phong|marble|wood draw every mesh opaque): MASK
// meshes are drawn with the compositor's alpha test (their shader's alpha is 0 below the cutoff);
// BLEND meshes after every other mesh, back to front by the distance from the eye to the centre of
// each mesh's box (a stable sort: equal distances keep file order), premultiplied "over" with
// depth test on and depth writes off. The sort is per draw, not per triangle: meshes that
// interpenetrate, or one mesh's own overlapping triangles, blend in their submission order.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include <smash/assets/asset.hpp>

#include "../shaders.hpp"
#include "../shaders/pbr.hpp"
#include "marble.hpp"
#include "scene.hpp"
#include "wood.hpp"

namespace smash::examples {

class AssetScene : public Scene {
public:
    enum class Shading { Pbr, Phong, Solid };
    // One shader pair and what it reads, per material (the last one: meshes without a material).
    struct Pass {
        Shading shading = Shading::Pbr;
        std::unique_ptr<PbrMaterial> pbr;
        std::unique_ptr<PhongMaterial> phong;
        std::vector<uint8_t> kd_rgb8, ks_rgb8;  // Phong: the maps loaded (RGB8)
        int kd_width = 1, kd_height = 1, ks_width = 1, ks_height = 1;
        float exponent = 1;
        bool textured = false;
        bool tangents = false;  // a normal map: the vertex stage takes Mesh::tangents
        bool uv1 = false;       // a map reads texture coordinate set 1: the vertex stage takes Mesh::uvs1
        bool colored = false;   // a mesh of the material has COLOR_0: the vertex stage takes Mesh::colors
        assets::Material::Alpha alpha = assets::Material::Alpha::Opaque;  // how the pass is composited
        SmShader vertex_shader, fragment_shader;
    };

    // `shader`: "" (each material's own), "pbr", "phong", "marble" or "wood"; `camera`: a file camera's index, or
    // -1 for the default framing of the bounding sphere; `animation`: a glTF animation's index, played
    // at time t seconds (the model then does not turn), or -1.
    AssetScene(assets::Asset asset, ir::Tier tier, const std::string& shader = "", int camera = -1, int animation = -1);

    static const char* shader_names() { return "pbr, phong, marble, wood"; }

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
    // Each mesh's box centre (world space), and the order prepare() drew them in for its view: the
    // opaque and MASK meshes in file order, then the BLEND ones farthest first.
    std::vector<glm::vec3> mesh_centre;
    std::vector<size_t> draw_order;
    PbrAttributes pbr_attrs;
    PbrLights lights;
    PhongAttributes phong_attrs;
    glm::mat4 model{1.0f};
    glm::vec3 centre{0.0f};
    float radius = 1;
    int camera_index = -1;
    int animation = -1;
    // --shader marble|wood: the example scene lending its shaders, attributes and colour tables,
    // each mesh's positions in its model space (the bounding sphere scaled to solid_radius about
    // the origin), and that space's matrix to the world.
    std::unique_ptr<MarbleScene> marble;
    std::unique_ptr<WoodScene> wood;
    struct Solid {
        PhongAttributes* attrs = nullptr;
        const MarbleParameters* params = nullptr;
        const std::vector<uint8_t>* cd_texels = nullptr;
        const std::vector<uint8_t>* cs_texels = nullptr;
        SmShader* vertex_shader = nullptr;
        SmShader* fragment_shader = nullptr;
        float radius = 1;
    } solid;
    std::vector<std::vector<float>> solid_positions;
    glm::mat4 solid_to_world{1.0f};

private:
    std::vector<std::vector<float>> zero_uvs_;  // for meshes without uvs that a pass needs them for
    std::vector<std::vector<float>> white_;     // for meshes without colours in a pass that reads them
    std::vector<std::shared_ptr<SmTexture2D<4>>> pbr_textures_;
    std::shared_ptr<SmTexture2D<4>> pbr_texture(int index);
};

}  // namespace smash::examples
