#include "reference.hpp"

#include "smash/ir/texture.hpp"

#include <algorithm>
#include <bit>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <thread>

namespace smash::reference {

// ---- Rasterisation --------------------------------------------------------------------------

WindowVertex to_window(const glm::dvec4& clip, int width, int height) {
    const double inv_w = 1.0 / clip.w;
    return {(clip.x * inv_w + 1) * 0.5 * width, (clip.y * inv_w + 1) * 0.5 * height, (clip.z * inv_w + 1) * 0.5, inv_w};
}

namespace {

constexpr int subpixel_bits = 8;
constexpr int64_t subpixel = 1 << subpixel_bits;

// Round half to even (the default rounding mode), as D3D and GL implementations snap.
int64_t snap(double v) { return int64_t(std::nearbyint(v * double(subpixel))); }

// One triangle, counter-clockwise (y up). Coverage uses the vertices snapped to the sub-pixel
// grid: edge k runs from vertex k + 1 to vertex k + 2, E_k(p) = (X_{k+2} - X_{k+1}) (p.y - Y_{k+1})
// - (Y_{k+2} - Y_{k+1}) (p.x - X_{k+1}), positive inside, summing to `area`. Interpolation uses the
// exact projection (x, y), as smash does: snapping moves a vertex by up to 1/512 pixel, which at
// a sliver moves the interpolated values far. A triangle that snapping turned over or flattened
// interpolates over its snapped vertices.
struct Triangle {
    uint32_t v[3];  // vertex indices, reordered to counter-clockwise
    int64_t X[3], Y[3];
    int64_t area = 0;
    bool back = false;  // clockwise as given (snapped)
    bool owns_tie[3];
    double x[3], y[3], exact_area;

