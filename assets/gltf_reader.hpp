// The glTF reader's internals shared by gltf.cpp (accessors, primitives, the entry point),
// gltf_nodes.cpp (the node graph, cameras, lights), gltf_materials.cpp (materials, textures) and
// gltf_skins.cpp (morph target weights, skinning) and gltf_animation.cpp (animations, pose()).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include <glm/gtc/quaternion.hpp>
#include <tiny_gltf.h>

#include "internal.hpp"

namespace smash::assets::detail {

// An accessor after its bounds are checked: `count` elements of `components` values, `stride`
// bytes apart from `data`.
struct Elements {
    const uint8_t* data;
    size_t count, stride;
    int components, component_type;
    bool normalized;
    int index;
};

// One animation channel after its checks (gltf_animation.cpp): its target, its interpolation, the
// keyframe times and the values, `width` floats per keyframe element (3 translation or scale, 4 a
// rotation quaternion x, y, z, w, one per morph target for weights); CUBICSPLINE keyframes hold
// in-tangent, value, out-tangent.
struct Channel {
    enum Path { Translation, Rotation, Scale, Weights } path = Translation;
    enum Interpolation { Linear, Step, Cubic } interpolation = Linear;
    int node = -1, width = 3;
    std::vector<float> times, values;
};

// A node's animated transform parts and morph weights at one time, replacing the node's own.
struct NodePose {
    bool translation = false, rotation = false, scale = false;
    glm::dvec3 t{0.0}, s{1.0};
    glm::dquat r{1, 0, 0, 0};
    std::vector<double> weights;  // empty: not animated
};

// What pose() reads a glTF asset again from: the parsed file (its images' pixels dropped), the
// options it was loaded with and its animations' channels. Kept only for files with animations.
struct Source {
    tinygltf::Model model;
    LoadOptions options;
    std::vector<std::vector<Channel>> animations;
};

// Reads one tinygltf model into an Asset; every failure names the file and the element.
class Reader {
public:
    Reader(const std::string& file, const tinygltf::Model& model, const LoadOptions& options)
        : file_(file), m_(model), options_(options) {}

    // Everything, and the animations' checked channels into `animations`.
    Asset read(std::vector<std::vector<Channel>>& animations);
    // The meshes, cameras and lights (asset.materials already read), with the nodes posed by
    // `poses` (one per node) where given.
    void read_geometry(Asset& asset, const std::vector<NodePose>* poses) const;
    // A channel's value at time t, clamped to its first and last keyframes.
    static std::vector<double> sample(const Channel& c, double t);

private:
    struct Instance {
        int node, mesh;
        glm::dmat4 world;
    };

    [[noreturn]] void fail(const std::string& what) const { detail::fail(file_, what); }
    Elements accessor(int index, const std::string& where, std::initializer_list<int> types,
                      std::initializer_list<int> component_types) const;
    std::vector<float> floats(const Elements& e, const std::string& where, bool check_finite) const;
    void walk_nodes(std::vector<Instance>& instances, Asset& asset) const;
    glm::dmat4 local_matrix(int n) const;
    void read_materials(Asset& asset) const;
    int texture(Asset& asset, const tinygltf::TextureInfo& info, bool srgb, const std::string& where) const;
    void read_primitive(const Instance& inst, int p, Asset& asset) const;
    void read_animations(Asset& asset, std::vector<std::vector<Channel>>& out) const;
    std::vector<float> morph_weights(const Instance& inst, const tinygltf::Primitive& prim,
                                     const std::string& where) const;
    void skin(const Instance& inst, const tinygltf::Primitive& prim, const std::string& where, Mesh& mesh) const;
    size_t primitive_triangles(int mesh, int p, size_t& vertices) const;

    std::string file_;
    const tinygltf::Model& m_;
    const LoadOptions& options_;
    mutable const std::vector<NodePose>* poses_ = nullptr;
    mutable std::vector<glm::dmat4> node_world_;  // each node's world transform, where walk_nodes reached it
    mutable std::vector<char> node_drawn_;
    mutable std::map<std::pair<int, bool>, int> textures_;  // (glTF texture, sRGB) -> Asset::textures
};

}  // namespace smash::assets::detail
