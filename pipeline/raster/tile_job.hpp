// One tile's rasterization: TileJob (what the context and the link decided for the tile, and
// the stage of covered lanes its triangles fill and flush shades) and SetupGroup (the set-up of 8
// triangles). Its chapters: setup.hpp, hidden.hpp, stamps.hpp, blocks.hpp, samples.hpp,
// overdraw.hpp, front_first.hpp, interpolate.hpp, shade.hpp; rasterize.hpp builds it.
#pragma once

#include <bit>
#include <cstdint>
#include <cstring>

#include "compositor_stage.hpp"
#include "context_impl.hpp"
#include "simd.hpp"

SMASH_ISA_BEGIN
namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE {
namespace {

// Edge values within a block in int32: a block's offsets from its first lane stay below this
// (checked per triangle), and an edge value at the block's first lane is clamped to +-this, which
// keeps the sign of every lane (|offset| < the clamp) and cannot overflow (2 x the clamp = 2^31).
constexpr int64_t narrow_edge = int64_t(1) << 30;

enum class Packing : uint8_t { Blocks, Quads, Lanes };

// The set-up of up to 8 triangles (see TileJob::setup), lane t for triangle t.
struct SetupGroup {
    alignas(32) int32_t px0[8], px1[8], py0[8], py1[8];  // its pixels in the tile and the viewport
    alignas(32) int32_t bx0[8], by0[8];                  // its first block
    alignas(32) int32_t X[3][8], Y[3][8];                // snapped vertices (fixed point)
    alignas(32) int32_t A[3][8], B[3][8], bias[3][8];    // edge functions
    alignas(32) int32_t narrow[8];                       // -1: block offsets fit in int32
    alignas(32) double pa[3][8], pb[3][8], pc[3][8];     // barycentric planes
    alignas(32) float dlx[3][8], dly[3][8];              // their slopes in float
    alignas(32) float q[3][8], dfx[3][8], dfy[3][8];     // TriangleWeights
    alignas(32) float z[3][8];                           // window depth
    alignas(32) float zlo[8];                            // at most its depth at any pixel it covers
    alignas(32) int32_t stamp[8];                        // its stamps' width (stamps.hpp), 0: by blocks
    alignas(32) int32_t sy0[8], sev[3][8];               // its first stamp row, edge values there
    int32_t order[8];                                    // its submission number in the tile
    const float* attr[3][8];
    // Column t of a [3][8] array (triangle t's values), read where they are used: copied out
    // whole per triangle they took a load and a store each.
    template <class Word>
    struct Column {
        const Word (*a)[8];
        int t;
        SMASH_INLINE Word operator[](int i) const { return a[i][t]; }
    };
    SMASH_INLINE TriangleWeights weights(int t) const {
        TriangleWeights w;
        for (int i = 0; i < 3; ++i)
            w.attr[i] = attr[i][t], w.q[i] = q[i][t], w.dfx[i] = dfx[i][t], w.dfy[i] = dfy[i][t];
        return w;
    }
};

struct TileJob {
    ContextImpl& c;
    const Link& l;
    ThreadScratch& s;
    const float* constants;
    int x0, y0, x1, y1;      // the tile inside the viewport and the scissor rectangle, inclusive
    int tx0, ty0, tx1, ty1;  // the whole tile (writes stay inside it)
    bool early;              // depth test before shading
    bool test;               // depth test on
    Packing packing;
    bool overdraw;                 // a staged lane that a later one covers is dropped
    bool hide;                     // a triangle behind the depth buffer over its box is skipped
    bool by_rows;                  // narrow triangles may take stamps(): lanes packed, early test in vectors
    float* const* interp_dst;      // batch array of each interpolated word (Link::interp order)
    float* const* deriv_dst;       // batch array of each derivative word (Link::derivatives order)
    TileTarget target;             // where the tile's depth and colour are read and written
    Compositor compositor;         // the stage after shading (compositor_stage.hpp)
    const SamplePattern& pattern;  // samples per pixel and their positions
    // Front faces first (rasterize.hpp): ThreadScratch::writer while a tile's front faces are
    // rasterized before its back faces (nullptr in submission order; its words valid once a flush
    // inside the tile kept them), and whether these are the back faces.
    int32_t* writer = nullptr;
    bool writers_kept = false;
    bool back_pass = false;
    // Depth floors (depth_floor.hpp, ContextImpl::floors): the depth buffer's greatest
    // value over region row ry's columns rx0..rx1 as most[ry][rx0][rx1] (region_depths()).
    float most[8][8][8] = {};

    float* depth(int x, int y) const { return target.depth + size_t(y - ty0) * target.depth_stride + size_t(x - tx0); }
    float* color(int x, int y) const {
        return target.color + size_t(y - ty0) * target.color_stride + 4 * size_t(x - tx0);
    }

    void setup(const Chunk& ch, const uint32_t* ids, int n, SetupGroup& g);
    void depth_bound(SetupGroup& g, int h) const;
    bool hidden(int px0, int px1, int py0, int py1, float zlo) const;
    void region_depths();
    bool below_floor(uint32_t floor) const;
    void stamp_setup(SetupGroup& g, const i32x8* X, const i32x8* Y, const i32x8* A, const i32x8* B) const;
    template <int W>
    void stamps(const SetupGroup& g, int t);
    // Staging, shared by blocks and stamps: room for `count` more lanes and the triangle's
    // segment; 8 lanes' barycentrics, depth and position packed at stage lane n.
    SMASH_INLINE void make_room(const SetupGroup& g, int t, int count, bool& staged) {
        if (__builtin_expect(s.nlanes + count > stage_lanes, 0)) {
            if (writer) keep_writers();
            flush();
            staged = false;
        }
        if (!staged) {
            s.segments[size_t(s.nsegments++)] = {g.weights(t), s.nlanes, back_pass ? -1 : g.order[t]};
            staged = true;
        }
    }
    SMASH_INLINE void stage8(int n, uint32_t t8, f32x8 m0, f32x8 m1, f32x8 m2, f32x8 z, u32x8 pos) {
        const i32x8 idx = compress_indices(t8);
        store8(s.lam[0].data() + n, __builtin_shuffle(m0, idx));
        store8(s.lam[1].data() + n, __builtin_shuffle(m1, idx));
        store8(s.lam[2].data() + n, __builtin_shuffle(m2, idx));
        store8(s.z.data() + n, __builtin_shuffle(z, idx));
        const u32x8 packed = __builtin_shuffle(pos, reinterpret_cast<const u32x8&>(idx));
        std::memcpy(s.pos.data() + n, &packed, sizeof packed);
    }
    // The owners of 8 pixels after the taken lanes (from stage lane k on) cover them (a pixel's
    // owner is the last staged lane covering it: flush drops the others).
    SMASH_INLINE i32x8 replace_owners(i32x8 was, uint32_t t8, int k) { return lanes_of(t8) ? k + lane_rank(t8) : was; }
    // Front faces first (rasterize.hpp): whether the back face numbered `order`, meeting the depth
    // at pixel (x, y) (multisampled: at its sample `sample`) exactly, came before the front face
    // whose fragment wrote it there; then it wins (Less) or loses (LEqual) the tie, as in
    // submission order. The writer is the pixel's (sample's) owner, the last fragment staged
    // over it, or the one the writer words kept at a flush.
    bool came_first(int x, int y, int32_t order, int sample = 0) const;
    // Clears (LEqual) or sets (Less) the bits of `pass` of the lanes `ties` of a back face whose
    // fragment k lies at pixel (x + dx(k), y + dy(k)) where came_first.
    template <class Dx, class Dy>
    SMASH_INLINE uint32_t break_ties(uint32_t pass, uint32_t ties, int x, int y, Dx dx, Dy dy, int32_t order,
                                     int sample = 0) const {
        for (; ties; ties &= ties - 1) {
            const int k = std::countr_zero(ties);
            if (came_first(x + dx(k), y + dy(k), order, sample))
                pass = c.func == DepthFunc::Less ? pass | 1u << k : pass & ~(1u << k);
        }
        return pass;
    }
    void keep_writers();
    void triangle(const SetupGroup& g, int t);
    void triangle_samples(const SetupGroup& g, int t);
    void drop_overdrawn();
    int keep_owned();
    void interpolate(const TriangleWeights& w, int a, int b, int base);
    void flush();
};

}  // namespace
}  // namespace smash::pipeline::detail::SMASH_ISA_NAMESPACE
SMASH_ISA_END
