// The paper's shaders (sections 5, 6 and 7, as examples/shaders.hpp writes them) in double, as
// reference draws: the vertex stage from a mesh and the shader's attribute values, the fragment
// stage per pixel from the textures' own texels. Never through smash's JIT or interpreter.
#pragma once

#include <memory>
#include <vector>

#include "reference.hpp"
#include "shaders.hpp"
#include "shaders/glass.hpp"

namespace smash::reference {

// The vertex arrays a scene binds: `count` vertices of `stride` floats, each input's offset.
struct Vertices {
    const float* data = nullptr;
    size_t count = 0;
    int stride = 8;
    int position = 0, normal = 3, uv = 6, tangent = -1, bitangent = -1;
};

using TexturePtr = std::shared_ptr<const Texture>;
using CubePtr = std::shared_ptr<const CubeTexture>;

// PhongMaterial's maps: RGB8 texels, repeat, trilinear, every level stored in 8 bits.
TexturePtr phong_map(const std::vector<uint8_t>& rgb8, int size);
// MarbleParameters' colour tables: 1D, RGB8 texels loaded as floats, repeat, trilinear.
TexturePtr solid_table(const std::vector<uint8_t>& rgb8, int size);

// Sections 5.1 and 5.2: modified Blinn-Phong, kd and ks from maps at the pixel's exact level of
// detail, inputs ui, nm, pm.
Draw phong_draw(const examples::PhongAttributes& a, double exponent, TexturePtr kd, TexturePtr ks, const Vertices& v,
                const std::vector<uint32_t>& indices, int width, int height);

// Sections 7.1 and 7.2: u = x^T A x + turbulence(x), x = (pm, 1) (so the turbulence is smash's
// 4D noise of the homogeneous point), the colour tables at the exact level of detail of u, then
// Blinn-Phong; inputs nm, pm. band_limit: the turbulence faded as smash fades it (the default).
Draw solid_texture_draw(const examples::PhongAttributes& a, const examples::MarbleParameters& p, TexturePtr cd,
                        TexturePtr cs, const Vertices& v, const std::vector<uint32_t>& indices, int width, int height,
                        bool band_limit = true);

// One material of section 6: the material map t_m (trilinear, repeat), the factors p_m and q_m
// (cube maps, level 0) and alpha_m.
struct BrdfMaterial {
    TexturePtr map;
    CubePtr p, q;
    double alpha;
};
// Sections 6.1 and 6.2: the BRDF in the surface frame of the transformed tangents, summed over
// the materials; inputs ui, t1, t2, pm.
Draw brdf_draw(const examples::PhongAttributes& a, std::vector<BrdfMaterial> materials, const Vertices& v,
               const std::vector<uint32_t>& indices, int width, int height);

// The glass shell (examples/shaders/glass.hpp, not the paper's): a blended draw of its back
// faces (back_faces) or its front faces, premultiplied over; inputs nm, pm.
Draw glass_draw(const examples::PhongAttributes& a, const examples::GlassMaterial& m, const Vertices& v,
                const std::vector<uint32_t>& indices, int width, int height, bool back_faces);

}  // namespace smash::reference
