#include "reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

namespace smash::peer {

namespace {

using glm::dvec2;
using glm::dvec3;
using glm::dvec4;

// Runs body(first_row, step) on `threads` threads, thread k taking rows k, k + threads, ...
// Interleaved rows balance the load (the sphere sits in the middle of the frame) while every
// thread still visits the triangles in submission order, so depth ties resolve as in GL.
template <class Body>
void parallel_rows(int threads, Body body) {
    std::vector<std::thread> pool;
    for (int k = 1; k < threads; ++k) pool.emplace_back(body, k, threads);
    body(0, threads);
    for (std::thread& t : pool) t.join();
}

// Edge function of a->b at p, > 0 when p is to the left (y up). The endpoints are put in a
// canonical order and the result negated when they were swapped, so the two triangles sharing an
// edge get exactly opposite values and a pixel centre on it goes to exactly one of them.
double edge(dvec2 a, dvec2 b, double px, double py) {
    const bool swap = b.y < a.y || (b.y == a.y && b.x < a.x);
    if (swap) std::swap(a, b);
    const double e = (b.x - a.x) * (py - a.y) - (b.y - a.y) * (px - a.x);
    return swap ? -e : e;
}

// docs/precision.md's rasterisation rule: coverage (and so which triangle a pixel shows) from the
// vertices snapped to 8 sub-pixel bits, as GL implementations do; smash and llvmpipe both follow
// it. Without it, a pixel centre within 1/512 pixel of a silhouette goes to another sliver
// triangle, whose texture LOD is far off: a few dozen such pixels made most of the phong frame's
// squared error. Interpolation uses the exact projected vertices.
double snap(double v) { return std::nearbyint(v * 256) / 256; }

struct Triangle {
    dvec2 s[3];  // snapped: coverage
    dvec2 p[3];  // exact: interpolation
    double z[3];
    double area;  // twice the signed exact area; > 0 counter-clockwise (y up)
    double snapped_area;
    bool owns_tie[3];  // top-left rule for edge k (opposite vertex k)