    Triangle(const Draw& d, size_t t) {
        for (int k = 0; k < 3; ++k) {
            v[k] = d.indices[3 * t + k];
            X[k] = snap(d.vertices[v[k]].x), Y[k] = snap(d.vertices[v[k]].y);
        }
        area = (X[1] - X[0]) * (Y[2] - Y[0]) - (X[2] - X[0]) * (Y[1] - Y[0]);
        back = area < 0;
        if (area < 0) {
            std::swap(v[1], v[2]), std::swap(X[1], X[2]), std::swap(Y[1], Y[2]);
            area = -area;
        }
        for (int k = 0; k < 3; ++k) {
            // Top-left rule: a centre exactly on an edge belongs to this triangle only if the edge
            // is a left edge (going down) or a top edge (horizontal, going left).
            const int64_t dx = X[(k + 2) % 3] - X[(k + 1) % 3], dy = Y[(k + 2) % 3] - Y[(k + 1) % 3];
            owns_tie[k] = dy < 0 || (dy == 0 && dx < 0);
            x[k] = d.vertices[v[k]].x, y[k] = d.vertices[v[k]].y;
        }
        exact_area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
        if (!(exact_area > 0))
            for (int k = 0; k < 3; ++k) x[k] = double(X[k]) / subpixel, y[k] = double(Y[k]) / subpixel;
        exact_area = (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]);
    }
    int64_t edge(int k, int64_t px, int64_t py) const {
        const int j = (k + 1) % 3, l = (k + 2) % 3;
        return (X[l] - X[j]) * (py - Y[j]) - (Y[l] - Y[j]) * (px - X[j]);
    }
    // Whether pixel (x, y)'s centre is covered.
    bool cover(int px, int py) const { return covers(px * subpixel + subpixel / 2, py * subpixel + subpixel / 2); }
    // Whether the point (sx, sy) of the sub-pixel grid is covered.
    bool covers(int64_t sx, int64_t sy) const {
        for (int k = 0; k < 3; ++k) {
            const int64_t e = edge(k, sx, sy);
            if (!(e > 0 || (e == 0 && owns_tie[k]))) return false;
        }
        return true;
    }
    // Screen-space barycentrics at window point (px, py), and their derivatives per pixel.
    void barycentrics(double px, double py, double lambda[3]) const {
        for (int k = 0; k < 3; ++k) {
            const int j = (k + 1) % 3, l = (k + 2) % 3;
            lambda[k] = ((x[l] - x[j]) * (py - y[j]) - (y[l] - y[j]) * (px - x[j])) / exact_area;
        }
    }
    double dlambda_dx(int k) const { return (y[(k + 1) % 3] - y[(k + 2) % 3]) / exact_area; }
    double dlambda_dy(int k) const { return (x[(k + 2) % 3] - x[(k + 1) % 3]) / exact_area; }
};

// The first and last pixel whose centre (i + 1/2) lies in [lo, hi] (sub-pixel units).
int first_centre(int64_t lo) { return int(std::ceil(double(lo - subpixel / 2) / double(subpixel))); }
int last_centre(int64_t hi) { return int(std::floor(double(hi - subpixel / 2) / double(subpixel))); }

// The fragment of `tri` at pixel (x, y), shaded at window point (px, py) (its centre unless
// multisampling moved it to a centroid): perspective-correct varyings and derivatives in buf.
Fragment fragment_at(const Draw& d, const Triangle& tri, int x, int y, double px, double py, std::vector<double>& buf) {
    const int n = d.varyings;
    buf.assign(3 * size_t(n), 0.0);
    double* v = buf.data();
    double* dx = v + n;
    double* dy = dx + n;
    double lambda[3];
    tri.barycentrics(px, py, lambda);
    // Perspective-correct: v = N / D with N = sum lambda_k a_k / w_k and D = sum lambda_k / w_k;
    // lambda_k is affine in x and y, so dv/dx = (dN/dx - v dD/dx) / D exactly.
    double den = 0, den_dx = 0, den_dy = 0, z = 0;
    for (int k = 0; k < 3; ++k) {
        const WindowVertex& w = d.vertices[tri.v[k]];
        const double q = lambda[k] * w.inv_w, q_dx = tri.dlambda_dx(k) * w.inv_w, q_dy = tri.dlambda_dy(k) * w.inv_w;
        den += q, den_dx += q_dx, den_dy += q_dy;
        z += lambda[k] * w.z;
        const double* a = &d.attributes[size_t(tri.v[k]) * n];
        for (int i = 0; i < n; ++i) v[i] += q * a[i], dx[i] += q_dx * a[i], dy[i] += q_dy * a[i];
    }
    for (int i = 0; i < n; ++i) {
        v[i] /= den;
        dx[i] = (dx[i] - v[i] * den_dx) / den;
        dy[i] = (dy[i] - v[i] * den_dy) / den;
    }
    return Fragment{x, y, z, v, dx, dy, &d, &tri};
}
Fragment fragment_at(const Draw& d, const Triangle& tri, int x, int y, std::vector<double>& buf) {
    return fragment_at(d, tri, x, y, x + 0.5, y + 0.5, buf);
}

// The standard sample positions of Vulkan and D3D, given there in sixteenths of a pixel from its
// upper-left corner with y down; here from the lower-left corner with y up (the window's y), so
// that the picture is the one those APIs display.
struct Pattern {
    int n = 0;
    int64_t x[8], y[8];  // sub-pixel units from the pixel's lower-left corner
};
Pattern pattern(int samples) {
    static const int x4[4] = {6, 14, 2, 10}, y4[4] = {2, 6, 10, 14};
    static const int x8[8] = {9, 7, 13, 5, 3, 1, 11, 15}, y8[8] = {5, 11, 9, 3, 13, 7, 15, 1};
    if (samples != 4 && samples != 8) throw std::runtime_error("reference::render: samples must be 1, 4 or 8");
    Pattern p;
    p.n = samples;
    for (int k = 0; k < samples; ++k) {
        p.x[k] = (samples == 4 ? x4[k] : x8[k]) * subpixel / 16;
        p.y[k] = subpixel - (samples == 4 ? y4[k] : y8[k]) * subpixel / 16;
    }
    return p;
}

// Which samples of pixel (x, y) the triangle covers (bit k: sample k), and where its fragment
// there is shaded: the centroid of those samples (the centre when it covers them all).
uint32_t sample_coverage(const Triangle& tri, const Pattern& p, int x, int y, double& px, double& py) {
    uint32_t cov = 0;
    double sx = 0, sy = 0;
    for (int k = 0; k < p.n; ++k)
        if (tri.covers(x * subpixel + p.x[k], y * subpixel + p.y[k])) {
            cov |= 1u << k;
            sx += double(p.x[k]) / subpixel, sy += double(p.y[k]) / subpixel;
        }
    if (cov == (1u << p.n) - 1) {
        px = x + 0.5, py = y + 0.5;
    } else if (cov) {
        const int n = std::popcount(cov);
        px = x + sx / n, py = y + sy / n;
    }
    return cov;
}

// render() with `samples` 4 or 8 (multisampling): coverage and the depth test per sample, each
// (pixel, triangle) with a covered sample shaded once (at the centroid of its covered samples,
// as sample_coverage says), blended draws composited per sample, and the samples' colours
// averaged.
Frame render_samples(int width, int height, const std::vector<Draw>& draws, int threads, int samples) {
    const Pattern pat = pattern(samples);
    const int S = samples;
    Frame f;
    f.width = width, f.height = height;
    const size_t pixels = size_t(width) * height;
    f.color.assign(pixels, glm::dvec4(0));
    f.draw.assign(pixels, -1);
    f.triangle.assign(pixels, -1);
    std::vector<double> depth(pixels * S, 1.0);
    std::vector<int32_t> sdraw(pixels * S, -1), stri(pixels * S, -1);
    std::vector<glm::dvec4> scolor(pixels * S, glm::dvec4(0));
    f.tie.assign(pixels, 0);
    constexpr double depth_tie = 0x1p-22;  // a few float ULPs of depths near 1
    // Calls fragment(tri, t, x, y, cov, px, py, z) for each pixel (x, y) where triangle t of d
    // covers samples cov; z[k] is the exact depth at sample k.
    const auto rasterize = [&](const Draw& d, auto&& fragment) {
        for (const WindowVertex& w : d.vertices)
            if (!(w.inv_w > 0) || !std::isfinite(w.x) || !std::isfinite(w.y))
                throw std::runtime_error("reference::render: a vertex with w <= 0 (the reference does not clip)");
        for (size_t t = 0; t < d.indices.size() / 3; ++t) {
            const Triangle tri(d, t);
            if (tri.area == 0 || (d.cull_back && tri.back) || (d.cull_front && !tri.back)) continue;
            // Every pixel a sample of which can lie in the box (one past the centres' range).
            const int x0 = std::max(0, first_centre(std::min({tri.X[0], tri.X[1], tri.X[2]})) - 1);
            const int x1 = std::min(width - 1, last_centre(std::max({tri.X[0], tri.X[1], tri.X[2]})) + 1);
            const int y0 = std::max(0, first_centre(std::min({tri.Y[0], tri.Y[1], tri.Y[2]})) - 1);
            const int y1 = std::min(height - 1, last_centre(std::max({tri.Y[0], tri.Y[1], tri.Y[2]})) + 1);
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    double px = 0, py = 0;
                    const uint32_t cov = sample_coverage(tri, pat, x, y, px, py);
                    if (!cov) continue;
                    double z[8] = {};
                    for (int k = 0; k < S; ++k) {
                        double l[3];
                        tri.barycentrics(x + double(pat.x[k]) / subpixel, y + double(pat.y[k]) / subpixel, l);
                        z[k] = l[0] * d.vertices[tri.v[0]].z + l[1] * d.vertices[tri.v[1]].z +
                               l[2] * d.vertices[tri.v[2]].z;
                    }
                    fragment(tri, t, x, y, cov, px, py, z);
                }
        }
    };
    // A sample z passes: inside [0, 1] and GL_LESS against the sample's depth.
    const auto passes = [&](size_t i, int k, double z) { return z >= 0 && z <= 1 && z < depth[i * S + size_t(k)]; };
    size_t opaque = 0;
    std::vector<double> keep_buf;
    for (; opaque < draws.size() && !draws[opaque].shade_over; ++opaque)
        rasterize(draws[opaque], [&](const Triangle& tri, size_t t, int x, int y, uint32_t cov, double px, double py,
                                     const double* z) {
            const Draw& d = draws[opaque];
            if (d.keep && !d.keep(fragment_at(d, tri, x, y, px, py, keep_buf))) return;
            const size_t i = size_t(y) * width + x;
            for (int k = 0; k < S; ++k) {
                if (!(cov >> k & 1)) continue;
                // Another triangle within float rounding of this depth: float depths (smash's)
                // may decide either way.
                if (sdraw[i * S + k] >= 0 && std::abs(z[k] - depth[i * S + k]) < depth_tie) f.tie[i] = 1;
                if (passes(i, k, z[k])) {
                    depth[i * S + k] = z[k];
                    sdraw[i * S + k] = int32_t(opaque), stri[i * S + k] = int32_t(t);
                }
            }
        });
    for (size_t di = opaque; di < draws.size(); ++di)
        if (!draws[di].shade_over) throw std::runtime_error("reference::render: an opaque draw after a blended one");
    // Shading: once per pixel and visible triangle, rows interleaved over the threads.
    if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
    auto rows = [&](int first) {
        std::vector<double> buf;
        for (int y = first; y < height; y += threads)
            for (int x = 0; x < width; ++x) {
                const size_t i = size_t(y) * width + x;
                uint32_t done = 0;
                for (int k = 0; k < S; ++k) {
                    if (done >> k & 1 || sdraw[i * S + k] < 0) continue;
                    const Draw& d = draws[sdraw[i * S + k]];
                    const Triangle tri(d, size_t(stri[i * S + k]));
                    double px = 0, py = 0;
                    sample_coverage(tri, pat, x, y, px, py);
                    const glm::dvec4 c(d.shade(fragment_at(d, tri, x, y, px, py, buf)), 1.0);
                    for (int j = k; j < S; ++j)
                        if (sdraw[i * S + j] == sdraw[i * S + k] && stri[i * S + j] == stri[i * S + k])
                            scolor[i * S + j] = c, done |= 1u << j;
                    if (f.draw[i] < 0) f.draw[i] = sdraw[i * S + k], f.triangle[i] = stri[i * S + k];
                }
            }
    };
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) pool.emplace_back(rows, k);
    rows(0);
    for (std::thread& t : pool) t.join();
    std::vector<double> buf;
    for (size_t di = opaque; di < draws.size(); ++di) {
        const Draw& d = draws[di];
        rasterize(
            d, [&](const Triangle& tri, size_t t, int x, int y, uint32_t cov, double px, double py, const double* z) {
                const size_t i = size_t(y) * width + x;
                uint32_t pass = 0;
                for (int k = 0; k < S; ++k)
                    if (cov >> k & 1 && passes(i, k, z[k])) pass |= 1u << k;
                if (!pass) return;
                const glm::dvec4 s = d.shade_over(fragment_at(d, tri, x, y, px, py, buf));
                for (int k = 0; k < S; ++k)
                    if (pass >> k & 1) scolor[i * S + k] = s + scolor[i * S + k] * (1 - s.a);
                f.draw[i] = int32_t(di);
                f.triangle[i] = int32_t(t);
            });
    }
    // The box filter.
    for (size_t i = 0; i < pixels; ++i) {
        glm::dvec4 sum(0);
        for (int k = 0; k < S; ++k) sum += scolor[i * S + k];
        f.color[i] = sum / double(S);
    }
    return f;
}

}  // namespace

