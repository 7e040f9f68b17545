// Textures as kernels and the interpreter see them: sampler state, the descriptor a shader's
// constant registers point to, and the double-precision reference sampler and noise.
#pragma once

#include <cstdint>

#include "smash/ir/program.hpp"

namespace smash::ir {

enum class Wrap : uint8_t { Repeat, Clamp, Mirror };
enum class Filter : uint8_t { Nearest, Linear };           // within a level (magnification too)
enum class MipFilter : uint8_t { None, Nearest, Linear };  // between levels; Linear = trilinear
// How texels are stored: RGBA fp32 (16 bytes a texel), or RGBA 8-bit unorm packed in one 32-bit
// word (R in the low byte; a value v reads as v / 255), which a kernel fetches with one gather
// for all four channels.
enum class TexelFormat : uint8_t { Float32, Unorm8 };

inline constexpr int max_levels = 16;

// The texels of every level in the binding's format (channels beyond the texture's are 0), level
// after level; within a level x fastest, then y, then z (the cube face, +X -X +Y -Y +Z -Z). Level
// k + 1 is max(1, size >> 1) per axis (cube faces stay 6). Immutable while a kernel may read it.
// Unorm8 storage has one readable word after its last texel: kernels read the two texels of a
// bilinear row with one 64-bit load, which at the last texel reaches one word past it.
struct TextureData {
    const void* texels = nullptr;
    int32_t levels = 1;
    int32_t width[max_levels] = {}, height[max_levels] = {}, depth[max_levels] = {};
    int32_t offset[max_levels] = {};  // first texel of each level
};

// Double-precision reference of Op::Sample and Op::Lod (the oracle for the kernels).
void reference_sample(const TextureBinding& b, const TextureData& t, const double* coord, double lod, double* out);
double reference_lod(const TextureBinding& b, const TextureData& t, const double* dx, const double* dy);
// Ken Perlin's improved noise (2002 reference), in double, 3D; the point is wrapped to [0, 256).
double reference_noise(double x, double y, double z);
// A 4D extension of it (smash's own, documented in texture_reference.cpp): hashing through a
// fourth permutation level, 32 gradients, scaled into [-1, 1].
double reference_noise4(double x, double y, double z, double w);
inline constexpr double noise_4d_scale = 1.0 / 1.5;
// The gradient of noise at a 1- to 4-component point p (n components; as Op::Noise, 1-3 are the
// 3D noise with missing components 0, 4 the 4D extension): grad[i] = d noise / d p[i].
void reference_noise_gradient(const double* p, int n, double* grad);
// The mean of |noise| over uniformly distributed points, by the point's component count
// (1-3: the 3D noise with the missing components 0; 4: the 4D extension), measured over 4e7
// random points of one period in double (standard error < 3e-5): what a band-limited turbulence
// octave fades to (Op::Octave's m), as the average a pixel much wider than the octave sees.
inline constexpr double noise_abs_mean[5] = {0, 0.1425, 0.2074, 0.2204, 0.1571};
// Op::Octave's band-limiting weight of an octave whose footprint (frequency times the pixel's
// footprint in noise units) is x: 1 up to 1/2 (and for NaN), 0 from 1, 1 - s^2 (3 - 2s) with
// s = 2x - 1 in between.
double octave_weight(double x);
// Perlin's permutation, doubled (p[i + 256] = p[i]).
extern const int perlin_permutation[512];

}  // namespace smash::ir
