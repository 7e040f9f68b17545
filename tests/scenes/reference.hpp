// A per-pixel CPU reference renderer in plain C++ double precision, and the GL-style texture,
// noise and comparison helpers the scene tests build their references from. Independent of
// smash's JIT, interpreter and pipeline: it reads only numbers (vertices, texels, matrices).
#pragma once

#include <cstdint>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

namespace smash::reference {

// ---- Rasterisation --------------------------------------------------------------------------

// A vertex after the vertex stage: window x, y in pixels (origin at the bottom-left corner, y
// up, as GL and smash), depth z in [0, 1], and 1/w.
struct WindowVertex {
    double x, y, z, inv_w;
};

// GL's viewport transform of a clip-space position for a width x height viewport at the origin
// and depth range [0, 1].
WindowVertex to_window(const glm::dvec4& clip, int width, int height);

struct Draw;

// What a draw's shader sees at one pixel centre: the perspective-correct varyings and their
// exact screen-space derivatives (per pixel, along x and y).
struct Fragment {
    int x, y;
    double z;
    const double* v;
    const double* dx;
    const double* dy;
    // The varyings of the same triangle at window point (px, py), its planes extended past its
    // edges as a GPU's helper lanes see them (for emulating 2x2 quad differences).
    void varyings_at(double px, double py, double* out) const;

    const Draw* draw;
    const void* triangle;  // the rasteriser's set-up triangle, valid during the shade call
};

// One draw: a triangle list over window-space vertices with `varyings` doubles per vertex,
// shaded by `shade` (its colour; alpha is 1 wherever a fragment lands).
struct Draw {
    std::vector<WindowVertex> vertices;
    int varyings = 0;
    std::vector<double> attributes;  // vertex after vertex
    std::vector<uint32_t> indices;
    std::function<glm::dvec3(const Fragment&)> shade;
    bool cull_back = false;   // drop triangles clockwise in the window (GL_BACK, CCW front faces)
    bool cull_front = false;  // drop triangles counter-clockwise in the window (GL_FRONT)
    // Set: a blended draw instead. Every fragment in front of the opaque draws' depth (GL_LESS;
    // it writes no depth) is shaded, in submission order, and composited "over" the pixel with
    // premultiplied alpha (GL's blend_func(ONE, ONE_MINUS_SRC_ALPHA)): its RGBA, with RGB already
    // multiplied by alpha. Blended draws come after every opaque one.
    std::function<glm::dvec4(const Fragment&)> shade_over;
    // Set (opaque draws): the alpha test. A fragment it refuses is discarded before the depth
    // test and leaves the pixel's colour and depth as they were.
    std::function<bool(const Fragment&)> keep;
};

// The reference frame: RGBA per pixel (row 0 at the bottom, cleared to 0), and which draw and
// triangle each pixel shows (-1: none; a blended draw: the last one composited there).
struct Frame {
    int width = 0, height = 0;
    std::vector<glm::dvec4> color;
    std::vector<int32_t> draw, triangle;
    // Multisampled: pixels where a sample's depth test met another triangle within a few float
    // ULPs (2^-22) of its depth, where a float depth buffer may decide either way (front and back
    // faces at a silhouette); compare() leaves them out and counts them. Empty with 1 sample.
    std::vector<uint8_t> tie;
};

// Rasterises the draws in order with smash's (and GL implementations') conventions: coverage from
// window x, y snapped to 1/256 pixel (round half to even), exact integer edge functions, pixel
// centres at (x + 1/2, y + 1/2), the top-left rule on ties (y up: a left edge goes down, a top
// edge goes left, walking counter-clockwise), back faces culled where the draw asks (Draw::cull_back); interpolation
// (perspective-correct) and depth from the exact, unsnapped projection; depth GL_LESS against a cleared 1 in submission
// order, fragments outside depth [0, 1] dropped (near/far clipping). Then shades each pixel's visible fragment once,
// and composites the blended draws' fragments over it. Every vertex must have w > 0: the reference does not clip in x,
// y or w. `threads` shade rows in parallel (0: all cores).
//
// samples 4 or 8: multisampling with the standard sample positions of Vulkan and D3D (their
// y-down positions taken with y up, as smash does): coverage by the same rule at each sample,
// depth (exact, at the sample) tested per sample, one shading per pixel and visible triangle at
// the centroid of the samples the triangle covers there (the pixel centre where it covers them
// all); blended fragments composited per sample; the colour the mean of the samples'
// (alpha: the covered fraction). draw and triangle then name the first sample's visible one.
Frame render(int width, int height, const std::vector<Draw>& draws, int threads = 0, int samples = 1);

// ---- Textures --------------------------------------------------------------------------------

enum class Wrap { Repeat, Clamp };

struct TextureFormat {
    Wrap wrap = Wrap::Repeat;
    bool mipmapped = true;  // GL_LINEAR_MIPMAP_LINEAR, else GL_LINEAR on level 0
    bool unorm8 = false;    // every level stored in 8 bits (GL_RGBA8 after glGenerateMipmap)
};

// A 1D (height 1) or 2D texture of 1 to 4 channels as GL samples it. Level k + 1 is the 2x2 box
// average of level k (a size-1 axis stays 1; odd sizes drop their last texel); for an unorm8
// texture, the exact average of the bytes rounded half up.
class Texture {
public:
    Texture(const uint8_t* texels, int width, int height, int channels, TextureFormat format);  // value / 255
    Texture(const float* texels, int width, int height, int channels, TextureFormat format);