void Fragment::varyings_at(double px, double py, double* out) const {
    const Triangle& tri = *static_cast<const Triangle*>(triangle);
    double lambda[3], den = 0;
    tri.barycentrics(px, py, lambda);
    const int n = draw->varyings;
    std::fill(out, out + n, 0.0);
    for (int k = 0; k < 3; ++k) {
        const double q = lambda[k] * draw->vertices[tri.v[k]].inv_w;
        den += q;
        const double* a = &draw->attributes[size_t(tri.v[k]) * n];
        for (int i = 0; i < n; ++i) out[i] += q * a[i];
    }
    for (int i = 0; i < n; ++i) out[i] /= den;
}

Frame render(int width, int height, const std::vector<Draw>& draws, int threads, int samples) {
    if (samples != 1) return render_samples(width, height, draws, threads, samples);
    Frame f;
    f.width = width, f.height = height;
    const size_t pixels = size_t(width) * height;
    f.color.assign(pixels, glm::dvec4(0));
    f.draw.assign(pixels, -1);
    f.triangle.assign(pixels, -1);
    std::vector<double> depth(pixels, 1.0);
    // Calls fragment(t, x, y, z) for each pixel (x, y) of each triangle t of d, in order, whose
    // depth z passes GL_LESS against `depth` and lies in [0, 1].
    const auto rasterize = [&](const Draw& d, auto&& fragment) {
        for (const WindowVertex& w : d.vertices)
            if (!(w.inv_w > 0) || !std::isfinite(w.x) || !std::isfinite(w.y))
                throw std::runtime_error("reference::render: a vertex with w <= 0 (the reference does not clip)");
        for (size_t t = 0; t < d.indices.size() / 3; ++t) {
            const Triangle tri(d, t);
            // No fragments, as in smash.
            if (tri.area == 0 || (d.cull_back && tri.back) || (d.cull_front && !tri.back)) continue;
            const int x0 = std::max(0, first_centre(std::min({tri.X[0], tri.X[1], tri.X[2]})));
            const int x1 = std::min(width - 1, last_centre(std::max({tri.X[0], tri.X[1], tri.X[2]})));
            const int y0 = std::max(0, first_centre(std::min({tri.Y[0], tri.Y[1], tri.Y[2]})));
            const int y1 = std::min(height - 1, last_centre(std::max({tri.Y[0], tri.Y[1], tri.Y[2]})));
            for (int y = y0; y <= y1; ++y)
                for (int x = x0; x <= x1; ++x) {
                    if (!tri.cover(x, y)) continue;
                    double l[3];
                    tri.barycentrics(x + 0.5, y + 0.5, l);
                    const double z =
                        l[0] * d.vertices[tri.v[0]].z + l[1] * d.vertices[tri.v[1]].z + l[2] * d.vertices[tri.v[2]].z;
                    const size_t i = size_t(y) * width + x;
                    if (z < 0 || z > 1 || !(z < depth[i])) continue;
                    fragment(tri, t, x, y, z);
                }
        }
    };
    size_t opaque = 0;
    std::vector<double> keep_buf;
    for (; opaque < draws.size() && !draws[opaque].shade_over; ++opaque)
        rasterize(draws[opaque], [&](const Triangle& tri, size_t t, int x, int y, double z) {
            const Draw& d = draws[opaque];
            if (d.keep && !d.keep(fragment_at(d, tri, x, y, keep_buf))) return;
            const size_t i = size_t(y) * width + x;
            depth[i] = z;
            f.draw[i] = int32_t(opaque);
            f.triangle[i] = int32_t(t);
        });
    for (size_t di = opaque; di < draws.size(); ++di)
        if (!draws[di].shade_over) throw std::runtime_error("reference::render: an opaque draw after a blended one");
    // Shading: once per pixel, rows interleaved over the threads.
    if (threads <= 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
    auto rows = [&](int first) {
        std::vector<double> buf;
        for (int y = first; y < height; y += threads)
            for (int x = 0; x < width; ++x) {
                const size_t i = size_t(y) * width + x;
                if (f.draw[i] < 0) continue;
                const Draw& d = draws[f.draw[i]];
                const Triangle tri(d, size_t(f.triangle[i]));
                f.color[i] = glm::dvec4(d.shade(fragment_at(d, tri, x, y, buf)), 1.0);
            }
    };
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) pool.emplace_back(rows, k);
    rows(0);
    for (std::thread& t : pool) t.join();
    // Blended draws: every fragment in submission order, premultiplied over.
    std::vector<double> buf;
    for (size_t di = opaque; di < draws.size(); ++di) {
        const Draw& d = draws[di];
        rasterize(d, [&](const Triangle& tri, size_t t, int x, int y, double) {
            const size_t i = size_t(y) * width + x;
            const glm::dvec4 s = d.shade_over(fragment_at(d, tri, x, y, buf));
            f.color[i] = s + f.color[i] * (1 - s.a);
            f.draw[i] = int32_t(di);
            f.triangle[i] = int32_t(t);
        });
    }
    return f;
}

