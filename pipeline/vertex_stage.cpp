// The vertex units: batches of vertices transposed to SoA, run through each unit's kernel, then
// classified against the view volume and taken to window coordinates once per vertex.
#include <algorithm>
#include <bit>

#include "context_impl.hpp"

namespace smash::pipeline::detail {

namespace {

constexpr size_t vertex_batch = 1024;

uint32_t pack_u16(float a, float b) {
    auto u16 = [](float f) { return uint32_t(f >= 0 ? (f < 65535.0f ? __builtin_lrintf(f) : 65535) : 0); };
    return u16(a) | u16(b) << 16;
}

}  // namespace

void shade_vertices(ContextImpl& c, const Link& l, const std::vector<Source>& src, size_t n,
                    const WindowTransform& wt) {
    VertexStore& vs = c.verts;
    const size_t na = l.interp.size();
    vs.prepare(n, l.vertex_out_words, int(na));
    const int nv = c.options.vertex_units;
    const std::vector<ir::Slot>& inputs = l.shaders[0].program().inputs;
    int widest = l.vertex_in_words;
    for (const ShaderKernel& k : l.vertex_kernels) widest = std::max(widest, k.output_words());
    const int P = l.vertex_out_words - 4;  // the position: the last output

    c.pool.run((n + vertex_batch - 1) / vertex_batch, [&](size_t b, int thread) {
        ThreadScratch& s = c.scratch[thread];
        const size_t i0 = b * vertex_batch, m = std::min(vertex_batch, n - i0);
        const size_t B = vertex_batch;
        if (s.vin.size() < size_t(l.vertex_in_words) * B) s.vin.resize(size_t(l.vertex_in_words) * B);
        if (nv > 1 && s.vmid.size() < 2 * size_t(widest) * B) s.vmid.resize(2 * size_t(widest) * B);
        // Transpose this batch's packets (AoS arrays or immediate-mode packets) to SoA words.
        for (size_t a = 0; a < src.size(); ++a) {
            const Source& in = src[a];
            float* dst = s.vin.data() + size_t(inputs[a].word) * B;
            const float* p = in.base + i0 * in.stride;
            if (in.pack) {
                for (size_t i = 0; i < m; ++i, p += in.stride) dst[i] = std::bit_cast<float>(pack_u16(p[0], p[1]));
                continue;
            }
            // Component by component: vertex by vertex, consecutive stores would lie B floats (a
            // multiple of 4 KB) apart and alias in the store buffer.
            for (int k = 0; k < in.size; ++k, dst += B) {
                const float* q = p + k;
                for (size_t i = 0; i < m; ++i, q += in.stride) dst[i] = *q;
            }
        }
        // The units in sequence: unit d's outputs are unit d+1's inputs; the last writes the store.
        std::vector<const float*>& in_ptr = s.vin_ptr;
        std::vector<float*>& out_ptr = s.vout_ptr;
        const float* cur = s.vin.data();
        for (int d = 0; d < nv; ++d) {
            const ShaderKernel& k = l.vertex_kernels[d];
            in_ptr.resize(k.input_words());
            for (int w = 0; w < k.input_words(); ++w) in_ptr[w] = cur + size_t(w) * B;
            out_ptr.resize(k.output_words());
            float* next = s.vmid.data() + (d % 2) * size_t(widest) * B;
            for (int w = 0; w < k.output_words(); ++w)
                out_ptr[w] = d + 1 == nv ? vs.word(w) + i0 : next + size_t(w) * B;
            k.run(in_ptr.data(), out_ptr.data(), m, c.unit_copies[d][thread]->constants().data());
            cur = next;
        }
        // The interpolated words to AoS, vertex by vertex: the stores run in order (word by word,
        // each pass would write a strided cache line per vertex and evict the last pass's).
        std::vector<const float*>& srcw = s.vsrc;
        srcw.resize(na);
        for (size_t j = 0; j < na; ++j) srcw[j] = vs.word(l.interp_src[j]) + i0;
        float* dst = vs.attrs.data() + i0 * na;
        for (size_t i = 0; i < m; ++i, dst += na)
            for (size_t j = 0; j < na; ++j) dst[j] = srcw[j][i];
        const float *X = vs.word(P) + i0, *Y = vs.word(P + 1) + i0, *Z = vs.word(P + 2) + i0, *W = vs.word(P + 3) + i0;
        for (size_t i = 0; i < m; ++i) {
            const uint8_t code = outcode(wt, X[i], Y[i], Z[i], W[i]);
            vs.code[i0 + i] = code;
            if (!(code & (oc_clip | oc_nonfinite))) vs.win[i0 + i] = to_window(wt, X[i], Y[i], Z[i], W[i]);
        }
    });
}

}  // namespace smash::pipeline::detail