    int levels() const { return int(levels_.size()); }
    // GL's level of detail: log2 of rho, the larger length of the derivative vectors scaled by
    // the level-0 size (1D: pass t derivatives of 0).
    double lambda(glm::dvec2 d_dx, glm::dvec2 d_dy) const;
    // GL_LINEAR on one level; the GL spec's trilinear (or, unmipmapped, level-0) lookup at lambda.
    glm::dvec4 bilinear(int level, glm::dvec2 st) const;
    glm::dvec4 sample(glm::dvec2 st, double lambda) const;
    glm::dvec4 sample1d(double s, double lambda) const { return sample({s, 0.5}, lambda); }

private:
    struct Level {
        int width, height;
        std::vector<double> texels;  // 4 per texel
    };
    void build(std::vector<double> level0, int width, int height);
    glm::dvec4 texel(const Level& l, int x, int y) const;

    TextureFormat format_;
    std::vector<Level> levels_;
};

// A cube map of six size x size faces (+X -X +Y -Y +Z -Z, each x fastest), read bilinearly at
// level 0 and clamped to each face's edge (no seamless filtering). The face and its (s, t) follow
// the GL spec's major-axis table.
class CubeTexture {
public:
    CubeTexture(const float* texels, int size, int channels);
    CubeTexture(const uint8_t* texels, int size, int channels);
    glm::dvec4 sample(glm::dvec3 direction) const;

private:
    std::vector<Texture> faces_;
};

// ---- Noise -----------------------------------------------------------------------------------

// Ken Perlin's improved noise (2002), period 256 per axis.
double noise(glm::dvec3 p);
// smash's documented 4D extension: a fourth hashing level, 32 gradients from three of the four
// coordinates, quadrilinear fade interpolation, scaled by 1/1.5.
double noise(glm::dvec4 p);
// sum_i weight[i] * |noise(2^i p)|.
double turbulence(const std::vector<double>& weights, glm::dvec4 p);
double turbulence(const std::vector<double>& weights, glm::dvec3 p);
// Its derivative along dp: each octave's noise (smooth) by a central difference over h = 1e-3
// of dp, times the sign of that octave's noise at p. A difference of the whole sum would
// straddle the kinks of |noise| at ~0.1% of pixels and average the two slopes there.
double turbulence_derivative(const std::vector<double>& weights, glm::dvec4 p, glm::dvec4 dp);
// Band limited (docs/precision.md, "Band-limited noise"), for a pixel whose footprint in noise
// units is `footprint` (sqrt(|dp/dx| |dp/dy|), as smash takes it): octave i >= 1 has the weight
// w(2^i footprint), 1 up to 1/2, 0 from 1, 1 - s^2 (3 - 2s) with s = 2x - 1 between, and
// contributes weight[i] (w |noise| + (1 - w) mean|noise|); its derivative w times the plain one.
double band_weight(double x);
double turbulence(const std::vector<double>& weights, glm::dvec4 p, double footprint);
double turbulence_derivative(const std::vector<double>& weights, glm::dvec4 p, glm::dvec4 dp, double footprint);

// ---- Comparison ------------------------------------------------------------------------------

struct Comparison {
    double psnr = 0;     // dB over RGB of pixels covered in both, peak = the reference's maximum
    double max_abs = 0;  // largest |smash - reference| over those channels
    double peak = 0;
    int64_t covered = 0;             // pixels covered in the reference
    int64_t coverage_mismatch = 0;   // covered by one and not the other (alpha)
    int64_t non_finite = 0;          // non-finite values in smash's frame
    int64_t depth_ties = 0;          // pixels left out: Frame::tie
    int worst_x = -1, worst_y = -1;  // where max_abs is
};

// smash's frame: RGBA floats, row 0 at the bottom (Context::read_color). With draw >= 0, only
// the pixels that draw shows in the reference.
Comparison compare(const Frame& reference, const std::vector<float>& rgba, int draw = -1);

}  // namespace smash::reference