// ---- Textures --------------------------------------------------------------------------------

namespace {
double to_unorm8(double v) { return std::round(std::clamp(v, 0.0, 1.0) * 255.0) / 255.0; }
}  // namespace

Texture::Texture(const uint8_t* texels, int width, int height, int channels, TextureFormat format) : format_(format) {
    std::vector<double> level0(4 * size_t(width) * height, 0.0);
    for (size_t i = 0; i < size_t(width) * height; ++i)
        for (int c = 0; c < channels; ++c) level0[4 * i + c] = texels[i * channels + c] / 255.0;
    build(std::move(level0), width, height);
}

Texture::Texture(const float* texels, int width, int height, int channels, TextureFormat format) : format_(format) {
    std::vector<double> level0(4 * size_t(width) * height, 0.0);
    for (size_t i = 0; i < size_t(width) * height; ++i)
        for (int c = 0; c < channels; ++c) level0[4 * i + c] = texels[i * channels + c];
    if (format.unorm8)
        for (double& v : level0) v = to_unorm8(v);
    build(std::move(level0), width, height);
}

void Texture::build(std::vector<double> level0, int width, int height) {
    levels_.push_back({width, height, std::move(level0)});
    while (format_.mipmapped && (levels_.back().width > 1 || levels_.back().height > 1)) {
        const Level& a = levels_.back();
        Level b{std::max(1, a.width / 2), std::max(1, a.height / 2), {}};
        const int sx = a.width > 1 ? 2 : 1, sy = a.height > 1 ? 2 : 1;
        b.texels.assign(4 * size_t(b.width) * b.height, 0.0);
        for (int y = 0; y < b.height; ++y)
            for (int x = 0; x < b.width; ++x)
                for (int c = 0; c < 4; ++c) {
                    double sum = 0;
                    for (int j = 0; j < sy; ++j)
                        for (int i = 0; i < sx; ++i)
                            sum += a.texels[4 * ((size_t(sy * y + j)) * a.width + sx * x + i) + c];
                    // 8-bit levels: the exact average of the bytes, rounded half up as integer
                    // implementations do (a floating-point sum of k / 255 puts the ties either side).
                    const int n = sx * sy;
                    const int64_t bytes = std::lround(sum * 255);
                    b.texels[4 * (size_t(y) * b.width + x) + c] =
                        format_.unorm8 ? double((bytes + n / 2) / n) / 255 : sum / n;
                }
        levels_.push_back(std::move(b));
    }
}

