// Assets from files: glTF 2.0 (.gltf with external or embedded buffers, .glb) and OBJ + MTL,
// read into world-space triangle meshes, materials, decoded textures, cameras and lights that a
// renderer draws without knowing the file format. Not a renderer: the shaders live with the
// program that draws (examples/scenes/asset.cpp).
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <glm/glm.hpp>
#include <smash/ir/texture.hpp>

namespace smash::assets {

// A decoded image with the sampler a material reads it through. Texels are RGBA8, row 0 first
// as stored in the file (glTF's uv (0, 0) is the first texel; OBJ's v is flipped on load to
// match), so a texture coordinate t addresses row t * height.
struct Texture {
    std::string name;  // "images[2] 'wood.png'", "map_Kd 'brick.jpg'"
    int width = 0, height = 0;
    std::vector<uint8_t> rgba8;
    ir::Wrap wrap_s = ir::Wrap::Repeat, wrap_t = ir::Wrap::Repeat;
    ir::Filter filter = ir::Filter::Linear;
    ir::MipFilter mip = ir::MipFilter::Linear;
    bool srgb = false;  // colour data (base colour, emissive, map_Kd): sRGB-encoded
};

// glTF's metallic-roughness material (spec 3.9.2), or an MTL Phong material (Kd, Ks, Ns,
// map_Kd, map_Ks, and a tangent-space normal map from `norm` or `map_Bump`). Texture fields
// index Asset::textures, -1 for none; each glTF map's `*_uv` is the texture coordinate set it
// reads (its textureInfo's texCoord: 0 reads Mesh::uvs, 1 Mesh::uvs1).
struct Material {
    enum class Model { MetallicRoughness, Phong };
    enum class Alpha { Opaque, Mask, Blend };
    std::string name;
    Model model = Model::MetallicRoughness;
    // Metallic-roughness (defaults as the glTF spec).
    glm::vec4 base_color{1.0f};
    float metallic = 1, roughness = 1;
    glm::vec3 emissive{0.0f};
    float occlusion_strength = 1, normal_scale = 1;
    int base_color_texture = -1, metallic_roughness_texture = -1, normal_texture = -1, occlusion_texture = -1,
        emissive_texture = -1;
    int base_color_uv = 0, metallic_roughness_uv = 0, normal_uv = 0, occlusion_uv = 0, emissive_uv = 0;
    Alpha alpha_mode = Alpha::Opaque;
    float alpha_cutoff = 0.5f;
    bool double_sided = false;
    // Phong (MTL).
    glm::vec3 kd{0.8f}, ks{0.0f};
    float ns = 1;
    int kd_texture = -1, ks_texture = -1;  // normal_texture and normal_scale also serve MTL (set 0)

    bool uses_texcoords() const {
        return base_color_texture >= 0 || metallic_roughness_texture >= 0 || normal_texture >= 0 ||
               occlusion_texture >= 0 || emissive_texture >= 0 || kd_texture >= 0 || ks_texture >= 0;
    }
    // Whether a map reads texture coordinate set `set` (0 or 1).
    bool uses_texcoord_set(int set) const {
        const std::pair<int, int> maps[] = {{base_color_texture, base_color_uv},
                                            {metallic_roughness_texture, metallic_roughness_uv},
                                            {normal_texture, normal_uv},
                                            {occlusion_texture, occlusion_uv},
                                            {emissive_texture, emissive_uv},
                                            {kd_texture, 0},
                                            {ks_texture, 0}};
        for (const auto& [texture, uv] : maps)
            if (texture >= 0 && uv == set) return true;
        return false;
    }
};

// One drawable: a glTF primitive instanced by one node (or an OBJ shape's faces of one material),
// transformed to world space. Counter-clockwise triangles seen from the front, also under a
// mirroring node transform.
struct Mesh {
    std::string name;              // "meshes[2].primitives[0] (nodes[5])", "shape 'body'"
    std::vector<float> positions;  // 3 per vertex, world space, finite
    std::vector<float> normals;    // 3 per vertex, unit length
    std::vector<float> uvs;        // 2 per vertex, or empty when the file has none
    std::vector<float> uvs1;       // TEXCOORD_1: 2 per vertex, or empty (read where a map uses set 1)
    // COLOR_0: 4 per vertex, linear RGBA (alpha 1 from a VEC3), or empty; multiplies the base
    // colour and its alpha (glTF 3.7.2.1, 3.9.2).
    std::vector<float> colors;
    // 4 per vertex where the material has a normal map, else empty: a unit tangent along +u (of
    // the normal map's texture coordinate set) and
    // the handedness w = +-1, so that cross(normal, tangent) * w points up the image (the normal
    // map's +Y, glTF 3.7.2.1: towards decreasing v).
    std::vector<float> tangents;
    std::vector<uint32_t> indices;   // 3 per triangle, each below the vertex count
    int material = -1;               // index into Asset::materials; -1: the default material
    bool normals_computed = false;   // the file had none: area-weighted from the triangles
    bool tangents_computed = false;  // the file had none: from the uvs' gradients (Lengyel's method)
    bool morphed = false;            // morph targets applied with the node's (or mesh's) weights
    bool skinned = false;            // posed by its skin's joints (the node's own transform ignored)

