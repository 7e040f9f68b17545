// Internal: the state a Context holds and the data its draw phases pass along (vertex store,
// triangle chunks with per-tile bins, per-thread scratch). Persistent across frames: buffers only
// grow, so a steady scene allocates (and page-faults) nothing per frame.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <deque>
#include <map>
#include <memory>
#include <memory_resource>
#include <span>
#include <vector>

#if defined(__SSE__)
#include <immintrin.h>
#endif

#include "compositor.hpp"
#include "smash/error.hpp"
#include "smash/huge_pages.hpp"
#include "smash/pipeline/context.hpp"
#include "thread_pool.hpp"

namespace smash::pipeline::detail {

// Vertex classification against the view volume (bits 0-5), the guard band or w > 0 (6), and
// finiteness (7).
enum : uint8_t {
    oc_left = 1,
    oc_right = 2,
    oc_bottom = 4,
    oc_top = 8,
    oc_near = 16,
    oc_far = 32,
    oc_guard = 64,
    oc_nonfinite = 128,
};
inline constexpr uint8_t oc_outside = 63;                        // a plane of the view volume
inline constexpr uint8_t oc_clip = oc_near | oc_far | oc_guard;  // needs clipping before setup

inline constexpr int subpixel_bits = 8;
inline constexpr int subpixel = 1 << subpixel_bits;
// Window coordinates stay within +-guard_pixels (fixed point 2^27): edge functions then need at
// most 2^57, inside int64.
inline constexpr float guard_pixels = 524288.0f;
inline constexpr float min_w = 1e-30f;  // clip plane w >= min_w keeps 1/w finite

// Viewport and depth-range transform, and the guard band in normalised device units.
struct WindowTransform {
    float hw, cx, hh, cy, zs, zc;  // x_w = x_ndc*hw + cx, ...
    float gx, gy;                  // guard band: |x| <= gx*w, |y| <= gy*w
    float zmin, zmax;              // depth clamp (the depth range)
};

// A vertex after the viewport transform, as the rasterizer reads it.
struct Window {
    int32_t fx, fy;  // window coordinates, 8 sub-pixel bits: coverage
    float x, y;      // the same before snapping: interpolation
    float z, oow;    // window depth, 1/w
};
static_assert(sizeof(Window) == 24, "the rasterizer transposes Windows as 8 words from each");

// Round half to even, |v| < 2^31 (lrintf in the default rounding mode, inlined: GCC calls libm's
// lrintf otherwise).
inline int32_t round_to_int(float v) {
#if defined(__SSE__)
    return _mm_cvtss_si32(_mm_set_ss(v));
#else
    return int32_t(__builtin_lrintf(v));
#endif
}

// The one viewport transform every vertex takes (shared and clip-made vertices alike, so that
// shared edges snap identically: watertightness).
inline Window to_window(const WindowTransform& t, float x, float y, float z, float w) {
    const float oow = 1.0f / w;
    float xw = x * oow * t.hw + t.cx, yw = y * oow * t.hh + t.cy;
    xw = xw < -guard_pixels ? -guard_pixels : xw > guard_pixels ? guard_pixels : xw;
    yw = yw < -guard_pixels ? -guard_pixels : yw > guard_pixels ? guard_pixels : yw;
    Window v;
    v.fx = round_to_int(xw * float(subpixel));  // round half to even: deterministic snapping
    v.fy = round_to_int(yw * float(subpixel));
    v.x = xw, v.y = yw;
    v.z = z * oow * t.zs + t.zc;
    v.oow = oow;
    return v;
}

inline uint8_t outcode(const WindowTransform& t, float x, float y, float z, float w) {
    if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && std::isfinite(w))) return oc_nonfinite;
    uint8_t c = 0;
    if (x < -w) c |= oc_left;
    if (x > w) c |= oc_right;
    if (y < -w) c |= oc_bottom;
    if (y > w) c |= oc_top;
    if (z < -w) c |= oc_near;
    if (z > w) c |= oc_far;
    if (w < min_w || std::fabs(x) > t.gx * w || std::fabs(y) > t.gy * w) c |= oc_guard;
    return c;
}