glm::dvec4 Texture::texel(const Level& l, int x, int y) const {
    if (format_.wrap == Wrap::Repeat) {
        x = ((x % l.width) + l.width) % l.width;
        y = ((y % l.height) + l.height) % l.height;
    } else {
        x = std::clamp(x, 0, l.width - 1);
        y = std::clamp(y, 0, l.height - 1);
    }
    const double* t = &l.texels[4 * (size_t(y) * l.width + x)];
    return {t[0], t[1], t[2], t[3]};
}

double Texture::lambda(glm::dvec2 d_dx, glm::dvec2 d_dy) const {
    const glm::dvec2 size(levels_[0].width, levels_[0].height);
    return std::log2(std::max(glm::length(d_dx * size), glm::length(d_dy * size)));
}

glm::dvec4 Texture::bilinear(int level, glm::dvec2 st) const {
    const Level& l = levels_[level];
    // The repeat wrap of s is exact on its fraction; clamp needs the coordinate itself.
    if (format_.wrap == Wrap::Repeat) st -= glm::floor(st);
    const double u = st.x * l.width - 0.5, v = st.y * l.height - 0.5;
    const double fu = std::floor(u), fv = std::floor(v), a = u - fu, b = v - fv;
    const int i = int(fu), j = int(fv);
    return (1 - b) * ((1 - a) * texel(l, i, j) + a * texel(l, i + 1, j)) +
           b * ((1 - a) * texel(l, i, j + 1) + a * texel(l, i + 1, j + 1));
}