    size_t vertex_count() const { return positions.size() / 3; }
    size_t triangles() const { return indices.size() / 3; }
};

// A perspective camera placed by its node: it looks down its local -z with +y up (glTF 3.10).
struct Camera {
    std::string name;
    glm::mat4 world{1.0f};
    float yfov_radians = 0.8f, znear = 0.01f, zfar = 0;  // zfar 0: infinite
    float aspect = 0;                                    // 0: the viewport's
};

// KHR_lights_punctual, placed by its node: directional and spot lights shine down their local
// -z (`direction`, world space).
struct Light {
    enum class Type { Directional, Point, Spot };
    Type type = Type::Point;
    std::string name;
    glm::vec3 color{1.0f};
    float intensity = 1;  // point, spot: candela (W/sr here); directional: lux (W/m^2)
    glm::vec3 position{0.0f}, direction{0, 0, -1};
    float range = 0;  // point, spot: where the radiance reaches zero (KHR's window); 0: infinite
    float inner_cone = 0, outer_cone = 0.7853981634f;  // spot: radians from the axis, 0 <= inner < outer <= pi/2
};

// A glTF animation: its keyframes span start to end seconds.
struct Animation {
    std::string name;  // "animations[0] 'walk'"
    double start = 0, end = 0;
    size_t channels = 0;
};

namespace detail {
struct Source;
}

// What a load found. Points and lines are skipped (counted); notes say what else was left out.
struct Asset {
    std::string path;
    std::vector<Mesh> meshes;
    std::vector<Material> materials;
    std::vector<Texture> textures;
    std::vector<Camera> cameras;
    std::vector<Light> lights;
    std::vector<Animation> animations;             // glTF: the file's, checked at load; pose() applies one
    std::shared_ptr<const detail::Source> source;  // what pose() reads again (files with animations)
    size_t points_skipped = 0, lines_skipped = 0;
    std::vector<std::string> notes;
    double load_ms = 0;

    size_t triangles() const;
    size_t vertices() const;
    // The bounding sphere of every mesh's world-space vertices (centre of the box, radius to the
    // farthest vertex); radius 0 with no vertex.
    glm::vec3 bounds_min() const, bounds_max() const;
    void bounding_sphere(glm::vec3& centre, float& radius) const;
};

// Limits checked before memory is allocated: a file that declares more is refused, naming the
// element, instead of being read.
struct LoadOptions {
    size_t max_vertices = size_t(1) << 27;  // over every mesh instance, after instancing
    size_t max_triangles = size_t(1) << 27;
    size_t max_texture_pixels = size_t(1) << 26;  // one image (the pipeline's limit)
};

// Reads `path` by its extension (.gltf, .glb, .obj). Bad input (an index out of range, an
// accessor past its buffer view, a missing buffer file, a non-finite position, a node cycle, a
// required extension smash lacks, an image that fails to decode, sizes over the limits) throws
// smash::Error naming the file, the element and what to do.
Asset load(const std::string& path, const LoadOptions& options = {});
Asset load_gltf(const std::string& path, const LoadOptions& options = {});
Asset load_obj(const std::string& path, const LoadOptions& options = {});
// Poses `asset` (loaded from glTF) at time t seconds of animations[animation] (glTF 3.11 and
// appendix C: translation, rotation, scale and morph weight channels; LINEAR, STEP and
// CUBICSPLINE, rotations by shortest-arc slerp or normalised cubic; t clamped to each channel's
// keyframes): the meshes, cameras and lights are read again from the file's buffers with the
// animated node transforms and weights (skins follow their joints). Meshes keep their number and
// order. An index not below animations.size() is an Error.
void pose(Asset& asset, int animation, double t);
// Whether load() takes this path (by extension, any case).
bool is_asset_path(const std::string& path);

}  // namespace smash::assets
