// The vertex units: batches of vertices transposed to SoA, run through each unit's kernel, the
// interpolated words transposed to AoS for the rasterizer, the positions classified against the
// view volume and taken to window coordinates once per vertex.
#include <algorithm>
#include <bit>
#include <cstring>

#include "context_impl.hpp"
#include "raster/copies.hpp"

namespace smash::pipeline::detail {

namespace {

uint32_t pack_u16(float a, float b) {
    auto u16 = [](float f) { return uint32_t(f >= 0 ? (f < 65535.0f ? __builtin_lrintf(f) : 65535) : 0); };
    return u16(a) | u16(b) << 16;
}

// outcode() and to_window() of vertices [0, n), 4 at a time in SSE vectors (the same operations
// in the same order, so the same bits as the scalar functions clipping uses).
void classify(const WindowTransform& t, const float* X, const float* Y, const float* Z, const float* W, size_t n,
              uint8_t* code, Window* win) {
    typedef float f32x4 __attribute__((vector_size(16)));
    typedef int32_t i32x4 __attribute__((vector_size(16)));
    size_t i = 0;
#if defined(__SSE2__)
    const auto load = [](const float* p) {
        f32x4 v;
        std::memcpy(&v, p, sizeof v);
        return v;
    };
    const auto bit = [](i32x4 m, int b) { return m & b; };
    for (; i + 4 <= n; i += 4) {
        const f32x4 x = load(X + i), y = load(Y + i), z = load(Z + i), w = load(W + i);
        const i32x4 finite = (x - x == 0) & (y - y == 0) & (z - z == 0) & (w - w == 0);
        const f32x4 ax = x < 0 ? -x : x, ay = y < 0 ? -y : y;
        i32x4 c = bit(x < -w, oc_left) | bit(x > w, oc_right) | bit(y < -w, oc_bottom) | bit(y > w, oc_top) |
                  bit(z < -w, oc_near) | bit(z > w, oc_far) |
                  bit((w < min_w) | (ax > t.gx * w) | (ay > t.gy * w), oc_guard);
        c = finite ? c : i32x4{} + int(oc_nonfinite);
        const f32x4 oow = 1.0f / w;
        f32x4 xw = x * oow * t.hw + t.cx, yw = y * oow * t.hh + t.cy;
        xw = xw < -guard_pixels ? f32x4{} - guard_pixels : xw > guard_pixels ? f32x4{} + guard_pixels : xw;
        yw = yw < -guard_pixels ? f32x4{} - guard_pixels : yw > guard_pixels ? f32x4{} + guard_pixels : yw;
        const i32x4 fx = __builtin_ia32_cvtps2dq(xw * float(subpixel)),
                    fy = __builtin_ia32_cvtps2dq(yw * float(subpixel));
        const f32x4 zw = z * oow * t.zs + t.zc;
        for (int k = 0; k < 4; ++k) {
            code[i + k] = uint8_t(c[k]);
            if (!(c[k] & (oc_clip | oc_nonfinite))) win[i + k] = {fx[k], fy[k], xw[k], yw[k], zw[k], oow[k]};
        }
    }
#endif
    for (; i < n; ++i) {
        code[i] = outcode(t, X[i], Y[i], Z[i], W[i]);
        if (!(code[i] & (oc_clip | oc_nonfinite))) win[i] = to_window(t, X[i], Y[i], Z[i], W[i]);
    }
}

}  // namespace

double shade_vertices(ContextImpl& c, const Link& l, const std::vector<Source>& src, size_t n,
                      const WindowTransform& wt) {
    VertexStore& vs = c.verts;
    const size_t na = l.interp.size();
    vs.prepare(n, int(na));
    const int nv = c.options.vertex_units;
    const std::vector<ir::Slot>& inputs = l.shaders[0].program().inputs;
    int widest = l.vertex_in_words;
    for (const ShaderKernel& k : l.vertex_kernels) widest = std::max(widest, k.output_words());
    const int P = l.vertex_out_words - 4;  // the position: the last output
    RowsToPackets* const to_packets = raster_copy().rows_to_packets;
    PacketsToRows* const to_rows = raster_copy().packets_to_rows;

    return c.pool.run((n + vertex_batch - 1) / vertex_batch, [&](size_t b, int thread) {
        ThreadScratch& s = c.scratch[thread];
        const size_t i0 = b * vertex_batch, m = std::min(vertex_batch, n - i0);
        constexpr size_t R = vertex_row;
        if (s.vin.size() < size_t(l.vertex_in_words) * R) s.vin.resize(size_t(l.vertex_in_words) * R);
        if (nv > 1 && s.vmid.size() < 2 * size_t(widest) * R) s.vmid.resize(2 * size_t(widest) * R);
        if (s.vout.size() < size_t(P) * R) s.vout.resize(size_t(P) * R);
        // Transpose this batch's packets (AoS arrays or immediate-mode packets) to SoA words.
        for (size_t a = 0; a < src.size(); ++a) {
            const Source& in = src[a];
            float* dst = s.vin.data() + size_t(inputs[a].word) * R;
            const float* p = in.base + i0 * in.stride;
            if (in.pack) {
                for (size_t i = 0; i < m; ++i, p += in.stride) dst[i] = std::bit_cast<float>(pack_u16(p[0], p[1]));
                continue;
            }
            // 8 vertices at a time by transposes (the vertex phase 8% faster on the peer scene's
            // interleaved arrays than component by component, alternated in one process).
            to_rows(p, in.stride, in.size, m, dst, R);
        }
        // The units in sequence: unit d's outputs are unit d+1's inputs; the last writes the
        // position to the store and its other words to the thread's scratch, from where the
        // interpolated ones go to the store as AoS. (Written to the store SoA, then copied, the
        // words took a frame of the 100 000-triangle sphere ~5 MB of writes to memory.)
        std::vector<const float*>& in_ptr = s.vin_ptr;
        std::vector<float*>& out_ptr = s.vout_ptr;
        const float* cur = s.vin.data();
        for (int d = 0; d < nv; ++d) {
            const ShaderKernel& k = l.vertex_kernels[d];
            in_ptr.resize(k.input_words());
            for (int w = 0; w < k.input_words(); ++w) in_ptr[w] = cur + size_t(w) * R;
            out_ptr.resize(k.output_words());
            float* next = s.vmid.data() + (d % 2) * size_t(widest) * R;
            for (int w = 0; w < k.output_words(); ++w)
                out_ptr[w] = d + 1 < nv ? next + size_t(w) * R
                             : w >= P   ? vs.position(w - P) + i0
                                        : s.vout.data() + size_t(w) * R;
            const float* constants = c.unit_copies[d][thread]->constants().data();
            s.stats.lanes_loop_limited += k.run(in_ptr.data(), out_ptr.data(), m, constants);
            cur = next;
        }
        std::vector<const float*>& rows = s.vsrc;
        rows.resize(na);
        for (size_t j = 0; j < na; ++j) {
            const int w = l.interp_src[j];
            rows[j] = w >= P ? vs.position(w - P) + i0 : s.vout.data() + size_t(w) * R;
        }
        to_packets(rows.data(), int(na), m, vs.attrs.data() + i0 * na);
        classify(wt, vs.position(0) + i0, vs.position(1) + i0, vs.position(2) + i0, vs.position(3) + i0, m,
                 vs.code.data() + i0, vs.win.data() + i0);
    });
}

}  // namespace smash::pipeline::detail
