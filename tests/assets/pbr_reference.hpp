// glTF's metallic-roughness BRDF (the glTF 2.0 specification, appendix B) in plain C++ double
// precision, as reference draws of an AssetScene's meshes: the vertex stage from the scene's
// matrices, the BRDF per pixel from the material's factors, the texture texels decoded here from
// the file's bytes (sRGB by IEC 61966-2-1 in double), and the lights' eye-space values. Never
// through smash's JIT or interpreter.
#pragma once

#include <vector>

#include "reference.hpp"
#include "scenes/asset.hpp"

namespace smash::reference {

// The reference draw of mesh `mesh` of `scene` (a PBR pass) for a width x height frame, after
// scene.prepare(view).
Draw pbr_draw(const examples::AssetScene& scene, size_t mesh, int width, int height);

// The same for a mesh drawn with the paper's Phong shaders (OBJ/MTL), through paper_shaders'
// phong_draw with the pass's 8-bit maps.
Draw asset_phong_draw(const examples::AssetScene& scene, size_t mesh, int width, int height);

// The same for --shader marble|wood: paper_shaders' solid_texture_draw with the lending
// scene's attributes and colour tables, on the mesh's positions in its model space.
Draw asset_solid_draw(const examples::AssetScene& scene, size_t mesh, int width, int height);

// The order the reference draws the meshes in, computed here in double: the opaque and MASK
// meshes in file order, then the BLEND ones back to front by the eye-space distance of their
// boxes' centres (after scene.prepare(view)).
std::vector<size_t> asset_draw_order(const examples::AssetScene& scene);

// Every mesh of the scene, each by its pass's shading, in asset_draw_order.
Frame asset_reference(const examples::AssetScene& scene, int width, int height);

}  // namespace smash::reference