    // Screen-space barycentrics at the pixel centre, and whether the centre is covered.
    bool cover(double px, double py, double l[3]) const {
        bool inside = true;
        for (int k = 0; k < 3; ++k) {
            const double e = edge(s[(k + 1) % 3], s[(k + 2) % 3], px, py);
            const double sign = snapped_area > 0 ? e : -e;
            inside = inside && (sign > 0 || (sign == 0 && owns_tie[k]));
            l[k] = edge(p[(k + 1) % 3], p[(k + 2) % 3], px, py) / area;
        }
        return inside;
    }
};

Triangle setup(const ReferenceRenderer::Vertex* v[3]) {
    Triangle t;
    for (int k = 0; k < 3; ++k) {
        t.p[k] = dvec2(v[k]->window), t.z[k] = v[k]->window.z;
        t.s[k] = dvec2(snap(t.p[k].x), snap(t.p[k].y));
    }
    auto twice_area = [](const dvec2* q) {
        return (q[1].x - q[0].x) * (q[2].y - q[0].y) - (q[2].x - q[0].x) * (q[1].y - q[0].y);
    };
    t.area = twice_area(t.p);
    t.snapped_area = twice_area(t.s);
    for (int k = 0; k < 3; ++k) {
        // Walking the edge counter-clockwise, a left edge goes down and a top edge goes left.
        const dvec2 d = (t.s[(k + 2) % 3] - t.s[(k + 1) % 3]) * (t.snapped_area > 0 ? 1.0 : -1.0);
        t.owns_tie[k] = d.y < 0 || (d.y == 0 && d.x < 0);
    }
    return t;
}

dvec3 texel(const TextureLevel& l, int x, int y) {
    x = ((x % l.width) + l.width) % l.width;  // GL_REPEAT
    y = ((y % l.height) + l.height) % l.height;
    const uint8_t* t = &l.rgba8[(size_t(y) * l.width + x) * 4];
    return dvec3(t[0], t[1], t[2]) / 255.0;
}

// GL_LINEAR on one level (a 1D texture is a level of height 1 sampled at t = 0.5).
dvec3 bilinear(const TextureLevel& l, double s, double t) {
    const double u = s * l.width - 0.5, v = t * l.height - 0.5;
    const double fu = std::floor(u), fv = std::floor(v), a = u - fu, b = v - fv;
    const int i = int(fu), j = int(fv);
    return (1 - b) * ((1 - a) * texel(l, i, j) + a * texel(l, i + 1, j)) +
           b * ((1 - a) * texel(l, i, j + 1) + a * texel(l, i + 1, j + 1));
}

// GL_LINEAR_MIPMAP_LINEAR minification, GL_LINEAR magnification (c = 0), GL spec 8.14.
dvec3 trilinear(const MipChain& chain, dvec2 uv, double lambda) {
    const int q = int(chain.size()) - 1;
    if (lambda <= 0) return bilinear(chain[0], uv.x, uv.y);
    if (lambda >= q) return bilinear(chain[q], uv.x, uv.y);
    const int d1 = int(std::floor(lambda));
    const double f = lambda - d1;
    return (1 - f) * bilinear(chain[d1], uv.x, uv.y) + f * bilinear(chain[d1 + 1], uv.x, uv.y);
}

// Ken Perlin's improved noise (2002 reference implementation), in double.
double fade(double t) { return t * t * t * (t * (t * 6 - 15) + 10); }
double lerp(double t, double a, double b) { return a + t * (b - a); }
double grad(int hash, double x, double y, double z) {
    const int h = hash & 15;
    const double u = h < 8 ? x : y, v = h < 4 ? y : (h == 12 || h == 14 ? x : z);
    return ((h & 1) == 0 ? u : -u) + ((h & 2) == 0 ? v : -v);
}
int perm(int i) { return perlin_permutation[i & 255]; }
double noise(dvec3 p) {
    const dvec3 f = glm::floor(p);
    const int X = int(f.x) & 255, Y = int(f.y) & 255, Z = int(f.z) & 255;
    const double x = p.x - f.x, y = p.y - f.y, z = p.z - f.z;
    const double u = fade(x), v = fade(y), w = fade(z);
    const int A = perm(X) + Y, AA = perm(A) + Z, AB = perm(A + 1) + Z;
    const int B = perm(X + 1) + Y, BA = perm(B) + Z, BB = perm(B + 1) + Z;
    return lerp(w,
                lerp(v, lerp(u, grad(perm(AA), x, y, z), grad(perm(BA), x - 1, y, z)),
                     lerp(u, grad(perm(AB), x, y - 1, z), grad(perm(BB), x - 1, y - 1, z))),
                lerp(v, lerp(u, grad(perm(AA + 1), x, y, z - 1), grad(perm(BA + 1), x - 1, y, z - 1)),
                     lerp(u, grad(perm(AB + 1), x, y - 1, z - 1), grad(perm(BB + 1), x - 1, y - 1, z - 1))));
}

}  // namespace

ReferenceRenderer::ReferenceRenderer(const PeerScene& scene, int threads)
    : scene_(scene), threads_(threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()))) {
    shade_vertices();
    rasterise();
}