// GL spec 8.14: lambda <= 0 magnifies (GL_LINEAR on the base level, c = 0 for a linear
// magnification filter); otherwise the levels floor(lambda) and floor(lambda) + 1 blend by the
// fraction, and past the last level that level alone.
glm::dvec4 Texture::sample(glm::dvec2 st, double lambda) const {
    const int q = levels() - 1;
    if (!format_.mipmapped || !(lambda > 0)) return bilinear(0, st);
    if (lambda >= q) return bilinear(q, st);
    const int d = int(std::floor(lambda));
    const double f = lambda - d;
    return (1 - f) * bilinear(d, st) + f * bilinear(d + 1, st);
}

CubeTexture::CubeTexture(const float* texels, int size, int channels) {
    for (int face = 0; face < 6; ++face)
        faces_.emplace_back(texels + size_t(face) * size * size * channels, size, size, channels,
                            TextureFormat{Wrap::Clamp, false, false});
}

CubeTexture::CubeTexture(const uint8_t* texels, int size, int channels) {
    for (int face = 0; face < 6; ++face)
        faces_.emplace_back(texels + size_t(face) * size * size * channels, size, size, channels,
                            TextureFormat{Wrap::Clamp, false, false});
}

// GL spec table 8.19 (major axis direction -> face, sc, tc, ma).
glm::dvec4 CubeTexture::sample(glm::dvec3 r) const {
    const glm::dvec3 a = glm::abs(r);
    int face;
    double sc, tc, ma;
    if (a.x >= a.y && a.x >= a.z) {
        face = r.x >= 0 ? 0 : 1, ma = a.x, sc = r.x >= 0 ? -r.z : r.z, tc = -r.y;
    } else if (a.y >= a.z) {
        face = r.y >= 0 ? 2 : 3, ma = a.y, sc = r.x, tc = r.y >= 0 ? r.z : -r.z;
    } else {
        face = r.z >= 0 ? 4 : 5, ma = a.z, sc = r.z >= 0 ? r.x : -r.x, tc = -r.y;
    }
    return faces_[face].bilinear(0, {0.5 * (sc / ma + 1), 0.5 * (tc / ma + 1)});
}

// ---- Noise -----------------------------------------------------------------------------------

