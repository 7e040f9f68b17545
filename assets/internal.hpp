// What the glTF and OBJ readers share: errors that name the file, image decoding with its size
// checked first, area-weighted normals and the world-space bake of a mesh.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>
#include <smash/error.hpp>

#include "smash/assets/asset.hpp"

namespace smash::assets::detail {

// smash::Error "FILE: WHAT".
[[noreturn]] void fail(const std::string& file, const std::string& what);

// Decodes a PNG or JPEG held in `bytes` to RGBA8. The header's width and height are read and
// checked against `max_pixels` before any pixel is decoded; anything else (another format, a
// truncated or corrupt stream) is an error naming `file` and `element`.
void decode_image(const std::string& file, const std::string& element, const uint8_t* bytes, size_t size,
                  size_t max_pixels, Texture& out);

// Area-weighted vertex normals of a triangle list (the sum of the un-normalised face normals
// round each vertex, normalised); a vertex no triangle with area touches gets +z.
std::vector<float> area_weighted_normals(const std::vector<float>& positions, const std::vector<uint32_t>& indices);

// Per-vertex tangents (4 floats each, see Mesh::tangents) from the gradients of `uvs` (2 per
// vertex: the normal map's texture coordinate set) over the
// triangles round each vertex (Lengyel 2001), made orthogonal to the normal; where the uvs give
// no gradient, any unit vector orthogonal to the normal.
std::vector<float> uv_tangents(const Mesh& mesh, const std::vector<float>& uvs);

// Moves positions, normals and tangents to world space by `world` (normals by its inverse
// transpose, tangents by it, renormalised) and, where `world` mirrors (negative determinant), reverses each triangle's
// winding so that front faces stay counter-clockwise (and flips the tangents' handedness).
void to_world(Mesh& mesh, const glm::dmat4& world);

// "1.5" for doubles in messages.
std::string number(double v);

}  // namespace smash::assets::detail