// A (vertex units, fragment unit) combination, compiled and analysed once.
struct Link {
    std::vector<SmShader> shaders;             // vertex units in order, then the fragment shader
    std::vector<ShaderKernel> vertex_kernels;  // the last one without the outputs nobody reads
    std::shared_ptr<ShaderKernel> fragment;
    int vertex_in_words = 0;      // unit 0's inputs
    int vertex_out_words = 0;     // the last unit's outputs as run (unread ones dropped); position last
    int interp_words = 0;         // the shader's vertex outputs minus the position = fragment inputs
                                  // before depth
    std::vector<int> interp;      // the fragment input words the fragment shader reads
    std::vector<int> interp_src;  // for each, its word in the vertex store
    int depth_in = 0, pos_in = 0;
    int color_out = 0, color_width = 3, depth_out = -1, pos_out = -1;
    bool early_z = false;  // depth (and position) pass through unchanged
    bool quads = false;    // the fragment shader takes screen-space derivatives: keep 2x2 quads
    // Fragment input words that hold analytic derivatives (ir::analytic_derivatives): word `word`
    // is d/dx (axis 0) or d/dy of the interpolated attribute Link::interp[attr].
    struct Derivative {
        int word, attr, axis;
    };
    std::vector<Derivative> derivatives;
    bool pos_passthrough = true;
    int skipped_words = 0;  // vertex output words not computed and not interpolated
};

// Readable floats after the last vertex's words in VertexStore::attrs and ClipStore::attrs: the
// rasterizer loads a triangle's words 8 at a time.
inline constexpr size_t attr_slack = 8;

// Vertices of one draw after the vertex units: the last unit's output words (SoA) and the
// window-space data the rasterizer needs.
struct VertexStore {
    size_t count = 0, capacity = 0;
    // Four arrays in one fresh mapping (smash::FreshArray: huge pages, zero until written), grown
    // only: a 100 000-triangle mesh's ~6 MB cost its first frame 20 ms of 4 KiB page faults. The
    // units' other outputs stay in the thread's scratch, the batch's (vertex_stage.cpp).
    std::span<float> data;   // clip-space position: component q of vertex i at data[q * capacity + i]
    std::span<float> attrs;  // the words the fragment shader reads, Link::interp order, AoS:
                             // one triangle's gather touches 3 short runs, not 3 x n arrays;
                             // attr_slack floats past the last vertex
    std::span<Window> win;   // one Window of slack past the last
    std::span<uint8_t> code;
    FreshArray<std::byte> memory;
    float* position(int q) { return data.data() + size_t(q) * capacity; }
    const float* position(int q) const { return data.data() + size_t(q) * capacity; }
    void prepare(size_t n, int nattrs);  // grows only
};

// Vertices that clipping made, per chunk: window data and the interpolated words (AoS).
struct ClipStore {
    std::vector<Window> win;   // one Window of slack past the last once set up
    std::vector<float> attrs;  // Link::interp.size() floats per vertex (attr_slack more once set up)
    void clear() { win.clear(), attrs.clear(); }
};

inline constexpr uint32_t clip_ref = 0x80000000u;  // a vertex reference into the chunk's ClipStore

struct Tri {
    uint32_t v[3];  // counter-clockwise in window coordinates
};

// A bin entry names a triangle of the draw's index list by its number in the draw (its vertices
// are read back from the list, which nothing writes: set-up stores 8 bytes per triangle and tile
// with the floor below, and the lines it stores are the ones the rasterizing threads then read
// from another core's cache), with bin_swapped where its last two vertices trade places to run
// counter-clockwise; or, with bin_listed, its index in the chunk's tris (clipped triangles, strips, fans and draws
// without indices), kept counter-clockwise there, with bin_swapped where they were not.
inline constexpr uint32_t bin_listed = 1u << 31, bin_swapped = 1u << 30, bin_number = bin_swapped - 1;
// A bin's element: the entry, and the triangle's depth floor in the tile (depth_floor.hpp): the
// rasterizer skips a triangle whose regions' depths are all nearer than it before reading a vertex.
struct Binned {
    uint32_t entry, floor;
};

// A run of triangles in submission order, set up and binned by one thread. Its triangles and bins
// live in the slice of the context's chunk memory it is made with (huge pages; see ContextImpl::new_chunk): a
// first frame's ~50 chunks of small growing vectors took ~500 4 KiB page faults from the heap, 5-6
// ms on the VMs smash is measured on. The containers keep their capacity across frames, so the
// monotonic resource stops allocating once a scene's draws have been seen; what outgrows the
// slice comes from the heap.
struct Chunk {
    Chunk(std::span<std::byte> room, int tiles) : memory(room.data(), room.size()), bins(size_t(tiles), &memory) {}
    std::pmr::monotonic_buffer_resource memory;       // first: the containers below allocate from it
    std::pmr::vector<Tri> tris{&memory};              // the bin_listed triangles
    std::pmr::vector<std::pmr::vector<Binned>> bins;  // per tile: bin entries, in order
    std::pmr::vector<uint32_t> used_tiles{&memory};
    ClipStore clip;
    Stats stats;
    // Clipping scratch: polygon vertices (x, y, z, w in double) and their attributes.
    std::vector<double> poly_pos[2];
    std::vector<float> poly_attr[2];
};

