// Meshes the wood, brdf and showcase scenes generate in code: interleaved position, normal, uv and
// the two tangents the paper's BRDF shader (6.1) takes, with uint32 triangle indices.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace smash::examples {

// Per vertex, `stride` floats: position (3), normal (3), uv (2), primary tangent t1 (3) and
// secondary tangent t2 = normal x t1 (3), all unit length, so t1 x t2 = normal as the BRDF vertex
// shader assumes. Triangles are counter-clockwise seen from outside.
struct Mesh {
    static constexpr int stride = 14;
    static constexpr int position = 0, normal = 3, uv = 6, tangent = 8, bitangent = 11;  // float offsets

    std::vector<float> vertices;
    std::vector<uint32_t> indices;

    size_t vertex_count() const { return vertices.size() / stride; }
    size_t triangles() const { return indices.size() / 3; }
    // The first vertex's component at `offset`, for Context::param_pointer.
    const float* at(int offset) const { return vertices.data() + offset; }
};

// Sphere of `radius` at the origin, `stacks` x `slices` quads: u = j / slices round y (from -z
// towards -x, as make_sphere in sphere_scene.hpp), v = i / stacks from the north pole; t1 points
// along +u. The pole rows are triangles.
Mesh make_uv_sphere(int stacks, int slices, float radius);

// Torus round the y axis: tube of radius `minor` at distance `major` from the axis, `rings` x
// `sides` quads; u = i / rings round y, v = j / sides round the tube; t1 along +u.
Mesh make_torus(int rings, int sides, float major, float minor);

// Box centred at the origin with the given half extents, each face `n` x `n` quads with flat
// normals; uv in [0, 1] per face, t1 along the face's +u.
Mesh make_box(const glm::vec3& half_extent, int n);

// The plane y = 0 over [-half_x, half_x] x [-half_z, half_z], nx x nz quads, normal +y, uv = world
// (x, z) / tile (so a texture with Wrap::Repeat tiles every `tile` units), t1 = +x.
Mesh make_ground(float half_x, float half_z, int nx, int nz, float tile);

}  // namespace smash::examples