void ReferenceRenderer::shade_vertices() {
    const PeerScene& s = scene_;
    const glm::dmat3 normal_matrix(s.normal_matrix);
    const dvec3 light_position(s.light_position), light_color(s.light_color);
    vertices_.resize(s.vertex_count());
    for (int i = 0; i < s.vertex_count(); ++i) {
        const float* a = &s.vertices[size_t(i) * PeerScene::floats_per_vertex];
        const dvec3 pm(a[0], a[1], a[2]), nm(a[3], a[4], a[5]);
        const dvec4 pv4 = s.modelview_d * dvec4(pm, 1.0);
        const dvec3 pv(pv4);
        const dvec4 clip = s.perspective_d * pv4;
        if (!(clip.w > 0) || std::abs(clip.x) > clip.w || std::abs(clip.y) > clip.w || std::abs(clip.z) > clip.w)
            throw std::runtime_error("reference renderer: a vertex is outside the view volume (no clipping here)");
        Vertex& v = vertices_[i];
        v.inv_w = 1.0 / clip.w;
        const dvec3 ndc = dvec3(clip) * v.inv_w;
        v.window = dvec3((ndc.x + 1) * 0.5 * s.width, (ndc.y + 1) * 0.5 * s.height, (ndc.z + 1) * 0.5);
        v.nv = glm::normalize(normal_matrix * nm);
        dvec3 lvv = light_position - pv;
        const double rsq = 1.0 / glm::dot(lvv, lvv);
        lvv *= std::sqrt(rsq);
        v.ec = light_color * rsq * std::max(0.0, glm::dot(v.nv, lvv));
        const dvec3 vv = -glm::normalize(pv);
        v.hv = glm::normalize(lvv + vv);
        v.uv = dvec2(a[6], a[7]);
        v.xm = pm;
    }
}

void ReferenceRenderer::rasterise() {
    const int w = scene_.width, h = scene_.height, tris = scene_.triangle_count();
    visible_.assign(size_t(w) * h, -1);
    std::vector<double> depth(size_t(w) * h, 1.0);
    std::vector<int64_t> passes(threads_, 0);
    parallel_rows(threads_, [&](int first_row, int step) {
        int64_t n = 0;
        for (int t = 0; t < tris; ++t) {
            const Vertex* v[3];
            for (int k = 0; k < 3; ++k) v[k] = &vertices_[scene_.indices[size_t(t) * 3 + k]];
            const Triangle tri = setup(v);
            if (tri.snapped_area == 0 || tri.area == 0) continue;  // no fragments from a zero-area triangle
            const double xmin = std::min({tri.s[0].x, tri.s[1].x, tri.s[2].x});
            const double xmax = std::max({tri.s[0].x, tri.s[1].x, tri.s[2].x});
            const double ymin = std::min({tri.s[0].y, tri.s[1].y, tri.s[2].y});
            const double ymax = std::max({tri.s[0].y, tri.s[1].y, tri.s[2].y});
            const int x0 = std::max(0, int(std::ceil(xmin - 0.5))), x1 = std::min(w - 1, int(std::floor(xmax - 0.5)));
            int y0 = std::max(0, int(std::ceil(ymin - 0.5)));
            const int y1 = std::min(h - 1, int(std::floor(ymax - 0.5)));
            y0 += ((first_row - y0) % step + step) % step;  // first row of this thread's set
            for (int y = y0; y <= y1; y += step)
                for (int x = x0; x <= x1; ++x) {
                    double l[3];
                    if (!tri.cover(x + 0.5, y + 0.5, l)) continue;
                    const double z = l[0] * tri.z[0] + l[1] * tri.z[1] + l[2] * tri.z[2];
                    const size_t i = size_t(y) * w + x;
                    if (z < depth[i]) {
                        depth[i] = z;
                        visible_[i] = t;
                        ++n;
                    }
                }
        }
        passes[first_row] = n;
    });
    counts_ = {};
    for (int64_t n : passes) counts_.depth_passes += n;
    for (int32_t t : visible_) counts_.covered_pixels += t >= 0;
}

Image ReferenceRenderer::render(Shading which) const {
    Image out;
    render(which, out);
    return out;
}

void ReferenceRenderer::render(Shading which, Image& out) const {
    out.resize(scene_.width, scene_.height);
    parallel_rows(threads_, [&](int first_row, int step) { shade_rows(which, out, first_row, step); });
}