inline constexpr int block_lanes = 16;  // a 4x4 pixel block
// Lane k of a block is pixel (lane_x(k), lane_y(k)): quad-major, lanes 4q..4q+3 the 2x2 quad q
// with x fastest, the layout the kernels' screen-space derivatives (ddx, ddy) expect.
inline constexpr int lane_x(int k) { return ((k >> 2) & 1) * 2 + (k & 1); }
inline constexpr int lane_y(int k) { return ((k >> 3) & 1) * 2 + ((k >> 1) & 1); }
// Lanes per fragment kernel call (measured: 1024 beats 256 on the Phong sphere).
inline constexpr int batch_lanes = 1024;
// Fragments staged before shading: a tile's fragments wait here until it is full or the tile
// ends, so that one a later fragment of the tile covers again is not shaded at all (see
// ThreadScratch). Whole kernel batches.
inline constexpr int stage_lanes = 8 * batch_lanes;
inline constexpr int32_t no_lane = stage_lanes;  // ThreadScratch::owner of a pixel no staged lane covers

// Where a tile's rasterizer reads and writes depth and colour: the tile's first pixel and the
// floats from one row to the next (the framebuffer itself, or the thread's tile buffers); when
// multisampled, sample 0 of the tile's first pixel and the pixels from one row to the next (as
// Framebuffer::sample_depth and sample_color: depth a row per sample, colour a pixel's samples
// side by side).
struct TileTarget {
    float* depth;
    size_t depth_stride;
    float* color;
    size_t color_stride;
    float* sample_depth = nullptr;
    float* sample_color = nullptr;  // 4 floats per sample
    size_t sample_stride = 0;       // the framebuffer's width
    bool cleared = false;           // it holds the clear values alone (a tile's first draw after a clear)
    // Sample k's depth of pixel (x, y) of the tile, from its first pixel (dx, dy).
    size_t sample_at(int dx, int dy, int k, int samples) const {
        return (size_t(dy) * size_t(samples) + size_t(k)) * sample_stride + size_t(dx);
    }
    // Its colour, 4 floats from here.
    float* sample_rgba(int dx, int dy, int k, int samples) const {
        return sample_color + 4 * ((size_t(dy) * sample_stride + size_t(dx)) * size_t(samples) + size_t(k));
    }
};

// Multisampling's sample positions: the standard sample locations of Vulkan and D3D, which those
// APIs give in sixteenths of a pixel from its upper-left corner with y down, here as sub-pixel
// offsets from the pixel centre with y up (smash's window y), so that the displayed picture is
// theirs. 4x: (0.375, 0.125) (0.875, 0.375) (0.125, 0.625) (0.625, 0.875); 8x: (0.5625, 0.3125)
// (0.4375, 0.6875) (0.8125, 0.5625) (0.3125, 0.1875) (0.1875, 0.8125) (0.0625, 0.4375)
// (0.6875, 0.9375) (0.9375, 0.0625). Every one lies on the 8-bit sub-pixel grid, so coverage
// at a sample is as exact as at a centre.
struct SamplePattern {
    int count = 1;
    int32_t dx[8] = {}, dy[8] = {};  // sub-pixel units (1/256 pixel) from the pixel centre, y up
    int32_t reach = 0;               // the largest |dx| or |dy|: how far past a centre a sample lies
};
inline SamplePattern sample_pattern(int samples) {
    static constexpr int8_t x4[4] = {6, 14, 2, 10}, y4[4] = {2, 6, 10, 14};
    static constexpr int8_t x8[8] = {9, 7, 13, 5, 3, 1, 11, 15}, y8[8] = {5, 11, 9, 3, 13, 7, 15, 1};
    SamplePattern p;
    p.count = samples;
    if (samples == 1) return p;
    const int8_t* xs = samples == 4 ? x4 : x8;
    const int8_t* ys = samples == 4 ? y4 : y8;
    for (int k = 0; k < samples; ++k) {
        p.dx[k] = (xs[k] - 8) * 16, p.dy[k] = (8 - ys[k]) * 16;
        p.reach = std::max(p.reach, std::max(std::abs(p.dx[k]), std::abs(p.dy[k])));
    }
    return p;
}

