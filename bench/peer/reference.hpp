// A per-pixel CPU renderer of the peer scene in double precision, independent of smash and of
// GL: the yardstick both llvmpipe's and smash's images are measured against. Not fast.
#pragma once

#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "image.hpp"
#include "peer_scene.hpp"

namespace smash::peer {

// What rasterising the scene found (independent of the shading).
struct ReferenceCounts {
    int64_t covered_pixels = 0;
    int64_t depth_passes = 0;  // fragments that passed GL_LESS when tested, in submission order
};

// GL conventions throughout: pixel centres at (x + 0.5, y + 0.5), exact coverage from edge
// functions of the vertices snapped to 8 sub-pixel bits (docs/precision.md's rasterisation rule, as
// GL implementations) evaluated in double with the top-left rule on ties, barycentrics of the
// exact projected vertices, perspective-correct
// interpolation, depth GL_LESS in submission order, no culling. The vertex and fragment shaders
// are evaluated in double; textures are filtered trilinearly from the scene's own texels with the
// exact level of detail from the analytic screen-space derivatives of uv at each pixel centre
// (GL spec's rho = max of the scaled derivative lengths, not per quad). The scene lies inside
// the view volume, so nothing is clipped (the constructor checks that).
class ReferenceRenderer {
public:
    // threads = 0: one per hardware thread. The scene must outlive the renderer.
    explicit ReferenceRenderer(const PeerScene& scene, int threads = 0);

    // Shades the visible fragment of every covered pixel; background is (0,0,0,0).
    Image render(Shading which) const;
    void render(Shading which, Image& out) const;

    const ReferenceCounts& counts() const { return counts_; }

    // The ideal image: n x n samples per pixel on a regular grid (offsets (i + 1/2) / n), each
    // with its own coverage (the same rule), depth test (GL_LESS in submission order) and shading
    // at the sample (the LOD from the analytic derivatives there); the pixel is the mean of its
    // samples (a box filter), alpha the covered fraction.
    Image render_ideal(Shading which, int n) const;

    // One vertex after the vertex shader, in double.
    struct Vertex {
        glm::dvec3 window;  // x, y in pixels, z in [0, 1]
        double inv_w;
        glm::dvec3 nv, hv, ec, xm;
        glm::dvec2 uv;
    };

private:
    void shade_vertices();
    void rasterise();
    void shade_rows(Shading which, Image& out, int first_row, int step) const;
    glm::dvec3 shade_at(Shading which, int triangle, double px, double py) const;

    const PeerScene& scene_;
    int threads_;
    std::vector<Vertex> vertices_;
    std::vector<int32_t> visible_;  // per pixel: the triangle that won the depth test, or -1
    ReferenceCounts counts_;
};

// RMSE over RGB against the ideal image (ReferenceRenderer::render_ideal): over the frame
// (every pixel, background included), the silhouette (pixels the ideal covers in part: 0 <
// alpha < 1) and the interior (alpha = 1).
struct IdealErrors {
    double frame = 0, silhouette = 0, interior = 0;
    int64_t silhouette_pixels = 0, interior_pixels = 0;
};
IdealErrors compare_to_ideal(const Image& test, const Image& ideal);

}  // namespace smash::peer