namespace {

// Ken Perlin's permutation (Improved Noise reference implementation, 2002).
constexpr int permutation[256] = {
    151, 160, 137, 91,  90,  15,  131, 13,  201, 95,  96,  53,  194, 233, 7,   225, 140, 36,  103, 30,  69,  142,
    8,   99,  37,  240, 21,  10,  23,  190, 6,   148, 247, 120, 234, 75,  0,   26,  197, 62,  94,  252, 219, 203,
    117, 35,  11,  32,  57,  177, 33,  88,  237, 149, 56,  87,  174, 20,  125, 136, 171, 168, 68,  175, 74,  165,
    71,  134, 139, 48,  27,  166, 77,  146, 158, 231, 83,  111, 229, 122, 60,  211, 133, 230, 220, 105, 92,  41,
    55,  46,  245, 40,  244, 102, 143, 54,  65,  25,  63,  161, 1,   216, 80,  73,  209, 76,  132, 187, 208, 89,
    18,  169, 200, 196, 135, 130, 116, 188, 159, 86,  164, 100, 109, 198, 173, 186, 3,   64,  52,  217, 226, 250,
    124, 123, 5,   202, 38,  147, 118, 126, 255, 82,  85,  212, 207, 206, 59,  227, 47,  16,  58,  17,  182, 189,
    28,  42,  223, 183, 170, 213, 119, 248, 152, 2,   44,  154, 163, 70,  221, 153, 101, 155, 167, 43,  172, 9,
    129, 22,  39,  253, 19,  98,  108, 110, 79,  113, 224, 232, 178, 185, 112, 104, 218, 246, 97,  228, 251, 34,
    242, 193, 238, 210, 144, 12,  191, 179, 162, 241, 81,  51,  145, 235, 249, 14,  239, 107, 49,  192, 214, 31,
    181, 199, 106, 157, 184, 84,  204, 176, 115, 121, 50,  45,  127, 4,   150, 254, 138, 236, 205, 93,  222, 114,
    67,  29,  24,  72,  243, 141, 128, 195, 78,  66,  215, 61,  156, 180};

// Perlin indexes a doubled table with sums below 512: the same as wrapping every index to 256.
int perm(int i) { return permutation[i & 255]; }
double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }

// Lattice cell and fraction of each coordinate after wrapping it to the period 256, so that the
// fraction stays exact for large coordinates.
template <int N>
void lattice(const double* p, int* cell, double* frac, double* fades) {
    for (int a = 0; a < N; ++a) {
        const double c = p[a] - 256 * std::floor(p[a] / 256);
        const double f = std::floor(c);
        cell[a] = int(f) & 255;
        frac[a] = c - f;
        fades[a] = fade(frac[a]);
    }
}

// Blends 2^N corner values along axis 0, then 1, ... by the fades (corner bit a = axis a).
template <int N>
double blend(double* corner, const double* fades) {
    for (int a = 0, n = 1 << N; a < N; ++a, n /= 2)
        for (int k = 0; k < n / 2; ++k) corner[k] = corner[2 * k] + fades[a] * (corner[2 * k + 1] - corner[2 * k]);
    return corner[0];
}

}  // namespace

double noise(glm::dvec3 p) {
    int cell[3];
    double f[3], u[3], corner[8];
    lattice<3>(&p.x, cell, f, u);
    for (int k = 0; k < 8; ++k) {
        const int b[3] = {k & 1, (k >> 1) & 1, (k >> 2) & 1};
        const int h = perm(perm(perm(cell[0] + b[0]) + cell[1] + b[1]) + cell[2] + b[2]) & 15;
        const double x = f[0] - b[0], y = f[1] - b[1], z = f[2] - b[2];
        // Perlin's 12 edge gradients (and 4 repeats) from the low 4 bits of the hash.
        const double s = h < 8 ? x : y, t = h < 4 ? y : (h == 12 || h == 14) ? x : z;
        corner[k] = ((h & 1) ? -s : s) + ((h & 2) ? -t : t);
    }
    return blend<3>(corner, u);
}

double noise(glm::dvec4 p) {
    int cell[4];
    double f[4], u[4], corner[16];
    lattice<4>(&p.x, cell, f, u);
    for (int k = 0; k < 16; ++k) {
        const int b[4] = {k & 1, (k >> 1) & 1, (k >> 2) & 1, (k >> 3) & 1};
        const int h = perm(perm(perm(perm(cell[0] + b[0]) + cell[1] + b[1]) + cell[2] + b[2]) + cell[3] + b[3]) & 31;
        const double x = f[0] - b[0], y = f[1] - b[1], z = f[2] - b[2], w = f[3] - b[3];
        // 32 gradients: three of the four axes (the hash's top bits drop one), signs from bits 0-2.
        const double r = h < 24 ? x : y, s = h < 16 ? y : z, t = h < 8 ? z : w;
        corner[k] = ((h & 1) ? -r : r) + ((h & 2) ? -s : s) + ((h & 4) ? -t : t);
    }
    return blend<4>(corner, u) / 1.5;
}