// What interpolation needs of one triangle.
struct TriangleWeights {
    const float* attr[3];  // its vertices' interpolated words (Link::interp order)
    float q[3];            // 1/w scaled
    float dfx[3], dfy[3];  // d(lambda_k q_k)/dx, /dy
};

struct ScratchPlan;  // what ThreadScratch reserves up front (below)

// Per-thread staged fragments and counters. Stage lane n is the pixel its position word holds;
// mask bit n says whether it is a real fragment (or a helper lane of a 2x2 quad, or a block's
// uncovered lane). Fragments are staged with their barycentrics and depth, by runs of one
// triangle (segments); a flush drops the lanes a later staged fragment overwrites (where
// that is exact: early depth, lanes packed), interpolates the rest a kernel batch at a time,
// shades and composites them.
//
// The large buffers live in one fresh huge-page mapping per thread (`arena`), reserved to their
// maxima when the context is made (scratch_plan), so that a first draw takes one 2 MiB fault for
// them instead of ~150 4 KiB faults (13 us each on the VMs smash is measured on) and nothing grows
// (and copies itself) inside the rasterizer. What outgrows the plan (more kernel words than
// planned, a vertex stage wider than planned) comes from the heap, as before.
struct ThreadScratch {
    ThreadScratch(int tile_size, int samples);
    explicit ThreadScratch(const ScratchPlan& plan);
    ThreadScratch(const ThreadScratch&) = delete;
    ThreadScratch& operator=(const ThreadScratch&) = delete;

    FreshArray<std::byte> arena;
    std::pmr::monotonic_buffer_resource memory;  // on the arena: the buffers below allocate from it
    template <class T>
    using Buffer = std::pmr::vector<T>;

    Buffer<Buffer<float>> in{&memory}, out{&memory};  // SoA words of the fragment kernel, batch_lanes each
    Buffer<float> zeros{&memory};                     // input words nobody reads
    std::vector<const float*> in_ptr;
    std::vector<float*> out_ptr, interp_dst, deriv_dst;
    // Staged lanes: barycentrics, depth, position (packed u16 pairs), a block of slack past
    // stage_lanes (blocks are stored 8 lanes at a time).
    std::array<Buffer<float>, 3> lam{Buffer<float>(&memory), Buffer<float>(&memory), Buffer<float>(&memory)};
    Buffer<float> z{&memory};
    Buffer<uint32_t> pos{&memory};
    std::array<uint32_t, stage_lanes / 32 + 1> mask{};  // a word past the stage (bits are set two words at a time)
    // Multisampled: each staged lane's samples (bit k: sample k) it writes, and, where depth is
    // tested after shading, its depth at each sample (samples per lane).
    Buffer<uint32_t> smask{&memory};
    Buffer<float> sz{&memory};
    struct Segment {
        TriangleWeights w;
        int begin;  // its first stage lane; it ends where the next begins (or at nlanes)
        // Front faces first: the triangle's submission number in the tile, or -1 for a back face
        // rasterized after the front ones.
        int32_t order;
    };
    // At most one per staged lane (each has a lane; and one more): allocated whole, so that
    // staging has no reallocating call (whose spills GCC hoisted into the rasterizer's loops).
    Buffer<Segment> segments{&memory};
    int nsegments = 0;
    int nlanes = 0;
    Buffer<int32_t> owner{&memory};  // per pixel of the tile: the stage lane covering it, or no_lane
    // Front faces first (ContextOptions::front_first): per pixel of the tile, Segment::order of
    // the fragment that wrote its depth before the stage was last flushed inside the tile, or -1.
    Buffer<int32_t> writer{&memory};
    // A tile's depth and colour while it is rasterized after a clear of both (rows of tile_size
    // pixels): contiguous, so the tile stays in the cache without its rows competing for sets,
    // and the framebuffer is written once, at the end, by streaming stores.
    Buffer<float> tile_depth{&memory}, tile_color{&memory};
    // Per batch lane of one pass: the perspective weights g0..g2 and 1 / sum(lambda_k q_k).
    std::array<std::array<float, batch_lanes + block_lanes>, 4> g{};
    // The triangle being interpolated, per word: vertex 0's value, the differences to vertices 1
    // and 2, and whether both are finite (-1) or not (0); rounded up to 8 words.
    std::vector<float> tri_a0, tri_d1, tri_d2;
    std::vector<int32_t> tri_finite;
    // Vertex stage: SoA inputs and outputs of chained units, and the last unit's outputs but the
    // position (rows vertex_row apart).
    Buffer<float> vin{&memory}, vmid{&memory}, vout{&memory};
    std::vector<const float*> vsrc, vin_ptr;  // the row of each interpolated word (a batch),
    std::vector<float*> vout_ptr;             // the units' input and output words
    Stats stats;
};