void ReferenceRenderer::shade_rows(Shading which, Image& out, int first_row, int step) const {
    const PeerScene& s = scene_;
    for (int y = first_row; y < s.height; y += step)
        for (int x = 0; x < s.width; ++x) {
            float* px = out.pixel(x, y);
            const int32_t t = visible_[size_t(y) * s.width + x];
            if (t < 0) {
                std::fill(px, px + 4, 0.0f);
                continue;
            }
            const dvec3 fc = shade_at(which, t, x + 0.5, y + 0.5);
            px[0] = float(fc.r), px[1] = float(fc.g), px[2] = float(fc.b), px[3] = 1.0f;
        }
}

Image ReferenceRenderer::render_ideal(Shading which, int n) const {
    const PeerScene& s = scene_;
    const int w = s.width, h = s.height, tris = s.triangle_count();
    // Each triangle's rows of pixels (snapped box), to find a row's triangles quickly.
    std::vector<int> row0(tris), row1(tris);
    for (int t = 0; t < tris; ++t) {
        double lo = 1e30, hi = -1e30;
        for (int k = 0; k < 3; ++k) {
            const double y = snap(vertices_[s.indices[size_t(t) * 3 + k]].window.y);
            lo = std::min(lo, y), hi = std::max(hi, y);
        }
        row0[t] = int(std::floor(lo)), row1[t] = int(std::floor(hi));
    }
    Image out;
    out.resize(w, h);
    const size_t per_row = size_t(w) * n * n;
    parallel_rows(threads_, [&](int first_row, int step) {
        std::vector<double> depth(per_row);
        std::vector<int32_t> visible(per_row);
        for (int y = first_row; y < h; y += step) {
            std::fill(depth.begin(), depth.end(), 1.0);
            std::fill(visible.begin(), visible.end(), -1);
            // Sample (i, j) of pixel x: index (x * n + j) * n + i.
            for (int t = 0; t < tris; ++t) {
                if (row1[t] < y || row0[t] > y) continue;
                const Vertex* v[3];
                for (int k = 0; k < 3; ++k) v[k] = &vertices_[s.indices[size_t(t) * 3 + k]];
                const Triangle tri = setup(v);
                if (tri.snapped_area == 0 || tri.area == 0) continue;
                const double xmin = std::min({tri.s[0].x, tri.s[1].x, tri.s[2].x});
                const double xmax = std::max({tri.s[0].x, tri.s[1].x, tri.s[2].x});
                const int x0 = std::max(0, int(std::floor(xmin))), x1 = std::min(w - 1, int(std::floor(xmax)));
                for (int x = x0; x <= x1; ++x)
                    for (int j = 0; j < n; ++j)
                        for (int i = 0; i < n; ++i) {
                            double l[3];
                            if (!tri.cover(x + (i + 0.5) / n, y + (j + 0.5) / n, l)) continue;
                            const double z = l[0] * tri.z[0] + l[1] * tri.z[1] + l[2] * tri.z[2];
                            const size_t k = (size_t(x) * n + j) * n + i;
                            if (z < depth[k]) depth[k] = z, visible[k] = t;
                        }
            }
            for (int x = 0; x < w; ++x) {
                dvec3 sum(0);
                int covered = 0;
                for (int j = 0; j < n; ++j)
                    for (int i = 0; i < n; ++i) {
                        const int32_t t = visible[(size_t(x) * n + j) * n + i];
                        if (t < 0) continue;
                        sum += shade_at(which, t, x + (i + 0.5) / n, y + (j + 0.5) / n);
                        ++covered;
                    }
                float* px = out.pixel(x, y);
                const double nn = double(n) * n;
                px[0] = float(sum.r / nn), px[1] = float(sum.g / nn), px[2] = float(sum.b / nn),
                px[3] = float(covered / nn);
            }
        }
    });
    return out;
}

