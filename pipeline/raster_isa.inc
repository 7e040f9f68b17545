// The rasterizer proper, included by raster.cpp once per instruction set inside a namespace of
// its own (isa_v4, isa_v3, isa_base) with SMASH_ISA set to the x86-64 level it is compiled for
// (4, 3 or 0). Not a header: it has no include guard and includes only the compositor stage
// (compositor_isa.inc), which shares its helpers.

namespace {


// Lane coordinates inside a block (see lane_x, lane_y), as tables the compiler can vectorise.
constexpr auto table(int (*f)(int)) {
    std::array<int32_t, block_lanes> t{};
    for (int k = 0; k < block_lanes; ++k) t[k] = f(k);
    return t;
}
constexpr std::array<int32_t, block_lanes> lx = table([](int k) { return lane_x(k); });
constexpr std::array<int32_t, block_lanes> ly = table([](int k) { return lane_y(k); });

// Lanes in column c / row r of a block.
constexpr uint32_t lanes_where(const std::array<int32_t, block_lanes>& t, int v) {
    uint32_t m = 0;
    for (int k = 0; k < block_lanes; ++k) m |= uint32_t(t[k] == v) << k;
    return m;
}
// Lanes whose column (row) in the block is in [lo, 3], or in [0, hi].
constexpr auto lanes_from(const std::array<int32_t, block_lanes>& t, bool up) {
    std::array<uint32_t, 4> m{};
    for (int v = 0; v < 4; ++v)
        for (int w = 0; w < 4; ++w)
            if (up ? w >= v : w <= v) m[v] |= lanes_where(t, w);
    return m;
}
constexpr auto columns_from = lanes_from(lx, true), columns_upto = lanes_from(lx, false);
constexpr auto rows_from = lanes_from(ly, true), rows_upto = lanes_from(ly, false);

// The lanes of a block inside [first, last] (block-relative; beyond 0..3 means all).
inline uint32_t span(const std::array<uint32_t, 4>& from, const std::array<uint32_t, 4>& upto, int first, int last) {
    return from[size_t(std::clamp(first, 0, 3))] & upto[size_t(std::clamp(last, 0, 3))];
}

// Half a block's lanes as one vector (GCC vector extensions): 8 int32 or float lanes are one AVX2
// register; 8 int64 lanes one AVX-512 register or two AVX2 ones. Written as loops, GCC unrolled
// them into scalar code; 16-lane int32 vectors it spilled to the stack without 512-bit registers.
// The helpers take and return these by value, always inlined into the hot functions: GCC's note
// that such values pass differently with and without AVX-512 concerns no call that is made.
typedef int32_t i32x8 __attribute__((vector_size(32)));
typedef uint32_t u32x8 __attribute__((vector_size(32)));
typedef uint32_t u32x4 __attribute__((vector_size(16)));
typedef float f32x4 __attribute__((vector_size(16)));
typedef float f32x8 __attribute__((vector_size(32)));
typedef int64_t i64x8 __attribute__((vector_size(64)));
typedef uint64_t u64x8 __attribute__((vector_size(64)));
typedef double f64x4 __attribute__((vector_size(32)));
typedef int64_t i64x4 __attribute__((vector_size(32)));

// Bit k set where lane k of lo is negative, bit 8 + k where lane k of hi is: two movemasks with
// AVX; in the baseline each sign bit shifted to its bit, then the lanes ORed together by halving.
SMASH_INLINE uint32_t negative_lanes(i32x8 lo, i32x8 hi) {
#if SMASH_ISA >= 3
    return uint32_t(_mm256_movemask_ps(reinterpret_cast<__m256>(lo))) |
           uint32_t(_mm256_movemask_ps(reinterpret_cast<__m256>(hi))) << 8;
#else
    constexpr u32x8 bit = {0, 1, 2, 3, 4, 5, 6, 7};
    const u32x8 b = (reinterpret_cast<u32x8>(lo) >> 31) << bit | (reinterpret_cast<u32x8>(hi) >> 31) << (bit + 8);
    u32x4 h = __builtin_shufflevector(b, b, 0, 1, 2, 3) | __builtin_shufflevector(b, b, 4, 5, 6, 7);
    h |= __builtin_shufflevector(h, h, 2, 3, 0, 1);
    return h[0] | h[1];
#endif
}
SMASH_INLINE uint32_t negative_lanes(i32x8 v) { return negative_lanes(v, i32x8{}); }
SMASH_INLINE uint32_t negative_lanes(const i64x8& v) {
    const u32x8 narrowed = __builtin_convertvector(reinterpret_cast<u64x8>(v) >> 32, u32x8);
    return negative_lanes(reinterpret_cast<i32x8>(narrowed));
}

SMASH_INLINE f32x8 load8(const float* p) {
    f32x8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
SMASH_INLINE void store8(float* p, f32x8 v) { std::memcpy(p, &v, sizeof v); }
SMASH_INLINE f32x8 splat8(float v) { return f32x8{} + v; }
SMASH_INLINE i32x8 load8i(const int32_t* p) {
    i32x8 v;
    std::memcpy(&v, p, sizeof v);
    return v;
}
SMASH_INLINE void store8i(int32_t* p, i32x8 v) { std::memcpy(p, &v, sizeof v); }
SMASH_INLINE i32x8 vmin(i32x8 a, i32x8 b) { return a < b ? a : b; }
SMASH_INLINE i32x8 vmax(i32x8 a, i32x8 b) { return a < b ? b : a; }
SMASH_INLINE i32x8 vabs(i32x8 a) { return a < 0 ? -a : a; }
SMASH_INLINE f64x4 vabs(f64x4 a) { return a < 0 ? -a : a; }
// Words 0-5 of 8 rows of 8: w[j] lane t = r[t][j] (an 8x8 transpose without its last two columns).
SMASH_INLINE void transpose8(const f32x8* r, f32x8* w) {
    f32x8 t[8], u[8];
    for (int p = 0; p < 4; ++p) {
        t[2 * p] = __builtin_shufflevector(r[2 * p], r[2 * p + 1], 0, 8, 1, 9, 4, 12, 5, 13);
        t[2 * p + 1] = __builtin_shufflevector(r[2 * p], r[2 * p + 1], 2, 10, 3, 11, 6, 14, 7, 15);
    }
    for (int p = 0; p < 2; ++p) {
        const f32x8 a = t[4 * p], b = t[4 * p + 1], c = t[4 * p + 2], d = t[4 * p + 3];
        u[4 * p] = __builtin_shufflevector(a, c, 0, 1, 8, 9, 4, 5, 12, 13);
        u[4 * p + 1] = __builtin_shufflevector(a, c, 2, 3, 10, 11, 6, 7, 14, 15);
        u[4 * p + 2] = __builtin_shufflevector(b, d, 0, 1, 8, 9, 4, 5, 12, 13);
        u[4 * p + 3] = __builtin_shufflevector(b, d, 2, 3, 10, 11, 6, 7, 14, 15);
    }
    for (int j = 0; j < 4; ++j) w[j] = __builtin_shufflevector(u[j], u[j + 4], 0, 1, 2, 3, 8, 9, 10, 11);
    for (int j = 4; j < 6; ++j) w[j] = __builtin_shufflevector(u[j - 4], u[j], 4, 5, 6, 7, 12, 13, 14, 15);
}

// Four floats or int32 from p, widened to doubles.
SMASH_INLINE f64x4 to_f64(const float* p) {
    f32x4 v;
    std::memcpy(&v, p, sizeof v);
    return __builtin_convertvector(v, f64x4);
}
SMASH_INLINE f64x4 to_f64(const int32_t* p) {
    typedef int32_t i32x4 __attribute__((vector_size(16)));
    i32x4 v;
    std::memcpy(&v, p, sizeof v);
    return __builtin_convertvector(v, f64x4);
}

// Lane coordinates of a block's halves as vectors.
constexpr f32x8 lane_xf[2] = {{0, 1, 0, 1, 2, 3, 2, 3}, {0, 1, 0, 1, 2, 3, 2, 3}};
constexpr f32x8 lane_yf[2] = {{0, 0, 1, 1, 0, 0, 1, 1}, {2, 2, 3, 3, 2, 2, 3, 3}};
constexpr i32x8 lane_xi[2] = {{0, 1, 0, 1, 2, 3, 2, 3}, {0, 1, 0, 1, 2, 3, 2, 3}};
constexpr i32x8 lane_yi[2] = {{0, 0, 1, 1, 0, 0, 1, 1}, {2, 2, 3, 3, 2, 2, 3, 3}};

// Half a 4x4 block of a row-major buffer in lane order: rows 2h and 2h + 1 are lanes 8h .. 8h + 7
// (lane k at row lane_y(k), column lane_x(k)), and back.
SMASH_INLINE f32x8 load_half_block(const float* p, size_t stride) {
    f32x4 r0, r1;
    std::memcpy(&r0, p, sizeof r0);
    std::memcpy(&r1, p + stride, sizeof r1);
    return __builtin_shufflevector(r0, r1, 0, 1, 4, 5, 2, 3, 6, 7);
}
SMASH_INLINE void store_half_block(float* p, size_t stride, f32x8 v) {
    const f32x4 r0 = __builtin_shufflevector(v, v, 0, 1, 4, 5), r1 = __builtin_shufflevector(v, v, 2, 3, 6, 7);
    std::memcpy(p, &r0, sizeof r0);
    std::memcpy(p + stride, &r1, sizeof r1);
}
constexpr bool lane_vectors_ok = [] {
    for (int k = 0; k < block_lanes; ++k)
        if (lane_xi[k / 8][k % 8] != lane_x(k) || lane_yi[k / 8][k % 8] != lane_y(k) ||
            lane_xf[k / 8][k % 8] != float(lane_x(k)) || lane_yf[k / 8][k % 8] != float(lane_y(k)))
            return false;
    return true;
}();
static_assert(lane_vectors_ok && lane_x(2) == 0 && lane_y(2) == 1 && lane_x(4) == 2 && lane_y(4) == 0 &&
                  lane_x(8) == 0 && lane_y(8) == 2,
              "the lane vectors and load_half_block's order");

// The same for int32 (owner indices).
SMASH_INLINE i32x8 load_half_block(const int32_t* p, size_t stride) {
    typedef int32_t i32x4 __attribute__((vector_size(16)));
    i32x4 r0, r1;
    std::memcpy(&r0, p, sizeof r0);
    std::memcpy(&r1, p + stride, sizeof r1);
    return __builtin_shufflevector(r0, r1, 0, 1, 4, 5, 2, 3, 6, 7);
}
SMASH_INLINE void store_half_block(int32_t* p, size_t stride, i32x8 v) {
    typedef int32_t i32x4 __attribute__((vector_size(16)));
    const i32x4 r0 = __builtin_shufflevector(v, v, 0, 1, 4, 5), r1 = __builtin_shufflevector(v, v, 2, 3, 6, 7);
    std::memcpy(p, &r0, sizeof r0);
    std::memcpy(p + stride, &r1, sizeof r1);
}

// Lane k of the result: how many bits of the 8-bit mask m lie below bit k (where a set lane
// lands when the set lanes are packed).
constexpr auto rank_table = [] {
    std::array<std::array<int32_t, 8>, 256> t{};
    for (int m = 0; m < 256; ++m)
        for (int k = 0; k < 8; ++k) t[size_t(m)][size_t(k)] = std::popcount(unsigned(m) & ((1u << k) - 1));
    return t;
}();
SMASH_INLINE i32x8 lane_rank(uint32_t m8) {
    i32x8 v;
    std::memcpy(&v, rank_table[m8].data(), sizeof v);
    return v;
}

// -1 in the lanes of a half block whose bit is set in m.
SMASH_INLINE i32x8 lanes_of(uint32_t m) {
    constexpr i32x8 bit = {1 << 0, 1 << 1, 1 << 2, 1 << 3, 1 << 4, 1 << 5, 1 << 6, 1 << 7};
    return (int32_t(m) & bit) != 0;
}

// Edge values within a block in int32: a block's offsets from its first lane stay below this
// (checked per triangle), and an edge value at the block's first lane is clamped to +-this, which
// keeps the sign of every lane (|offset| < the clamp) and cannot overflow (2 x the clamp = 2^31).
constexpr int64_t narrow_edge = int64_t(1) << 30;

inline bool depth_pass(DepthFunc f, float z, float ref) {
    switch (f) {
    case DepthFunc::Never: return false;
    case DepthFunc::Less: return z < ref;
    case DepthFunc::Equal: return z == ref;
    case DepthFunc::LEqual: return z <= ref;
    case DepthFunc::Greater: return z > ref;
    case DepthFunc::NotEqual: return z != ref;
    case DepthFunc::GEqual: return z >= ref;
    default: return true;
    }
}

enum class Packing : uint8_t { Blocks, Quads, Lanes };

#include "compositor_isa.inc"

// A lane's position in its block, packed as the position word (x | y << 16), per half block.
constexpr u32x8 lane_pos8[2] = {u32x8(lane_xi[0] | lane_yi[0] << 16), u32x8(lane_xi[1] | lane_yi[1] << 16)};

// Lane indices of the set bits of an 8-bit mask, in order, then zeros: a compress by permutation.
constexpr auto compress_table = [] {
    std::array<std::array<int32_t, 8>, 256> t{};
    for (int m = 0; m < 256; ++m)
        for (int k = 0, n = 0; k < 8; ++k)
            if (m >> k & 1) t[size_t(m)][size_t(n++)] = k;
    return t;
}();
SMASH_INLINE i32x8 compress_indices(uint32_t m8) {
    i32x8 v;
    std::memcpy(&v, compress_table[m8].data(), sizeof v);
    return v;
}

// Sets bits [a, b) of a bit array.
inline void set_bits(uint32_t* words, int a, int b) {
    while (a < b) {
        const int bit = a % 32, n = std::min(32 - bit, b - a);
        words[a / 32] |= (n == 32 ? ~0u : (1u << n) - 1) << bit;
        a += n;
    }
}
// The same for at most 32 bits; words[a / 32 + 1] must exist.
SMASH_INLINE void set_few_bits(uint32_t* words, unsigned a, unsigned count) {
    const uint64_t bits = ((uint64_t(1) << count) - 1) << (a % 32);
    words[a / 32] |= uint32_t(bits);
    words[a / 32 + 1] |= uint32_t(bits >> 32);
}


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
    bool overdraw;           // a staged lane that a later one covers is dropped
    bool hide;               // a triangle behind the depth buffer over its box is skipped
    bool by_rows;            // narrow triangles may take stamps(): lanes packed, early test in vectors
    float* const* interp_dst;  // batch array of each interpolated word (Link::interp order)
    float* const* deriv_dst;   // batch array of each derivative word (Link::derivatives order)
    TileTarget target;         // where the tile's depth and colour are read and written
    Compositor compositor;     // the stage after shading (compositor_isa.inc)
    const SamplePattern& pattern;  // samples per pixel and their positions

    float* depth(int x, int y) const { return target.depth + size_t(y - ty0) * target.depth_stride + size_t(x - tx0); }
    float* color(int x, int y) const {
        return target.color + size_t(y - ty0) * target.color_stride + 4 * size_t(x - tx0);
    }

    void setup(const Chunk& ch, const uint32_t* ids, int n, SetupGroup& g);
    void depth_bound(SetupGroup& g, int h) const;
    bool hidden(int px0, int px1, int py0, int py1, float zlo) const;
    template <int W>
    bool stamps(const SetupGroup& g, int t);
    // Staging, shared by blocks and stamps: room for `count` more lanes and the triangle's
    // segment; 8 lanes' barycentrics, depth and position packed at stage lane n.
    SMASH_INLINE void make_room(const SetupGroup& g, int t, int count, bool& staged) {
        if (s.nlanes + count > stage_lanes) {
            flush();
            staged = false;
        }
        if (!staged) {
            s.segments.push_back({g.weights(t), s.nlanes});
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
    void triangle(const SetupGroup& g, int t);
    void triangle_samples(const SetupGroup& g, int t);
    void drop_overdrawn();
    int keep_owned();
    void interpolate(const TriangleWeights& w, int a, int b, int base);
    void flush();
};

// Packs the staged lanes whose mask bit is set to the front (in order), and moves the segments'
// first lanes with them: every staged lane is then live.
void TileJob::drop_overdrawn() {
    const int n = s.nlanes;
    // Live lanes before each mask word, then each segment's first lane after packing.
    std::array<int, stage_lanes / 32 + 1> before;
    before[0] = 0;
    for (int w = 0; w < (n + 31) / 32; ++w)
        before[size_t(w) + 1] = before[size_t(w)] + std::popcount(s.mask[size_t(w)]);
    for (ThreadScratch::Segment& seg : s.segments) {
        const int b = seg.begin;
        seg.begin = before[size_t(b / 32)] + std::popcount(s.mask[size_t(b / 32)] & ((1u << (b % 32)) - 1));
    }
    // In place, 8 lanes at a time: a store never reaches past the lanes already read.
    float* const l0 = s.lam[0].data();
    float* const l1 = s.lam[1].data();
    float* const l2 = s.lam[2].data();
    float* const zs = s.z.data();
    float* const ps = reinterpret_cast<float*>(s.pos.data());
    int live = 0;
    for (int r = 0; r < n; r += 8) {
        const uint32_t m8 = s.mask[size_t(r / 32)] >> (r % 32) & 0xffu;
        if (!m8) continue;
        const i32x8 idx = compress_indices(m8);
        for (float* a : {l0, l1, l2, zs, ps}) store8(a + live, __builtin_shuffle(load8(a + r), idx));
        if (pattern.count > 1) {  // multisampled: the lanes' samples move with them
            float* const sm = reinterpret_cast<float*>(s.smask.data());
            store8(sm + live, __builtin_shuffle(load8(sm + r), idx));
        }
        live += std::popcount(m8);
    }
    s.nlanes = live;
    s.mask.fill(0);
    set_bits(s.mask.data(), 0, live);
}

// Clears the mask bit of every staged lane that a later one covers again: the lanes that are not
// their pixel's owner (8 lanes at a time, each looking its pixel's owner up); how many.
int TileJob::keep_owned() {
    constexpr i32x8 iota = {0, 1, 2, 3, 4, 5, 6, 7};
    const int T = c.fb.tile_size();
    const int32_t* const own = s.owner.data();
    if (const int S = pattern.count; S > 1) {
        // Multisampled: owners per sample (rows of T per sample, as the sample buffers); a lane
        // is kept while it owns one of its samples.
        int dropped = 0;
        for (int r = 0; r < s.nlanes; ++r) {
            uint32_t& word = s.mask[size_t(r / 32)];
            if (!(word >> (r % 32) & 1)) continue;
            const uint32_t p = s.pos[size_t(r)];
            const int32_t* const o = own + size_t(int(p >> 16) - ty0) * size_t(S * T) + size_t(int(p & 0xffff) - tx0);
            bool owns = false;
            for (uint32_t k = s.smask[size_t(r)]; k && !owns; k &= k - 1) owns = o[size_t(std::countr_zero(k)) * size_t(T)] == r;
            if (!owns) word &= ~(1u << (r % 32)), ++dropped;
        }
        return dropped;
    }
    int dropped = 0;
    for (int r = 0; r < s.nlanes; r += 8) {
        i32x8 p;
        std::memcpy(&p, s.pos.data() + r, sizeof p);
        const i32x8 lane = r + iota, valid = lane < s.nlanes;
        const i32x8 pix = valid ? ((p >> 16) - ty0) * T + ((p & 0xffff) - tx0) : i32x8{};
#if SMASH_ISA >= 3
        const i32x8 owner = reinterpret_cast<i32x8>(_mm256_i32gather_epi32(own, reinterpret_cast<__m256i>(pix), 4));
#else
        const i32x8 owner = {own[pix[0]], own[pix[1]], own[pix[2]], own[pix[3]],
                             own[pix[4]], own[pix[5]], own[pix[6]], own[pix[7]]};
#endif
        const uint32_t live = negative_lanes((owner == lane) & valid);
        uint32_t& word = s.mask[size_t(r / 32)];
        const uint32_t had = word >> (r % 32) & 0xffu;
        dropped += std::popcount(had & ~live);
        word &= ~((had & ~live) << (r % 32));
    }
    return dropped;
}

// Shades the staged lanes a kernel batch at a time and composites them in lane order (=
// submission order inside this tile).
void TileJob::flush() {
    if (s.nlanes == 0) return;
    Stats& st = s.stats;
    const uint64_t shaded_before = st.fragments_shaded;
    if (overdraw)
        if (const int dropped = keep_owned()) {
            st.fragments_overdrawn += uint64_t(dropped);
            drop_overdrawn();
        }
    const float* cr = s.out_ptr[l.color_out];
    const float* cg = s.out_ptr[l.color_out + 1];
    const float* cb = s.out_ptr[l.color_out + 2];
    const float* ca = l.color_width == 4 ? s.out_ptr[l.color_out + 3] : nullptr;
    const float* moved = l.pos_passthrough ? nullptr : s.out_ptr[l.pos_out];
    size_t seg = 0;
    for (int base = 0; base < s.nlanes; base += batch_lanes) {
        const int end = std::min(s.nlanes, base + batch_lanes);
        const size_t n = size_t(end - base);
        // The segments inside [base, end): a triangle's run may straddle two batches.
        for (; seg < s.segments.size(); ++seg) {
            const int a = s.segments[seg].begin;
            const int b = seg + 1 < s.segments.size() ? s.segments[seg + 1].begin : s.nlanes;
            interpolate(s.segments[seg].w, std::max(a, base), std::min(b, end), base);
            if (b > end) break;
        }
        s.in_ptr[l.depth_in] = s.z.data() + base;
        s.in_ptr[l.pos_in] = reinterpret_cast<const float*>(s.pos.data()) + base;
        const uint32_t* mask = s.mask.data() + base / 32;
        jit::KernelCounters skipped;
        st.lanes_loop_limited += l.fragment->run(s.in_ptr.data(), s.out_ptr.data(), n, constants, mask, &skipped);
        st.octaves_skipped += skipped.octaves_skipped;
        ++st.fragment_kernel_calls;
        st.lanes_shaded += n;
        for (size_t word = 0; word < (n + 31) / 32; ++word) st.fragments_shaded += std::popcount(mask[word]);
        const float* z = l.depth_out >= 0 ? s.out_ptr[l.depth_out] : s.z.data() + base;
        const bool msaa = pattern.count > 1;
        const float* sz = msaa && !early && l.depth_out < 0 ? s.sz.data() + size_t(base) * size_t(pattern.count) : nullptr;
        compositor.composite({n, mask, s.pos.data() + base, moved, z, {cr, cg, cb, ca},
                              msaa ? s.smask.data() + base : nullptr, sz}, st);
    }
    // Every fragment shaded had its words interpolated (those the shader reads).
    const uint64_t shaded = st.fragments_shaded - shaded_before;
    st.interpolations += shaded * l.interp.size();
    st.interpolations_skipped += shaded * size_t(l.interp_words - int(l.interp.size()));
    s.nlanes = 0;
    s.segments.clear();
    s.mask.fill(0);
    if (overdraw) std::fill(s.owner.begin(), s.owner.end(), no_lane);
}

// A lower bound of the depth the triangles of lanes 4h .. 4h+3 give any pixel of their boxes:
// the rasterizer computes z0 + m1 (z1 - z0) + m2 (z2 - z0) in floats, with m_i = the plane at a
// block's first pixel (within 3 pixels of the box) plus lane offsets, then clamps it to the depth
// range. That is an affine function of the pixel centre, least at a corner of the box; the bound
// takes it in doubles at that corner, less 2^-19 of the magnitudes its float evaluation rounds
// (16 times the few roundings it has), clamped like the depth, then rounded down to a float.
// NaN (a degenerate plane) gives -inf: no bound.
SMASH_INLINE void TileJob::depth_bound(SetupGroup& g, int h) const {
    const auto load = [h](const double* p) SMASH_INLINE_LAMBDA {
        f64x4 v;
        std::memcpy(&v, p + 4 * h, sizeof v);
        return v;
    };
    const f64x4 x0 = to_f64(g.px0 + 4 * h) + 0.5, x1 = to_f64(g.px1 + 4 * h) + 0.5;
    const f64x4 y0 = to_f64(g.py0 + 4 * h) + 0.5, y1 = to_f64(g.py1 + 4 * h) + 0.5;
    const f64x4 cx = 0.5 * (x0 + x1), cy = 0.5 * (y0 + y1), hx = 0.5 * (x1 - x0), hy = 0.5 * (y1 - y0);
    const f64x4 z0 = to_f64(g.z[0] + 4 * h), d1 = to_f64(g.z[1] + 4 * h) - z0, d2 = to_f64(g.z[2] + 4 * h) - z0;
    f64x4 zx = f64x4{}, zy = f64x4{}, zc = z0, err = vabs(z0);
    for (int i = 1; i < 3; ++i) {
        const f64x4 pa = load(g.pa[i]), pb = load(g.pb[i]), pc = load(g.pc[i]), d = i == 1 ? d1 : d2;
        zx += pa * d, zy += pb * d, zc += pc * d;
        // |m_i| over the box grown by 3 pixels, plus its lane offsets
        const f64x4 m = vabs(pa * cx + pb * cy + pc) + vabs(pa) * (hx + 3) + vabs(pb) * (hy + 3) + 1;
        err += vabs(d) * m;
    }
    f64x4 lo = zc + (zx > 0 ? zx * x0 : zx * x1) + (zy > 0 ? zy * y0 : zy * y1) - err * 0x1p-19;
    const double zmin = std::min(c.depth_near, c.depth_far), zmax = std::max(c.depth_near, c.depth_far);
    lo = lo < zmin ? f64x4{} + zmin : lo;
    lo = zmax < lo ? f64x4{} + zmax : lo;
    lo = lo == lo ? lo : f64x4{} - __builtin_inf();
    f32x4 f = __builtin_convertvector(lo, f32x4);
    // One float step down where rounding went up (the bound is >= 0 or -inf here).
    const i64x4 up = __builtin_convertvector(f, f64x4) > lo;
    const u32x4 up32 = __builtin_convertvector(up, u32x4);
    f = reinterpret_cast<f32x4>(reinterpret_cast<u32x4>(f) + up32);
    std::memcpy(g.zlo + 4 * h, &f, sizeof f);
}

// The set-up of up to 8 triangles of a bin, computed together (lane t: the bin's triangle t of the
// group; lanes past the group's end repeat its last triangle).
void TileJob::setup(const Chunk& ch, const uint32_t* ids, int n, SetupGroup& g) {
    const VertexStore& vs = c.verts;
    const size_t na = l.interp.size();
    const int T = c.fb.tile_size();
    // Vertex k of the 8 triangles: their Windows' words as 8 rows (32 bytes from each, the stores
    // keep one Window of slack), transposed into a vector per word.
    alignas(32) float wx[3][8], wy[3][8], oow[3][8];
    for (int k = 0; k < 3; ++k) {
        f32x8 r[8];
        for (int t = 0; t < 8; ++t) {
            const uint32_t ref = ch.tris[ids[std::min(t, n - 1)]].v[k];
            const bool clipped = ref & clip_ref;
            const uint32_t i = ref & ~clip_ref;
            r[t] = load8(reinterpret_cast<const float*>((clipped ? ch.clip.win.data() : vs.win.data()) + i));
            g.attr[k][t] = (clipped ? ch.clip.attrs.data() : vs.attrs.data()) + i * na;
        }
        f32x8 w[6];
        transpose8(r, w);
        store8(reinterpret_cast<float*>(g.X[k]), w[0]), store8(reinterpret_cast<float*>(g.Y[k]), w[1]);
        store8(wx[k], w[2]), store8(wy[k], w[3]), store8(g.z[k], w[4]), store8(oow[k], w[5]);
    }
    i32x8 X[3], Y[3];
    for (int k = 0; k < 3; ++k) X[k] = load8i(g.X[k]), Y[k] = load8i(g.Y[k]);
    // The pixels whose centres the triangle's box holds (u), and those inside the tile and the
    // viewport (p).
    // Multisampled: the pixels one of whose samples the box can hold (binning's box).
    const int32_t half = subpixel / 2 + pattern.reach, back = subpixel / 2 - pattern.reach;
    const i32x8 ux0 = (vmin(X[0], vmin(X[1], X[2])) + (subpixel - 1 - half)) >> subpixel_bits;
    const i32x8 ux1 = (vmax(X[0], vmax(X[1], X[2])) - back) >> subpixel_bits;
    const i32x8 uy0 = (vmin(Y[0], vmin(Y[1], Y[2])) + (subpixel - 1 - half)) >> subpixel_bits;
    const i32x8 uy1 = (vmax(Y[0], vmax(Y[1], Y[2])) - back) >> subpixel_bits;
    const i32x8 px0 = vmax(ux0, i32x8{} + x0), px1 = vmin(ux1, i32x8{} + x1);
    const i32x8 py0 = vmax(uy0, i32x8{} + y0), py1 = vmin(uy1, i32x8{} + y1);
    store8i(g.px0, px0), store8i(g.px1, px1), store8i(g.py0, py0), store8i(g.py1, py1);
    // The blocks over the box from its corner in the tile (the fewest), from even coordinates
    // where the shader needs whole 2x2 quads, or from multiples of 4 where blocks from there would
    // leave the tile (tiles start at multiples of 4). From the box clipped to the tile alone, not
    // to the framebuffer or the viewport: a pixel's block, and so its interpolated bits, depend on
    // the triangle and the tile grid only. The first block reaching p0.
    const auto first_block = [&](i32x8 u0, i32x8 u1, int t0, i32x8 p0) SMASH_INLINE_LAMBDA {
        const i32x8 q0 = vmax(u0, i32x8{} + t0), q1 = vmin(u1, i32x8{} + (t0 + T - 1));
        i32x8 a = packing == Packing::Quads ? q0 & ~1 : q0;
        a = a + ((q1 - a) & ~3) + 3 > t0 + T - 1 ? q0 & ~3 : a;
        return a + ((p0 - a) & ~3);
    };
    store8i(g.bx0, first_block(ux0, ux1, tx0, px0)), store8i(g.by0, first_block(uy0, uy1, ty0, py0));
    // Edge i runs from vertex i+1 to vertex i+2: E_i(p) = A_i (p.x - x_j) + B_i (p.y - y_j), positive
    // inside (counter-clockwise, y up). Top-left rule: a pixel centre exactly on an edge belongs to
    // the triangle only for a left edge (going down) or a top edge (horizontal, going left), so an
    // edge shared by two triangles gives its pixels to exactly one of them. The bias turns
    // "E > 0, or E = 0 on a top-left edge" into "E - bias >= 0". Window coordinates stay within
    // the guard band (2^27 in fixed point): differences fit in int32.
    i32x8 A[3], B[3], narrow = i32x8{} - 1;
    for (int i = 0; i < 3; ++i) {
        const int j = (i + 1) % 3, k = (i + 2) % 3;
        A[i] = Y[j] - Y[k], B[i] = X[k] - X[j];
        store8i(g.A[i], A[i]), store8i(g.B[i], B[i]);
        // bias 0 where the edge goes down (dy = -A < 0) or left along a row
        store8i(g.bias[i], 1 + ((A[i] > 0) | ((A[i] == 0) & (B[i] < 0))));
        // Every block offset fits in int32 (narrow_edge): 3 subpixel (|A| + |B|) < 2^30.
        narrow &= vabs(A[i]) + vabs(B[i]) < int32_t(narrow_edge / (3 * subpixel));
    }
    store8i(g.narrow, narrow);
    // Barycentrics lambda_i = a_i x + b_i y + c_i (in pixels) for interpolation, never for coverage:
    // from the vertices before snapping, so attributes follow the projected triangle rather
    // than one moved by up to 1/512 pixel (at silhouettes, where triangles are slivers, that
    // moves the interpolated values far). A triangle that snapping turned over or flattened
    // keeps the planes of its snapped vertices (binning made every snapped area positive).
    // In doubles, four triangles at a time.
    for (int h = 0; h < 2; ++h) {
        f64x4 x[3], y[3];
        for (int k = 0; k < 3; ++k) x[k] = to_f64(wx[k] + 4 * h), y[k] = to_f64(wy[k] + 4 * h);
        const auto area_of = [&] { return (x[1] - x[0]) * (y[2] - y[0]) - (x[2] - x[0]) * (y[1] - y[0]); };
        f64x4 area = area_of();
        const i64x4 kept = area > 0;
        if (!(kept[0] & kept[1] & kept[2] & kept[3])) {  // the snapped vertices, in pixels, there
            for (int k = 0; k < 3; ++k) {
                x[k] = kept ? x[k] : to_f64(g.X[k] + 4 * h) * (1.0 / subpixel);
                y[k] = kept ? y[k] : to_f64(g.Y[k] + 4 * h) * (1.0 / subpixel);
            }
            area = area_of();
        }
        const f64x4 inv = 1.0 / area;
        for (int i = 0; i < 3; ++i) {
            const int j = (i + 1) % 3, k = (i + 2) % 3;
            const f64x4 pa = (y[j] - y[k]) * inv, pb = (x[k] - x[j]) * inv, pc = -(pa * x[j] + pb * y[j]);
            std::memcpy(g.pa[i] + 4 * h, &pa, sizeof pa);
            std::memcpy(g.pb[i] + 4 * h, &pb, sizeof pb);
            std::memcpy(g.pc[i] + 4 * h, &pc, sizeof pc);
            const f32x4 fa = __builtin_convertvector(pa, f32x4), fb = __builtin_convertvector(pb, f32x4);
            std::memcpy(g.dlx[i] + 4 * h, &fa, sizeof fa);
            std::memcpy(g.dly[i] + 4 * h, &fb, sizeof fb);
        }
        if (hide) depth_bound(g, h);
    }
    // Perspective: 1/w scaled so the largest is 1 (interpolation is invariant under a common
    // factor), and kept above 1e-30 so that the denominator is positive inside the triangle.
    // The perspective weights g_k = f_k / sum f with f_k = lambda_k q_k, affine in x and y.
    const f32x8 o0 = load8(oow[0]), o1 = load8(oow[1]), o2 = load8(oow[2]);
    f32x8 wmax = o0 < o1 ? o1 : o0;
    wmax = wmax < o2 ? o2 : wmax;
    for (int k = 0; k < 3; ++k) {
        f32x8 q = load8(oow[k]) / wmax;
        q = q < 1e-30f ? splat8(1e-30f) : q;
        store8(g.q[k], q);
        store8(g.dfx[k], load8(g.dlx[k]) * q), store8(g.dfy[k], load8(g.dly[k]) * q);
    }
}

// Whether the depth buffer is nearer than zlo at every pixel of the box (Less, or LEqual): then no
// fragment there passes the early test. Rows 8 pixels at a time, the loads inside the tile (at
// least 8 pixels wide).
SMASH_INLINE bool TileJob::hidden(int px0, int px1, int py0, int py1, float zlo) const {
    constexpr i32x8 iota = {0, 1, 2, 3, 4, 5, 6, 7};
    const bool less = c.func == DepthFunc::Less;
    const int last = tx1 - 7;
    const size_t stride = target.depth_stride;
    for (int x = px0; x <= px1; x += 8) {
        const int at = std::min(x, last);
        const i32x8 col = at + iota, in = (col >= x) & (col <= px1);
        const float* p = depth(at, py0);
        i32x8 open = i32x8{};
        for (int y = py0; y <= py1; ++y, p += stride) {
            const f32x8 d = load8(p);
            open |= less ? d > zlo : d >= zlo;
        }
        if (negative_lanes(open & in)) return false;
    }
    return true;
}

// A narrow triangle by stamps of 8 lanes whose depth and owner words lie side by side in memory:
// a box 5 to 8 pixels wide by rows of 8 pixels (W = 8: the row's two 4x4 blocks of the
// triangle's block grid), one at most 4 wide by 4x2 pixels (W = 4: two rows of one block column,
// both in one block row). Lane for lane the sums of the block path (each pixel's barycentrics from
// its block's corner, the same edge tests), so the same bits; only the order of a triangle's
// lanes in the stage differs, which no result depends on (lanes packed singly). False where it
// does not apply: another width, edge values a stamp row reaches past int32, or a stamp
// reaching past the tile or the framebuffer.
template <int W>
bool TileJob::stamps(const SetupGroup& g, int t) {
    static_assert(W == 8 || W == 4);
    const int px0 = g.px0[t], px1 = g.px1[t], py0 = g.py0[t], py1 = g.py1[t];
    const int bx0 = g.bx0[t], by0 = g.by0[t];
    if (W == 8 ? px1 - bx0 >= 8 || px1 - bx0 < 4 : px1 - bx0 >= 4) return false;
    if (bx0 + W - 1 > tx1) return false;
    // Lane k is pixel (bx0 + dx_k, y + dy_k) of the stamp at row y; its column in its block is
    // dx_k % 4.
    constexpr i32x8 dx = W == 8 ? i32x8{0, 1, 2, 3, 4, 5, 6, 7} : i32x8{0, 1, 2, 3, 0, 1, 2, 3};
    constexpr i32x8 dy = W == 8 ? i32x8{} : i32x8{0, 0, 0, 0, 1, 1, 1, 1};
    constexpr f32x8 dyf = W == 8 ? f32x8{} : f32x8{0, 0, 0, 0, 1, 1, 1, 1};
    constexpr f32x8 lx = {0, 1, 2, 3, 0, 1, 2, 3};
    constexpr int H = 8 / W;
    // Stamps from the box's first row (W = 4: from the block row's even rows, so that a stamp's
    // rows share a block row). Each lane's edge values (less the top-left bias), stepped from
    // stamp to stamp, in int32 without clamping: every value the rows reach (one step past the
    // last included) stays below 2^31, or the triangle takes the block path.
    const int y0 = W == 8 ? py0 : by0 + ((py0 - by0) & ~1);
    i32x8 ev[3], step[3];
    {
        const int64_t sx = int64_t(bx0) * subpixel + subpixel / 2, sy = int64_t(y0) * subpixel + subpixel / 2;
        const int64_t rows = py1 - y0 + 2 + H;
        for (int i = 0; i < 3; ++i) {
            const int j = (i + 1) % 3;
            const int64_t A = g.A[i][t], B = g.B[i][t];
            const int64_t E = A * (sx - g.X[j][t]) + B * (sy - g.Y[j][t]) - g.bias[i][t];
            if (std::abs(E) + (std::abs(A) * 7 + std::abs(B) * rows) * subpixel >= int64_t(1) << 31) return false;
            ev[i] = int32_t(E) + (int32_t(A * subpixel) * dx + int32_t(B * subpixel) * dy);
            step[i] = i32x8{} + int32_t(B * H * subpixel);
        }
    }
    uint32_t cols = ((2u << (px1 - bx0)) - 1) & ~((1u << (px0 - bx0)) - 1);
    if (W == 4) cols |= cols << 4;
    const SetupGroup::Column<double> pa{g.pa, t}, pb{g.pb, t}, pc{g.pc, t};
    const SetupGroup::Column<float> dlx{g.dlx, t}, dly{g.dly, t};
    const float z0 = g.z[0][t], z1 = g.z[1][t], z2 = g.z[2][t];
    const float zmin = std::min(c.depth_near, c.depth_far), zmax = std::max(c.depth_near, c.depth_far);
    const bool less = c.func == DepthFunc::Less, write = c.depth_write;
    Stats& st = s.stats;
    st.blocks_tested += uint64_t(((py1 - by0) / 4 + 1) * (W / 4));
    const int T = c.fb.tile_size();
    const size_t stride = target.depth_stride;
    float* zrow = depth(bx0, y0);
    int32_t* orow = s.owner.data() + (y0 - ty0) * T + (bx0 - tx0);
    // A stamp's 8 words from rows starting at p (W = 4: two halves joined in registers; where the
    // second row lies outside the tile or the framebuffer, the first again: those lanes are never
    // covered, and store_stamp leaves that row alone), and back.
    const auto load_stamp = [](const auto* p, size_t row, bool second) SMASH_INLINE_LAMBDA {
        typedef std::remove_const_t<std::remove_pointer_t<decltype(p)>> Word;
        typedef Word w8 __attribute__((vector_size(32)));
        typedef Word w4 __attribute__((vector_size(16)));
        w8 v;
        if (W == 8) {
            std::memcpy(&v, p, sizeof v);
        } else {
            w4 a, b;
            std::memcpy(&a, p, sizeof a);
            std::memcpy(&b, p + (second ? row : 0), sizeof b);
            v = __builtin_shufflevector(a, b, 0, 1, 2, 3, 4, 5, 6, 7);
        }
        return v;
    };
    const auto store_stamp = [](auto* p, size_t row, bool second, auto v) SMASH_INLINE_LAMBDA {
        if (W == 8) {
            std::memcpy(p, &v, sizeof v);
        } else {
            std::memcpy(p, &v, sizeof v / 2);
            if (second) std::memcpy(p + row, reinterpret_cast<const char*>(&v) + sizeof v / 2, sizeof v / 2);
        }
    };
    f32x8 base[3] = {};
    int block_row = by0 - 4;
    uint32_t shaded = 0;  // lanes of the block row left after the early test
    const auto count_shaded = [&] {
        st.blocks_shaded += W == 8 ? (shaded & 0xfu ? 1 : 0) + (shaded >> 4 ? 1 : 0) : (shaded ? 1 : 0);
    };
    bool staged = false;
    for (int y = y0; y <= py1; y += H, zrow += H * stride, orow += H * T) {
        const int by = by0 + ((y - by0) & ~3);
        if (by != block_row) {
            // A block row begins: each block's barycentrics at its first pixel centre, plus the
            // column offsets, as the block path sums them.
            count_shaded();
            shaded = 0;
            block_row = by;
            const double cx = bx0 + 0.5, cy = by + 0.5;
            for (int i = 0; i < 3; ++i) {
                const float la = float(pa[i] * cx + pb[i] * cy + pc[i]);
                const float lb = W == 8 ? float(pa[i] * (cx + 4) + pb[i] * cy + pc[i]) : la;
                base[i] = f32x8{la, la, la, la, lb, lb, lb, lb} + dlx[i] * lx;
            }
        }
        uint32_t in_box = cols;
        if (W == 4) in_box &= (y >= py0 ? 0x0fu : 0u) | (y + 1 <= py1 ? 0xf0u : 0u);
        const uint32_t cov = in_box & ~negative_lanes(ev[0] | ev[1] | ev[2]);
        for (int i = 0; i < 3; ++i) ev[i] += step[i];
        if (!cov) continue;
        st.fragments_covered += std::popcount(cov);
        const bool second = W == 4 && y + 1 <= ty1;
        const f32x8 ly = float(y - by) + dyf;
        const f32x8 m0 = base[0] + dly[0] * ly, m1 = base[1] + dly[1] * ly, m2 = base[2] + dly[2] * ly;
        f32x8 z = z0 + m1 * (z1 - z0) + m2 * (z2 - z0);
        z = z < zmin ? splat8(zmin) : z;
        z = zmax < z ? splat8(zmax) : z;
        const f32x8 zb = load_stamp(zrow, stride, second);
        const i32x8 passv = (less ? z < zb : z <= zb) & lanes_of(cov);
        const uint32_t pass = negative_lanes(passv);
        st.fragments_early_z_rejected += std::popcount(cov & ~pass);
        if (!pass) continue;
        if (write) store_stamp(zrow, stride, second, passv ? z : zb);
        shaded |= pass;
        const int count = std::popcount(pass);
        make_room(g, t, count, staged);
        const int n = s.nlanes;
        stage8(n, pass, m0, m1, m2, z, (uint32_t(bx0) | uint32_t(y) << 16) + u32x8(dx | dy << 16));
        set_few_bits(s.mask.data(), unsigned(n), unsigned(count));
        if (overdraw) store_stamp(orow, size_t(T), second, replace_owners(load_stamp(orow, size_t(T), second), pass, n));
        s.nlanes = n + count;
    }
    count_shaded();
    return true;
}

void TileJob::triangle(const SetupGroup& g, int t) {
    const int px0 = g.px0[t], px1 = g.px1[t], py0 = g.py0[t], py1 = g.py1[t];
    if (px0 > px1 || py0 > py1) return;
    Stats& st = s.stats;
    if (hide && hidden(px0, px1, py0, py1, g.zlo[t])) {
        ++st.triangles_hidden;
        return;
    }
    if (pattern.count > 1) return triangle_samples(g, t);
    if (by_rows && (stamps<8>(g, t) || stamps<4>(g, t))) return;
    const int T = c.fb.tile_size();
    const int32_t half = subpixel / 2;
    int64_t X[3], Y[3], A[3], B[3], bias[3], lo[3], hi[3];
    const bool narrow = g.narrow[t];
    for (int i = 0; i < 3; ++i) {
        X[i] = g.X[i][t], Y[i] = g.Y[i][t], A[i] = g.A[i][t], B[i] = g.B[i][t], bias[i] = g.bias[i][t];
        const int64_t a = A[i] * subpixel, b = B[i] * subpixel;
        // The smallest and largest offset over the block: whole-block accept and reject.
        lo[i] = std::min<int64_t>(0, 3 * a) + std::min<int64_t>(0, 3 * b) - bias[i];
        hi[i] = std::max<int64_t>(0, 3 * a) + std::max<int64_t>(0, 3 * b) - bias[i];
    }
    // Each lane's offset from the block's first lane, per edge, in int32 (all but huge triangles,
    // whose blocks take the offsets in int64 as they go: lanes 0-7, 8-15). In wrapping unsigned
    // arithmetic (the same instructions and bits): a huge triangle's offsets overflow int32, which
    // is undefined for signed vectors, and it never reads them.
    const auto wrap = [](int64_t v) { return uint32_t(int32_t(v)); };
    i32x8 off32[3][2];
    for (int i = 0; i < 3; ++i)
        for (int h = 0; h < 2; ++h)
            off32[i][h] = i32x8(wrap(A[i] * subpixel) * u32x8(lane_xi[h]) + wrap(B[i] * subpixel) * u32x8(lane_yi[h]));
    const SetupGroup::Column<double> pa{g.pa, t}, pb{g.pb, t}, pc{g.pc, t};
    const SetupGroup::Column<float> dlx{g.dlx, t}, dly{g.dly, t};
    const float z0 = g.z[0][t], z1 = g.z[1][t], z2 = g.z[2][t];
    const float zmin = std::min(c.depth_near, c.depth_far), zmax = std::max(c.depth_near, c.depth_far);

    Framebuffer& fb = c.fb;
    const bool less = c.func == DepthFunc::Less, write = c.depth_write;
    bool staged = false;  // this triangle has a segment among the staged lanes
    // Fragments of the 4x4 block at (bx, by) whose lanes `cov` are covered (the block inside the
    // tile): barycentrics, depth, the early depth test, then the lanes taken
    // staged with their segment.
    const auto emit = [&](int bx, int by, uint32_t cov) SMASH_INLINE_LAMBDA {
        st.fragments_covered += std::popcount(cov);
        alignas(64) float lam0[block_lanes], lam1[block_lanes], lam2[block_lanes], z[block_lanes];
        const double cx = bx + 0.5, cy = by + 0.5;  // the block's first pixel centre
        const float l0 = float(pa[0] * cx + pb[0] * cy + pc[0]), l1 = float(pa[1] * cx + pb[1] * cy + pc[1]),
                    l2 = float(pa[2] * cx + pb[2] * cy + pc[2]);
        for (int h = 0; h < 2; ++h) {
            const f32x8 m0 = l0 + dlx[0] * lane_xf[h] + dly[0] * lane_yf[h];
            const f32x8 m1 = l1 + dlx[1] * lane_xf[h] + dly[1] * lane_yf[h];
            const f32x8 m2 = l2 + dlx[2] * lane_xf[h] + dly[2] * lane_yf[h];
            // v0 + l1 (v1 - v0) + l2 (v2 - v0): the weights sum to 1 only up to rounding, so this
            // form keeps a constant exact (and a plane's depth where two vertices agree).
            // Clamped as std::min(std::max(.., zmin), zmax), NaN staying NaN.
            f32x8 zh = z0 + m1 * (z1 - z0) + m2 * (z2 - z0);
            zh = zh < zmin ? splat8(zmin) : zh;
            zh = zmax < zh ? splat8(zmax) : zh;
            store8(lam0 + 8 * h, m0), store8(lam1 + 8 * h, m1), store8(lam2 + 8 * h, m2), store8(z + 8 * h, zh);
        }
        if (early && test) {
            uint32_t pass = 0;
            float* const zrow = depth(bx, by);
            const size_t stride = target.depth_stride;
            // The whole block in vectors where it lies inside the buffer (blocks never straddle
            // tiles, so the lanes it rewrites unchanged are this thread's).
            if ((less || c.func == DepthFunc::LEqual) && bx + 3 < fb.width() && by + 3 < fb.height()) {
                f32x8 zv[2], zb[2];
                i32x8 passv[2];
                for (int h = 0; h < 2; ++h) {
                    zv[h] = load8(z + 8 * h), zb[h] = load_half_block(zrow + 2 * h * stride, stride);
                    passv[h] = (less ? zv[h] < zb[h] : zv[h] <= zb[h]) & lanes_of(cov >> (8 * h));
                }
                pass = negative_lanes(passv[0], passv[1]);
                for (int h = 0; write && h < 2; ++h)
                    if (pass >> (8 * h) & 0xffu) store_half_block(zrow + 2 * h * stride, stride, passv[h] ? zv[h] : zb[h]);
            } else for (uint32_t m = cov; m; m &= m - 1) {
                const int k = std::countr_zero(m);
                float* zb = zrow + size_t(ly[k]) * stride + lx[k];
                if (less ? z[k] < *zb : depth_pass(c.func, z[k], *zb)) {
                    pass |= 1u << k;
                    if (write) *zb = z[k];
                }
            }
            st.fragments_early_z_rejected += std::popcount(cov & ~pass);
            cov = pass;
            if (!cov) return;
        }
        ++st.blocks_shaded;

        // Which of the block's lanes go to the batch, and where.
        uint32_t take = 0xffffu;  // Blocks: all 16, uncovered ones masked
        if (packing == Packing::Lanes) {
            take = cov;
        } else if (packing == Packing::Quads) {  // whole quads: their helper lanes feed derivatives
            take = 0;
            for (int qd = 0; qd < 4; ++qd)
                if (cov & (0xfu << (4 * qd))) take |= 0xfu << (4 * qd);
        }
        make_room(g, t, std::popcount(take), staged);
        // The lanes taken, packed by permuting each half block (8 lanes stored, the stage
        // arrays' slack taking those past the last).
        const uint32_t block_pos = uint32_t(bx) | uint32_t(by) << 16;
        int n = s.nlanes;
        for (int h = 0; h < 2; ++h) {
            const uint32_t t8 = take >> (8 * h) & 0xffu;
            if (!t8) continue;
            stage8(n, t8, load8(lam0 + 8 * h), load8(lam1 + 8 * h), load8(lam2 + 8 * h), load8(z + 8 * h),
                   block_pos + lane_pos8[h]);
            n += std::popcount(t8);
        }
        // Coverage: every lane taken is covered, or (blocks, quads) the covered ones among them.
        if (take == cov) {
            set_few_bits(s.mask.data(), unsigned(s.nlanes), unsigned(n - s.nlanes));
            // The lane this one covers again is dropped (taken lanes are covered here), half a
            // block at a time (its pixels are distinct).
            if (overdraw) {
                int32_t* const own = s.owner.data() + (by - ty0) * T + (bx - tx0);
                int k = s.nlanes;
                for (int h = 0; h < 2; ++h) {
                    const uint32_t t8 = take >> (8 * h) & 0xffu;
                    int32_t* const rows = own + 2 * h * T;
                    store_half_block(rows, size_t(T), replace_owners(load_half_block(rows, size_t(T)), t8, k));
                    k += std::popcount(t8);
                }
            }
        } else {
            int k = s.nlanes;
            for (uint32_t m = take; m; m &= m - 1, ++k)
                if (cov >> std::countr_zero(m) & 1) s.mask[k / 32] |= 1u << (k % 32);
        }
        s.nlanes = n;
    };
    // The lanes of a block outside the triangle, from the edge values at its first lane.
    const auto outside_lanes = [&](const int64_t* e) SMASH_INLINE_LAMBDA {
        const int64_t e0 = e[0] - bias[0], e1 = e[1] - bias[1], e2 = e[2] - bias[2];
        uint32_t out = 0;
        if (narrow) {
            const auto clamp = [](int64_t v) { return int32_t(std::clamp(v, -narrow_edge, narrow_edge)); };
            const int32_t n0 = clamp(e0), n1 = clamp(e1), n2 = clamp(e2);
            out = negative_lanes((n0 + off32[0][0]) | (n1 + off32[1][0]) | (n2 + off32[2][0]),
                                 (n0 + off32[0][1]) | (n1 + off32[1][1]) | (n2 + off32[2][1]));
        } else {
            const int64_t ee[3] = {e0, e1, e2};
            for (int h = 0; h < 2; ++h) {
                i64x8 any{};
                for (int i = 0; i < 3; ++i)
                    for (int q = 0; q < 8; ++q)
                        any[q] |= ee[i] + A[i] * subpixel * lx[size_t(8 * h + q)] + B[i] * subpixel * ly[size_t(8 * h + q)];
                out |= negative_lanes(any) << (8 * h);
            }
        }
        return out;
    };
    const auto edges_at = [&](int x, int y, int64_t* e) SMASH_INLINE_LAMBDA {
        const int64_t sx = int64_t(x) * subpixel + half, sy = int64_t(y) * subpixel + half;
        for (int i = 0; i < 3; ++i) {
            const int j = (i + 1) % 3;
            e[i] = A[i] * (sx - X[j]) + B[i] * (sy - Y[j]);
        }
    };
    const int bx0 = g.bx0[t], by0 = g.by0[t];
    int64_t step[3];
    for (int i = 0; i < 3; ++i) step[i] = A[i] * 4 * subpixel;
    for (int by = by0; by <= py1; by += 4) {
        const uint32_t rows = span(rows_from, rows_upto, py0 - by, py1 - by);
        int64_t e[3];
        edges_at(bx0 - 4, by, e);
        for (int bx = bx0; bx <= px1; bx += 4) {
            ++st.blocks_tested;
            bool outside = false, inside = true;
            for (int i = 0; i < 3; ++i) {
                e[i] += step[i];
                outside |= e[i] + hi[i] < 0;
                inside &= e[i] + lo[i] >= 0;
            }
            if (outside) continue;
            uint32_t cov = rows & span(columns_from, columns_upto, px0 - bx, px1 - bx);
            if (!inside) cov &= ~outside_lanes(e);
            if (cov) emit(bx, by, cov);
        }
    }
}

// Multisampled (ContextOptions::samples 4 or 8): the block path with coverage per sample. Each
// 4x4 block's edge values at its first pixel centre, in the same fixed point, plus each sample's
// offset (the sample positions lie on the sub-pixel grid, so a sample's test is as exact as a
// centre's, with the same top-left rule: an edge two triangles share gives each sample to one).
// A block every sample of which is inside skips the per-sample tests. Then per pixel: the
// depth at each covered sample from the depth plane, tested (early) per sample; a fragment for
// each pixel with a sample left, shaded once at the centroid of the samples the triangle covers
// there: the pixel centre where it covers them all, else their mean (GLSL's centroid: the mean
// of points inside a convex triangle lies inside it, so attributes are never extrapolated past
// it). Not the centre wherever the centre is covered: the fragments sharing a pixel then weigh
// shading points whose mean is the pixel centre, exact for shading linear over the pixel, and
// the peer sphere's interior (pixels split by its own triangles' edges) came out at RMSE 2.4e-4
// against the 8x8-supersampled ideal instead of 4.7e-4 (1 sample: 3.3e-4). Its sample mask goes
// to the compositor.
void TileJob::triangle_samples(const SetupGroup& g, int t) {
    const int px0 = g.px0[t], px1 = g.px1[t], py0 = g.py0[t], py1 = g.py1[t];
    const int S = pattern.count;
    Stats& st = s.stats;
    const int32_t half = subpixel / 2;
    int64_t X[3], Y[3], A[3], B[3], bias[3], lo[3], hi[3], so[3][8];
    bool narrow = true;
    for (int i = 0; i < 3; ++i) {
        X[i] = g.X[i][t], Y[i] = g.Y[i][t], A[i] = g.A[i][t], B[i] = g.B[i][t], bias[i] = g.bias[i][t];
        const int64_t a = A[i] * subpixel, b = B[i] * subpixel;
        int64_t smin = INT64_MAX, smax = INT64_MIN;
        for (int k = 0; k < S; ++k) {
            so[i][k] = A[i] * pattern.dx[k] + B[i] * pattern.dy[k];
            smin = std::min(smin, so[i][k]), smax = std::max(smax, so[i][k]);
        }
        // The smallest and largest offset over the block's samples: whole-block accept and reject.
        lo[i] = std::min<int64_t>(0, 3 * a) + std::min<int64_t>(0, 3 * b) + smin - bias[i];
        hi[i] = std::max<int64_t>(0, 3 * a) + std::max<int64_t>(0, 3 * b) + smax - bias[i];
        // Lane plus sample offsets below 2^30 in int32: (3 + 1/2) subpixel (|A| + |B|) of them.
        narrow &= (std::abs(A[i]) + std::abs(B[i])) * 4 * subpixel < narrow_edge;
    }
    i32x8 off32[3][2] = {};
    int32_t so32[3][8] = {};
    if (narrow)
        for (int i = 0; i < 3; ++i) {
            for (int h = 0; h < 2; ++h)
                off32[i][h] = int32_t(A[i] * subpixel) * lane_xi[h] + int32_t(B[i] * subpixel) * lane_yi[h];
            for (int k = 0; k < S; ++k) so32[i][k] = int32_t(so[i][k]);
        }
    const SetupGroup::Column<double> pa{g.pa, t}, pb{g.pb, t}, pc{g.pc, t};
    const SetupGroup::Column<float> dlx{g.dlx, t}, dly{g.dly, t};
    const float z0 = g.z[0][t], z1 = g.z[1][t], z2 = g.z[2][t];
    const float zmin = std::min(c.depth_near, c.depth_far), zmax = std::max(c.depth_near, c.depth_far);
    const bool less = c.func == DepthFunc::Less, write = c.depth_write;
    float sox[8], soy[8];  // sample offsets in pixels (exact)
    for (int k = 0; k < S; ++k) sox[k] = float(pattern.dx[k]) / subpixel, soy[k] = float(pattern.dy[k]) / subpixel;
    // Sample k's depth over half h of the block at (bx, by): the block path's form (its
    // barycentrics at the block's first pixel, in double, plus the lanes' offsets in float), at
    // the sample's position instead of the centre.
    const auto sample_plane = [&](int bx, int by, int k, float& b1, float& b2) SMASH_INLINE_LAMBDA {
        const double cx = bx + 0.5 + double(sox[k]), cy = by + 0.5 + double(soy[k]);
        b1 = float(pa[1] * cx + pb[1] * cy + pc[1]), b2 = float(pa[2] * cx + pb[2] * cy + pc[2]);
    };
    const auto sample_z8 = [&](float b1, float b2, int h) SMASH_INLINE_LAMBDA {
        const f32x8 m1 = b1 + dlx[1] * lane_xf[h] + dly[1] * lane_yf[h];
        const f32x8 m2 = b2 + dlx[2] * lane_xf[h] + dly[2] * lane_yf[h];
        f32x8 z = z0 + m1 * (z1 - z0) + m2 * (z2 - z0);
        z = z < zmin ? splat8(zmin) : z;
        return zmax < z ? splat8(zmax) : z;
    };
    const int fw = c.fb.width(), fh = c.fb.height(), T = c.fb.tile_size();
    const size_t plane = target.sample_stride, row = plane * size_t(S);
    bool staged = false;  // this triangle has a segment among the staged lanes
    // The fragments of the block at (bx, by) whose lanes cover samples cs[k] (lanes `any`): the
    // early depth test per sample, then the lanes staged with their samples (half a block at a
    // time, as the block path).
    const int32_t all = (1 << S) - 1;
    const auto emit_samples = [&](int bx, int by, const uint32_t* cs, uint32_t any) SMASH_INLINE_LAMBDA {
        // Per half block: each lane's covered samples (bit k), then those left after early z.
        i32x8 covered[2] = {}, live[2];
        for (int k = 0; k < S; ++k)
            for (int h = 0; h < 2; ++h) covered[h] |= lanes_of(cs[k] >> (8 * h)) & (1 << k);
        live[0] = covered[0], live[1] = covered[1];
        if (early && test) {
            float* const zb0 = target.sample_depth + target.sample_at(bx - tx0, by - ty0, 0, S);
            const bool vec = (less || c.func == DepthFunc::LEqual) && bx + 3 < fw && by + 3 < fh;
            for (int k = 0; k < S; ++k) {
                if (!cs[k]) continue;
                float b1, b2;
                sample_plane(bx, by, k, b1, b2);
                float* const zk = zb0 + size_t(k) * plane;
                for (int h = 0; h < 2; ++h) {
                    const uint32_t c8 = cs[k] >> (8 * h) & 0xffu;
                    if (!c8) continue;
                    const f32x8 z = sample_z8(b1, b2, h);
                    float* const zr = zk + size_t(2 * h) * row;
                    i32x8 pass;
                    if (vec) {
                        const f32x8 zb = load_half_block(zr, row);
                        pass = (less ? z < zb : z <= zb) & lanes_of(c8);
                        if (write && negative_lanes(pass)) store_half_block(zr, row, pass ? z : zb);
                    } else {
                        pass = i32x8{};
                        for (uint32_t m = c8; m; m &= m - 1) {
                            const int q = std::countr_zero(m);
                            float* const d = zr + size_t(lane_yi[h][q] - 2 * h) * row + size_t(lane_xi[h][q]);
                            if (less ? z[q] < *d : depth_pass(c.func, z[q], *d)) {
                                pass[q] = -1;
                                if (write) *d = z[q];
                            }
                        }
                    }
                    live[h] = pass ? live[h] : live[h] & ~(1 << k);
                }
            }
        }
        const uint32_t shade = negative_lanes(live[0] != 0, live[1] != 0);
        st.fragments_early_z_rejected += std::popcount(any & ~shade);
        if (!shade) return;
        ++st.blocks_shaded;
        uint32_t take = 0xffffu;  // Blocks: all 16
        if (packing == Packing::Lanes) {
            take = shade;
        } else if (packing == Packing::Quads) {
            take = 0;
            for (int qd = 0; qd < 4; ++qd)
                if (shade & (0xfu << (4 * qd))) take |= 0xfu << (4 * qd);
        }
        make_room(g, t, std::popcount(take), staged);
        // The shading point: the centroid of the covered samples (their mean offset: sums of
        // sixteenths, exact), which is the pixel centre where all are covered (the patterns'
        // mean), so those lanes take the centre's values as they are.
        const uint32_t whole = negative_lanes(covered[0] == all, covered[1] == all);
        const double cx = bx + 0.5, cy = by + 0.5;
        float l[3];
        for (int i = 0; i < 3; ++i) l[i] = float(pa[i] * cx + pb[i] * cy + pc[i]);
        const uint32_t block_pos = uint32_t(bx) | uint32_t(by) << 16;
        int n = s.nlanes;
        for (int h = 0; h < 2; ++h) {
            const uint32_t t8 = take >> (8 * h) & 0xffu;
            if (!t8) continue;
            f32x8 m[3];
            for (int i = 0; i < 3; ++i) m[i] = l[i] + dlx[i] * lane_xf[h] + dly[i] * lane_yf[h];
            if (const uint32_t off = (shade & ~whole) >> (8 * h) & 0xffu) {
                f32x8 sx{}, sy{}, count{};
                for (int k = 0; k < S; ++k) {
                    const i32x8 in = (covered[h] & (1 << k)) != 0;
                    sx += in ? splat8(sox[k]) : f32x8{}, sy += in ? splat8(soy[k]) : f32x8{};
                    count += in ? splat8(1.0f) : f32x8{};
                }
                const i32x8 moved = lanes_of(off);
                const f32x8 ox = sx / (moved ? count : splat8(1.0f)), oy = sy / (moved ? count : splat8(1.0f));
                for (int i = 0; i < 3; ++i) m[i] = moved ? m[i] + dlx[i] * ox + dly[i] * oy : m[i];
            }
            f32x8 z = z0 + m[1] * (z1 - z0) + m[2] * (z2 - z0);
            z = z < zmin ? splat8(zmin) : z;
            z = zmax < z ? splat8(zmax) : z;
            stage8(n, t8, m[0], m[1], m[2], z, block_pos + lane_pos8[h]);
            const i32x8 idx = compress_indices(t8);
            const i32x8 packed = __builtin_shuffle(live[h], idx);
            std::memcpy(s.smask.data() + n, &packed, sizeof packed);
            // Each sample's owner: the last staged lane writing it (taken lanes shade here).
            if (overdraw) {
                const i32x8 lane = n + lane_rank(t8);
                int32_t* const own = s.owner.data() + size_t(by + 2 * h - ty0) * size_t(S * T) + size_t(bx - tx0);
                for (int k = 0; k < S; ++k) {
                    int32_t* const rows = own + size_t(k) * size_t(T);
                    const i32x8 mine = lanes_of(t8) & ((live[h] & (1 << k)) != 0);
                    if (negative_lanes(mine))
                        store_half_block(rows, size_t(S * T), mine ? lane : load_half_block(rows, size_t(S * T)));
                }
            }
            n += std::popcount(t8);
        }
        // Mask bits: the taken lanes that shade (helper lanes of quads and blocks have none).
        if (take == shade) {
            set_few_bits(s.mask.data(), unsigned(s.nlanes), unsigned(n - s.nlanes));
        } else {
            int k = s.nlanes;
            for (uint32_t mm = take; mm; mm &= mm - 1, ++k)
                if (shade >> std::countr_zero(mm) & 1) s.mask[size_t(k) / 32] |= 1u << (k % 32);
        }
        // Depth tested after shading: each staged lane's depth at its samples.
        if (!early) {
            int k = s.nlanes;
            for (uint32_t mm = take; mm; mm &= mm - 1, ++k) {
                const int q = std::countr_zero(mm);
                for (int ks = 0; ks < S; ++ks) {
                    float b1, b2;
                    sample_plane(bx, by, ks, b1, b2);
                    s.sz[size_t(k) * size_t(S) + size_t(ks)] = sample_z8(b1, b2, q / 8)[q % 8];
                }
            }
        }
        s.nlanes = n;
    };
    const int bx0 = g.bx0[t], by0 = g.by0[t];
    for (int by = by0; by <= py1; by += 4) {
        const uint32_t rows = span(rows_from, rows_upto, py0 - by, py1 - by);
        for (int bx = bx0; bx <= px1; bx += 4) {
            ++st.blocks_tested;
            int64_t e[3];
            bool outside = false, inside = true;
            {
                const int64_t sx = int64_t(bx) * subpixel + half, sy = int64_t(by) * subpixel + half;
                for (int i = 0; i < 3; ++i) {
                    const int j = (i + 1) % 3;
                    e[i] = A[i] * (sx - X[j]) + B[i] * (sy - Y[j]);
                    outside |= e[i] + hi[i] < 0;
                    inside &= e[i] + lo[i] >= 0;
                }
            }
            if (outside) continue;
            const uint32_t box = rows & span(columns_from, columns_upto, px0 - bx, px1 - bx);
            if (!box) continue;
            // Lanes covering each sample.
            uint32_t cs[8], any = box;
            if (inside) {
                ++st.blocks_all_samples;
                for (int k = 0; k < S; ++k) cs[k] = box;
            } else if (narrow) {
                const auto clamp = [](int64_t v) { return int32_t(std::clamp(v, -narrow_edge, narrow_edge)); };
                const int32_t n0 = clamp(e[0] - bias[0]), n1 = clamp(e[1] - bias[1]), n2 = clamp(e[2] - bias[2]);
                any = 0;
                for (int k = 0; k < S; ++k) {
                    const int32_t m0 = n0 + so32[0][k], m1 = n1 + so32[1][k], m2 = n2 + so32[2][k];
                    cs[k] = box & ~negative_lanes((m0 + off32[0][0]) | (m1 + off32[1][0]) | (m2 + off32[2][0]),
                                                  (m0 + off32[0][1]) | (m1 + off32[1][1]) | (m2 + off32[2][1]));
                    any |= cs[k];
                }
            } else {  // huge triangles: int64 lane by lane
                any = 0;
                for (int k = 0; k < S; ++k) cs[k] = 0;
                for (uint32_t m = box; m; m &= m - 1) {
                    const int q = std::countr_zero(m);
                    int64_t v[3];
                    for (int i = 0; i < 3; ++i) v[i] = e[i] - bias[i] + A[i] * subpixel * lx[q] + B[i] * subpixel * ly[q];
                    for (int k = 0; k < S; ++k)
                        if (((v[0] + so[0][k]) | (v[1] + so[1][k]) | (v[2] + so[2][k])) >= 0) cs[k] |= 1u << q, any |= 1u << q;
                }
            }
            if (!any) continue;
            st.fragments_covered += std::popcount(any);
            emit_samples(bx, by, cs, any);
        }
    }
}

// Interpolation passes are 8 lanes (one AVX2 register, half an AVX-512 one): a triangle gives a
// batch about 5 lanes here, so wider passes would mostly compute lanes later ones overwrite.
constexpr int pass_lanes = 8;
static_assert(block_lanes % pass_lanes == 0 && sizeof(f32x8) == pass_lanes * sizeof(float));

// The perspective-correct weights and the interpolated words of stage lanes [a, b), all from one
// triangle, into batch lanes [a - base, b - base), in whole passes of pass_lanes (the arrays have a
// block of slack past their ends; later lanes overwrite it).
void TileJob::interpolate(const TriangleWeights& w, int a, int b, int base) {
    if (a >= b) return;
    const float* const lam0 = s.lam[0].data() + base;
    const float* const lam1 = s.lam[1].data() + base;
    const float* const lam2 = s.lam[2].data() + base;
    b -= base, a -= base;
    const int e = a + ((b - a + pass_lanes - 1) & ~(pass_lanes - 1));
    float* const g0 = s.g[0].data();
    float* const g1 = s.g[1].data();
    float* const g2 = s.g[2].data();
    float* const g3 = s.g[3].data();
    const float q0 = w.q[0], q1 = w.q[1], q2 = w.q[2];
    for (int i = a; i < e; i += pass_lanes) {
        const f32x8 f0 = load8(lam0 + i) * q0, f1 = load8(lam1 + i) * q1, f2 = load8(lam2 + i) * q2;
        const f32x8 den = f0 + f1 + f2;
        // No division by a non-positive sum: weights 0 there.
        const i32x8 inside = den > 0;
        const f32x8 r = inside ? 1.0f / (inside ? den : splat8(1.0f)) : f32x8{};
        store8(g0 + i, f0 * r), store8(g1 + i, f1 * r), store8(g2 + i, f2 * r), store8(g3 + i, r);
    }
    // The triangle's words 8 at a time (the vertex stores keep attr_slack floats past the last).
    // As for depth, a0 + g1 (a1 - a0) + g2 (a2 - a0) is exact where the word is constant over the
    // triangle; infinite words (inf - inf) take the weighted sum, which carries the infinity.
    const size_t na = l.interp.size();
    float* const ta0 = s.tri_a0.data();
    float* const td1 = s.tri_d1.data();
    float* const td2 = s.tri_d2.data();
    int32_t* const tfin = s.tri_finite.data();
    static_assert(attr_slack >= sizeof(f32x8) / sizeof(float) - 1, "a triangle's last 8 words stay readable");
    for (size_t j0 = 0; j0 < na; j0 += 8) {
        const f32x8 v0 = load8(w.attr[0] + j0), d1 = load8(w.attr[1] + j0) - v0, d2 = load8(w.attr[2] + j0) - v0;
        const i32x8 finite = (d1 - d1 == 0) & (d2 - d2 == 0);
        store8(ta0 + j0, v0), store8(td1 + j0, d1), store8(td2 + j0, d2);
        std::memcpy(tfin + j0, &finite, sizeof finite);
    }
    for (size_t j = 0; j < na; ++j) {
        const float a0 = ta0[j], d1 = td1[j], d2 = td2[j];
        float* const dst = interp_dst[j];
        if (tfin[j]) {
            for (int i = a; i < e; i += pass_lanes) store8(dst + i, a0 + load8(g1 + i) * d1 + load8(g2 + i) * d2);
        } else {
            const float a1 = w.attr[1][j], a2 = w.attr[2][j];
            for (int i = a; i < e; i += pass_lanes)
                store8(dst + i, load8(g0 + i) * a0 + load8(g1 + i) * a1 + load8(g2 + i) * a2);
        }
    }
    // Derivatives: dg_k = (df_k - g_k sum df) / sum f, so d(attr) = sum_k dg_k attr_k.
    for (size_t j = 0; j < l.derivatives.size(); ++j) {
        const Link::Derivative& d = l.derivatives[j];
        const float a0 = ta0[d.attr], d1 = td1[d.attr], d2 = td2[d.attr];
        const float* df = d.axis ? w.dfy : w.dfx;
        const float sd = df[0] + df[1] + df[2];
        float* const dst = deriv_dst[j];
        if (tfin[d.attr]) {
            // sum_k (df_k - g_k sd) r attr_k with attr_k - a0 (the weights' derivatives sum to 0)
            const float c1 = df[1] * d1 + df[2] * d2;
            for (int i = a; i < e; i += pass_lanes)
                store8(dst + i, (c1 - sd * (load8(g1 + i) * d1 + load8(g2 + i) * d2)) * load8(g3 + i));
        } else {
            const float a1 = w.attr[1][d.attr], a2 = w.attr[2][d.attr];
            const float c = df[0] * a0 + df[1] * a1 + df[2] * a2;
            for (int i = a; i < e; i += pass_lanes)
                store8(dst + i, (c - sd * (load8(g0 + i) * a0 + load8(g1 + i) * a1 + load8(g2 + i) * a2)) * load8(g3 + i));
        }
    }
}

}  // namespace

// The tile's triangles in submission order, set up 8 at a time, rasterized into the stage and
// flushed (raster_tile prepared the scratch buffers).
void rasterize(ContextImpl& c, const Link& l, int tile, size_t nchunks, ThreadScratch& s, int thread,
               const TileTarget& target) {
    Framebuffer& fb = c.fb;
    const int T = fb.tile_size();
    const int tx0 = (tile % fb.tiles_x()) * T, ty0 = (tile / fb.tiles_x()) * T;
    const int tx1 = std::min(tx0 + T, fb.width()) - 1, ty1 = std::min(ty0 + T, fb.height()) - 1;
    const Packing packing = !c.options.pack_fragments ? Packing::Blocks : l.quads ? Packing::Quads : Packing::Lanes;
    const CompositeState& cs = c.composite;
    // Depth is tested before shading where the shader passes depth and position through and no
    // fragment may be discarded after shading (the alpha test): a discarded one wrote no depth.
    const bool early = l.early_z && !cs.alpha_test;
    // Overdrawn lanes are dropped where lanes are packed singly, depth is tested early and a
    // fragment's colour does not depend on the pixel's (no blending); hidden triangles skipped
    // for Less and LEqual (the test loads 8 pixels of a row inside the tile).
    // Multisampled: the overdraw skip per sample (a lane is dropped once later lanes own all its
    // samples); no hidden-triangle skip (the depth buffer is per sample).
    const bool msaa = c.pattern.count > 1;
    const bool overdraw = c.options.skip_overdraw && early && packing == Packing::Lanes && !cs.blend.enabled;
    const bool hide = !msaa && c.options.skip_hidden && early && c.depth_test &&
                      (c.func == DepthFunc::Less || c.func == DepthFunc::LEqual) && tx1 - tx0 + 1 >= 8;
    // The scissor rectangle inside the tile (empty rectangles give x0 > x1: nothing covered).
    int sx0 = tx0, sy0 = ty0, sx1 = tx1, sy1 = ty1;
    if (cs.scissor) {
        const int* r = cs.scissor_rect;
        sx0 = std::max(sx0, r[0]), sy0 = std::max(sy0, r[1]);
        sx1 = std::min<int64_t>(sx1, int64_t(r[0]) + r[2] - 1), sy1 = std::min<int64_t>(sy1, int64_t(r[1]) + r[3] - 1);
    }
    const float* constants = c.unit_copies[c.options.vertex_units][thread]->constants().data();
    TileJob job{c, l, s, constants,
                std::max(sx0, std::max(c.vp[0], 0)), std::max(sy0, std::max(c.vp[1], 0)),
                std::min(sx1, c.vp[0] + c.vp[2] - 1), std::min(sy1, c.vp[1] + c.vp[3] - 1),
                tx0, ty0, tx1, ty1, early, c.depth_test, packing, overdraw, hide,
                !msaa && packing == Packing::Lanes && early && c.depth_test &&
                    (c.func == DepthFunc::Less || c.func == DepthFunc::LEqual),
                s.interp_dst.data(), s.deriv_dst.data(), target,
                Compositor{cs, target, tx0, ty0, tx1, ty1, sx0, sy0, sx1, sy1, c.func, !early && c.depth_test,
                           c.depth_write, c.pattern.count},
                c.pattern};
    SetupGroup group;
    for (size_t i = 0; i < nchunks; ++i) {
        const Chunk& ch = *c.chunks[i];
        const auto& bin = ch.bins[tile];
        for (size_t t0 = 0; t0 < bin.size(); t0 += 8) {
            const int n = int(std::min<size_t>(8, bin.size() - t0));
            job.setup(ch, bin.data() + t0, n, group);
            for (int t = 0; t < n; ++t) job.triangle(group, t);
        }
    }
    job.flush();
}