inline constexpr size_t vertex_batch = 1024;  // vertices per vertex-unit call (vertex_stage.cpp)
// Floats from one word's row of a batch to the next in the vertex stage's scratch: 16 past the
// batch, so that rows do not lie a multiple of 4 KiB apart (a vertex's words, stored or loaded
// one after another, would alias in the store buffer).
inline constexpr size_t vertex_row = vertex_batch + 16;

// What ThreadScratch reserves up front: the stage and the tile buffers at their sizes, room for
// this many fragment kernel words (inputs and outputs together) and vertex input words of a batch.
struct ScratchPlan {
    static constexpr int kernel_words = 64, vertex_words = 32;
    size_t stage = 0, segments = 0, pixels = 0, sample_lanes = 0, sample_depths = 0, bytes = 0;
};
inline ScratchPlan scratch_plan(int tile_size, int samples) {
    ScratchPlan p;
    p.stage = stage_lanes + block_lanes;
    p.segments = stage_lanes + 1;
    p.pixels = size_t(tile_size) * size_t(tile_size) * size_t(samples);
    p.sample_lanes = samples > 1 ? p.stage : 0;
    p.sample_depths = p.sample_lanes * size_t(samples);
    const size_t word = (batch_lanes + block_lanes) * sizeof(float);
    // Each buffer rounded up to 64 bytes (the resource's alignment padding), plus a page of slack.
    const auto room = [](size_t bytes) { return (bytes + 63) & ~size_t(63); };
    p.bytes = 5 * room(p.stage * sizeof(float)) + room(p.segments * sizeof(ThreadScratch::Segment)) +
              2 * room(p.pixels * sizeof(int32_t)) + room(p.pixels * sizeof(float)) +
              room(4 * p.pixels * sizeof(float)) + room(p.sample_lanes * sizeof(uint32_t)) +
              room(p.sample_depths * sizeof(float)) + size_t(ScratchPlan::kernel_words + 1) * room(word) +
              2 * room(ScratchPlan::kernel_words * sizeof(ThreadScratch::Buffer<float>)) +
              2 * room(ScratchPlan::vertex_words * vertex_row * sizeof(float)) + 4096;
    return p;
}

inline ThreadScratch::ThreadScratch(int tile_size, int samples) : ThreadScratch(scratch_plan(tile_size, samples)) {}

inline ThreadScratch::ThreadScratch(const ScratchPlan& p) : arena(p.bytes), memory(arena.data(), arena.size()) {
    in.reserve(ScratchPlan::kernel_words), out.reserve(ScratchPlan::kernel_words);
    for (auto* v : {&lam[0], &lam[1], &lam[2], &z}) v->reserve(p.stage);
    pos.reserve(p.stage);
    segments.resize(p.segments);
    owner.reserve(p.pixels), writer.reserve(p.pixels);
    tile_depth.reserve(p.pixels), tile_color.reserve(4 * p.pixels);
    smask.reserve(p.sample_lanes), sz.reserve(p.sample_depths);
    vin.reserve(ScratchPlan::vertex_words * vertex_row), vout.reserve(ScratchPlan::vertex_words * vertex_row);
}

// Where one vertex-shader input comes from: `size` floats per vertex (`pack`: two floats packed
// into one Param2us word on the way in), `vertices` of them (unknown_length: the caller's word).
struct Source {
    static constexpr size_t unknown_length = SIZE_MAX;
    const float* base = nullptr;  // vertex 0, component 0
    size_t stride = 0;            // floats from one vertex to the next
    int size = 0;
    bool pack = false;
    size_t vertices = unknown_length;
};

// A draw reaching past its vertex arrays (the C API's SM_INVALID_VALUE).
struct RangeError : Error {
    using Error::Error;
};

struct ContextImpl {
    ContextOptions options;
    Framebuffer fb;
    ThreadPool pool;
    Chain chain;
    ProgramTable programs;
    std::vector<ShadingUnit*> vertex_units;              // copy 0 of each vertex stage
    std::vector<std::vector<ShadingUnit*>> unit_copies;  // [depth][thread]
    std::vector<const void*> sent;                       // per depth: the shader state last sent down the chain
    std::vector<uint64_t> seen_binding;                  // per depth: the SmBindShader count last synced