IdealErrors compare_to_ideal(const Image& test, const Image& ideal) {
    if (test.width != ideal.width || test.height != ideal.height)
        throw std::invalid_argument("compare_to_ideal: images of different sizes");
    double all = 0, edge = 0, inner = 0;
    IdealErrors e;
    const size_t pixels = size_t(ideal.width) * ideal.height;
    for (size_t p = 0; p < pixels; ++p) {
        double sq = 0;
        for (int c = 0; c < 3; ++c) {
            const double d = double(test.rgba[4 * p + c]) - double(ideal.rgba[4 * p + c]);
            sq += d * d;
        }
        all += sq;
        const float a = ideal.rgba[4 * p + 3];
        if (a > 0 && a < 1) edge += sq, ++e.silhouette_pixels;
        if (a == 1) inner += sq, ++e.interior_pixels;
    }
    e.frame = std::sqrt(all / (3.0 * double(pixels)));
    e.silhouette = e.silhouette_pixels ? std::sqrt(edge / (3.0 * double(e.silhouette_pixels))) : 0;
    e.interior = e.interior_pixels ? std::sqrt(inner / (3.0 * double(e.interior_pixels))) : 0;
    return e;
}

dvec3 ReferenceRenderer::shade_at(Shading which, int t, double px, double py) const {
    const PeerScene& s = scene_;
    const Vertex* v[3];
    for (int k = 0; k < 3; ++k) v[k] = &vertices_[s.indices[size_t(t) * 3 + k]];
    const Triangle tri = setup(v);
    double l[3];
    tri.cover(px, py, l);

    // Perspective-correct weights b_k = (l_k / w_k) / sum_j (l_j / w_j), and the exact
    // screen-space derivatives of uv = N / D with N = sum l_k uv_k / w_k, D = sum l_k / w_k
    // (l_k is affine in x and y: dE_k/dx = a.y - b.y, dE_k/dy = b.x - a.x).
    double d = 0, d_dx = 0, d_dy = 0;
    dvec2 n(0), n_dx(0), n_dy(0);
    double q[3];
    for (int k = 0; k < 3; ++k) {
        const dvec2 a = tri.p[(k + 1) % 3], b = tri.p[(k + 2) % 3];
        const double l_dx = (a.y - b.y) / tri.area, l_dy = (b.x - a.x) / tri.area;
        q[k] = l[k] * v[k]->inv_w;
        d += q[k];
        d_dx += l_dx * v[k]->inv_w;
        d_dy += l_dy * v[k]->inv_w;
        n += q[k] * v[k]->uv;
        n_dx += l_dx * v[k]->inv_w * v[k]->uv;
        n_dy += l_dy * v[k]->inv_w * v[k]->uv;
    }
    auto lerp3 = [&](auto member) {
        return (q[0] * (v[0]->*member) + q[1] * (v[1]->*member) + q[2] * (v[2]->*member)) / d;
    };
    const dvec3 nv = lerp3(&Vertex::nv), hv = lerp3(&Vertex::hv), ec = lerp3(&Vertex::ec);
    const double c = std::max(glm::dot(glm::normalize(hv), glm::normalize(nv)), 0.0);

    dvec3 kd, ks;
    if (which == Shading::phong) {
        const dvec2 uv = n / d;
        const dvec2 uv_dx = (n_dx - uv * d_dx) / d, uv_dy = (n_dy - uv * d_dy) / d;
        const dvec2 size(s.kd_tex[0].width, s.kd_tex[0].height);
        const double rho = std::max(glm::length(uv_dx * size), glm::length(uv_dy * size));
        const double lambda = std::log2(rho);
        kd = trilinear(s.kd_tex, uv, lambda);
        ks = trilinear(s.ks_tex, uv, lambda);
    } else {
        const dvec3 xs = s.marble_scale * lerp3(&Vertex::xm);
        double turbulence = 0, amplitude = 1, frequency = 1;
        for (int i = 0; i < s.turbulence_octaves; ++i, amplitude *= 0.5, frequency *= 2)
            turbulence += amplitude * std::abs(noise(frequency * xs));
        const double u = glm::dot(xs, s.marble_a * xs) + turbulence;
        kd = bilinear(s.kd_tab, u, 0.5);
        ks = bilinear(s.ks_tab, u, 0.5);
    }
    return (kd + ks * std::pow(c, 40.0)) * ec;
}

}  // namespace smash::peer