double turbulence(const std::vector<double>& weights, glm::dvec4 p) {
    double sum = 0;
    for (size_t i = 0; i < weights.size(); ++i) sum += weights[i] * std::abs(noise(std::ldexp(1.0, int(i)) * p));
    return sum;
}

double turbulence_derivative(const std::vector<double>& weights, glm::dvec4 p, glm::dvec4 dp) {
    const double h = 1e-3;
    double sum = 0;
    for (size_t i = 0; i < weights.size(); ++i) {
        const double f = std::ldexp(1.0, int(i));
        const double slope = (noise(f * (p + h * dp)) - noise(f * (p - h * dp))) / (2 * h);
        sum += weights[i] * (noise(f * p) < 0 ? -slope : slope);
    }
    return sum;
}

double band_weight(double x) {
    if (!(x > 0.5)) return 1;
    if (x >= 1) return 0;
    const double s = 2 * x - 1;
    return 1 - s * s * (3 - 2 * s);
}

double turbulence(const std::vector<double>& weights, glm::dvec4 p, double footprint) {
    double sum = 0;
    for (size_t i = 0; i < weights.size(); ++i) {
        const double f = std::ldexp(1.0, int(i)), w = i == 0 ? 1.0 : band_weight(f * footprint);
        sum += weights[i] *
               (w == 0 ? ir::noise_abs_mean[4] : w * std::abs(noise(f * p)) + (1 - w) * ir::noise_abs_mean[4]);
    }
    return sum;
}

double turbulence_derivative(const std::vector<double>& weights, glm::dvec4 p, glm::dvec4 dp, double footprint) {
    const double h = 1e-3;
    double sum = 0;
    for (size_t i = 0; i < weights.size(); ++i) {
        const double f = std::ldexp(1.0, int(i)), w = i == 0 ? 1.0 : band_weight(f * footprint);
        if (w == 0) continue;
        const double slope = (noise(f * (p + h * dp)) - noise(f * (p - h * dp))) / (2 * h);
        sum += w * weights[i] * (noise(f * p) < 0 ? -slope : slope);
    }
    return sum;
}

double turbulence(const std::vector<double>& weights, glm::dvec3 p) {
    double sum = 0;
    for (size_t i = 0; i < weights.size(); ++i) sum += weights[i] * std::abs(noise(std::ldexp(1.0, int(i)) * p));
    return sum;
}

// ---- Comparison ------------------------------------------------------------------------------

Comparison compare(const Frame& ref, const std::vector<float>& rgba, int draw) {
    if (rgba.size() != 4 * ref.color.size()) throw std::runtime_error("reference::compare: frame sizes differ");
    Comparison c;
    double sum_sq = 0;
    int64_t both = 0;
    for (size_t i = 0; i < ref.color.size(); ++i) {
        if (draw >= 0 && ref.draw[i] != draw) continue;
        if (!ref.tie.empty() && ref.tie[i]) {
            ++c.depth_ties;
            continue;
        }
        const float* p = &rgba[4 * i];
        for (int k = 0; k < 4; ++k) c.non_finite += !std::isfinite(p[k]);
        const bool in_ref = ref.draw[i] >= 0, in_smash = p[3] != 0;
        c.covered += in_ref;
        if (in_ref != in_smash) ++c.coverage_mismatch;
        if (!in_ref || !in_smash) continue;
        ++both;
        for (int k = 0; k < 3; ++k) {
            c.peak = std::max(c.peak, ref.color[i][k]);
            const double e = std::abs(double(p[k]) - ref.color[i][k]);
            sum_sq += e * e;
            if (!(e <= c.max_abs)) {  // NaN counts as the worst
                c.max_abs = std::isnan(e) ? std::numeric_limits<double>::infinity() : e;
                c.worst_x = int(i % ref.width), c.worst_y = int(i / ref.width);
            }
        }
    }
    const double mse = both ? sum_sq / (3.0 * both) : 0.0;
    c.psnr = mse > 0 ? 10 * std::log10(c.peak * c.peak / mse) : std::numeric_limits<double>::infinity();
    return c;
}

}  // namespace smash::reference