    // Render state.
    int vp[4];
    float depth_near = 0, depth_far = 1;
    DepthFunc func = DepthFunc::Less;
    bool depth_test = false, depth_write = true;
    CullMode cull = CullMode::None;
    bool front_ccw = true;
    float clear_rgba[4] = {0, 0, 0, 0};
    float clear_z = 1;
    CompositeState composite;  // blending, colour mask, scissor
    SamplePattern pattern;     // ContextOptions::samples' sample positions
    // The windings (floor_ccw, floor_cw: depth_floor.hpp) whose bin entries carry depth floors
    // this draw, by which the rasterizer skips triangles below the depth buffer (set by draw()).
    // Where depth is tested before shading (by the fragment shader and the alpha test) with Less
    // or LEqual and hidden triangles are skipped, the triangles of a pass that meets depth to
    // skip by: both windings while a tile holds an earlier draw's depth, else the back faces
    // where both windings are drawn with front faces first (their pass follows the front faces').
    uint8_t floors = 0;

    // Immediate mode: vertex packets (header word, then the words), plus checked-mode progress.
    bool in_begin = false;
    Primitive mode = Primitive::Triangles;
    std::vector<uint32_t> immediate;
    std::vector<uint32_t> current;  // words of the vertex being built
    int current_params = 0;         // parameter calls since the last vertex
    size_t vertex_number = 0;
    SmShader begin_shader;  // the vertex shader bound at begin()

    std::vector<Source> arrays;  // per vertex-shader input
    // The arrays set since the last draw: checked mode refuses those beyond the shader's inputs,
    // and ignores arrays an earlier draw left (GL draws with them enabled and unread).
    std::vector<bool> arrays_fresh;
    size_t array_draws = 0;  // draw_arrays and draw_elements calls so far, to name one in errors

    // Per-draw data, kept across draws.
    std::map<std::vector<const void*>, std::unique_ptr<Link>> links;
    VertexStore verts;
    std::vector<FreshArray<std::byte>> chunk_memory;  // blocks of slices, one per chunk: before chunks,
    std::vector<std::unique_ptr<Chunk>> chunks;       // which live in it, so that it outlives them
    Chunk& new_chunk(int tiles);                      // appended to chunks
    std::deque<ThreadScratch> scratch;                // one per thread (not movable: its buffers point into it)
    std::vector<uint32_t> tile_order, tile_load;
    // The draw's index list and the index of its vertex 0 (bin entries that are not bin_listed).
    const uint32_t* draw_indices = nullptr;
    size_t draw_base = 0;
    // Where a bin entry's three vertex indices lie: in the chunk's tris, or in the index list.
    const uint32_t* triangle_indices(const Chunk& ch, uint32_t entry) const {
        return entry & bin_listed ? ch.tris[entry & bin_number].v : draw_indices + 3 * size_t(entry & bin_number);
    }
    // A bin entry's vertices.
    Tri triangle(const Chunk& ch, uint32_t entry) const {
        const uint32_t* p = triangle_indices(ch, entry);
        if (entry & bin_listed) return {{p[0], p[1], p[2]}};
        const uint32_t b = uint32_t(draw_base);
        return entry & bin_swapped ? Tri{{p[0] - b, p[2] - b, p[1] - b}} : Tri{{p[0] - b, p[1] - b, p[2] - b}};
    }
    Stats stats;
    PhaseTimes times;

    explicit ContextImpl(const ContextOptions& o);

    Link& link();  // syncs bound shaders down the chain, then links them
    void sync_programs();
    void send_program(int depth, const SmShader& shader);
    void draw(Primitive mode, const std::vector<Source>& src, size_t nverts, size_t base, int count,
              const uint32_t* indices);
};

// Milliseconds since t (the phase timings, PhaseTimes).
inline double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// The draw phases (vertex_stage.cpp, raster/binning.hpp, raster.cpp). shade_vertices returns its
// threads' busy milliseconds (ThreadPool::run).
double shade_vertices(ContextImpl& c, const Link& l, const std::vector<Source>& src, size_t n,
                      const WindowTransform& wt);
void raster_tile(ContextImpl& c, const Link& l, int tile, size_t nchunks, ThreadScratch& s, int thread);

}  // namespace smash::pipeline::detail
