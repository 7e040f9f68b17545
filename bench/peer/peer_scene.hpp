// The peer-comparison scene of docs/peer-scene.md as plain data: mesh, camera, light,
// textures (all mip levels), marble tables and the GLSL sources, shared by every renderer that
// draws it (llvmpipe, the double-precision reference and smash). It draws nothing itself.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <string>
#include <vector>

namespace smash::peer {

// The two fragment shaders of the scene; the vertex shader is common.
enum class Shading { phong, marble };
const char* shading_name(Shading s);

// One texture level: RGBA8 texels (each channel byte / 255), row y at t = (y + 0.5) / height
// (row 0 is t = 0).
struct TextureLevel {
    int width = 0, height = 0;
    std::vector<uint8_t> rgba8;
};

// Level 0 first; level k + 1 is the exact 2x2 box average of level k.
using MipChain = std::vector<TextureLevel>;

struct PeerScene {
    int width = 1920, height = 1080;

    // Interleaved float position(3), normal(3), uv(2) per vertex (50,702 vertices) and the
    // triangle list in docs/peer-scene.md's order (300,000 indices).
    static constexpr int floats_per_vertex = 8;
    std::vector<float> vertices;
    std::vector<uint32_t> indices;
    int vertex_count() const { return int(vertices.size() / floats_per_vertex); }
    int triangle_count() const { return int(indices.size() / 3); }

    // Column-major like GL: modelview = translate(0,0,-3), perspective = gluPerspective(45, w/h,
    // 0.1, 100), normal_matrix = identity. The double versions are the exact values the float
    // ones round; the reference renderer uses them.
    glm::mat4 modelview, perspective;
    glm::mat3 normal_matrix;
    glm::dmat4 modelview_d, perspective_d;
    glm::vec3 light_position{2, 2, 2}, light_color{10, 10, 10};  // view space

    // 256x256, 9 levels each.
    MipChain kd_tex, ks_tex;
    // 1D marble colour tables, 256 texels each (a single level, width 256, height 1).
    TextureLevel kd_tab, ks_tab;
    // u = dot(x, A x) + turbulence(x), x = marble_scale * model-space position.
    glm::dmat3 marble_a;
    double marble_scale = 4.0;
    int turbulence_octaves = 4;

    // Reference counts from docs/peer-scene.md at 1920x1080.
    static constexpr int64_t expected_covered_pixels = 355936;
    static constexpr int64_t expected_depth_passes = 533904;  // early depth test, this draw order
};

// Builds the scene at the given framebuffer size (the reference counts hold for 1920x1080 and the
// default tessellation). stacks and slices tessellate the sphere as docs/peer-scene.md's mesh does
// (vertex (i, j) for i = 0..stacks, j = 0..slices): 2 * slices * (stacks - 1) triangles, 100,000 by
// default; bench/scaling varies them. stacks >= 2, slices >= 3.
PeerScene make_peer_scene(int width = 1920, int height = 1080, int stacks = 201, int slices = 250);

// Perlin's 2002 permutation (256 entries; index with i & 255). A copy of smash's own table
// (ir/texture_reference.cpp), kept here on purpose: the peer scene links no smash library, so that
// the llvmpipe and Vulkan programs and their start-up children load nothing of smash.
extern const int perlin_permutation[256];

// GLSL 3.30 core sources: the common vertex shader and the two fragment shaders, word for word
// the programs of docs/peer-scene.md (the marble one with the noise function and permutation table).
std::string glsl_vertex_shader();
std::string glsl_fragment_shader(Shading s);

}  // namespace smash::peer
