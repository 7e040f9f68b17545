// A rendering context: the framebuffer, the render state, the chain of units and the thread pool,
// with the immediate-mode and vertex-array draw calls the C API (smash/sm.h) forwards to.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <string>

#include "smash/frontend/shader.hpp"
#include "smash/pipeline/blend.hpp"
#include "smash/pipeline/executor.hpp"
#include "smash/pipeline/exr.hpp"
#include "smash/pipeline/framebuffer.hpp"
#include "smash/pipeline/stats.hpp"
#include "smash/pipeline/unit.hpp"

namespace smash::pipeline {

enum class Primitive : uint8_t { Triangles, TriangleStrip, TriangleFan };
enum class DepthFunc : uint8_t { Never, Less, Equal, LEqual, Greater, NotEqual, GEqual, Always };
enum class CullMode : uint8_t { None, Back, Front, FrontAndBack };

struct ContextOptions {
    int width = 640, height = 480;
    int threads = 1;  // 0: one per hardware thread
    // The host's scheduler instead of smash's own threads (executor.hpp): with one, the context
    // starts no thread, `threads` is ignored and threads() is the executor's concurrency().
    std::shared_ptr<Executor> executor;
    bool checked = false;  // the paper's test mode; SMASH_CHECKED=1 in the environment turns it on too
    int vertex_units = 1;  // shading units before the rasterizer (depths 0 .. vertex_units-1);
                           // the fragment unit has depth vertex_units
    UnitCaps vertex_caps{4096, 4096, 1 << 20, false};  // vertex units have no texture units
    UnitCaps fragment_caps{};
    int tile_size = 64;  // pixels, a multiple of 4
    // The rasterizer emits 4x4 blocks with coverage masks; the fragment unit packs the covered
    // lanes densely (whole 2x2 quads when the shader takes derivatives) before each kernel call,
    // so that masked lanes are not shaded. false: shade whole blocks, masked lanes included.
    bool pack_fragments = true;
    // Screen-space derivatives of fragment inputs (texture coordinates for MIP levels) come from
    // the interpolation planes, exactly at each pixel centre, and lanes are packed singly. false,
    // or a derivative of something else (a noise, say): 2x2 quad differences with helper lanes.
    bool analytic_derivatives = true;
    // A tile's fragments are staged before shading, and one that a later fragment of the same
    // draw covers again is dropped unshaded (the compositor would overwrite it): exact wherever
    // depth is tested before shading and lanes are packed singly, and done only while blending
    // and the alpha test are off. false: shade every fragment that passes early z.
    bool skip_overdraw = true;
    // Depth tested before shading with Less or LEqual: a triangle whose bounding box in a tile is
    // nearer in the depth buffer everywhere than the triangle anywhere is skipped there unrasterized
    // (counted as triangles_hidden, its fragments neither covered nor rejected). false: every
    // triangle's fragments are tested one by one.
    bool skip_hidden = true;
    // Where both skips above apply and depth is written: each tile's front-facing triangles are
    // rasterized before its back-facing ones (a closed mesh's back faces then lie behind the
    // depth buffer and are skipped as hidden, instead of rasterized, staged and covered again).
    // The same bits as submission order: where a back face's fragment meets a front face's depth
    // exactly, the one submitted first wins (Less; the later with LEqual), as in order. false:
    // submission order.
    bool front_first = true;
    // How kernels with no cache entry are compiled when stages are linked: Auto draws at once with
    // quickly compiled kernels and swaps in the optimised ones between draws as they are ready
    // (the same results bit for bit); Quick or Full force one (benchmarks; SMASH_JIT_OPT too).
    jit::Optimization optimization = jit::Optimization::Auto;
    // SIMD lanes per kernel step: 16 (AVX-512), 8 (AVX2 with FMA) or 4 (SSE4.1); 0 picks the widest
    // the CPU runs. The accurate tier draws the same frame bit for bit at every width (README,
    // "Frames across SIMD widths"), so a farm of mixed CPUs may leave this at 0. SMASH_SIMD_WIDTH=4,
    // 8 or 16 in the environment forces a width for every context; a width the CPU lacks, or any
    // other value, makes the constructor throw smash::Error naming it and the widths that run.
    int simd_width = 0;
    // Samples per pixel: 1, or 4 or 8 for multisample antialiasing (MSAA) with the standard
    // sample positions of Vulkan and D3D. Coverage and depth are per sample (the same fixed-point
    // edge functions and top-left rule), the fragment shader runs once per pixel and triangle, at
    // the centroid of the samples it covers there (GLSL's `centroid`; the pixel centre where it
    // covers them all), the compositor (depth test, blending, colour mask) works per covered
    // sample, and each tile drawn is resolved into the framebuffer's pixels: colour by a box
    // filter (the mean of the samples), depth as the least of the samples' depths (the nearest
    // with Less). Another value throws smash::Error.
    int samples = 1;
};

namespace detail {
struct ContextImpl;
}

// Not thread-safe: one thread drives a context (it runs its own worker threads inside).
class Context {
public:
    explicit Context(const ContextOptions& options);
    ~Context();
    Context(const Context&) = delete;
    Context& operator=(const Context&) = delete;

    int width() const;
    int height() const;
    int threads() const;
    bool checked() const;
    int simd_width() const;  // lanes per kernel step, resolved (never 0)
    int samples() const;     // samples per pixel (ContextOptions::samples)

    // Render state (GL's meaning and defaults: viewport = framebuffer, depth range [0, 1], GL_LESS,
    // depth test off, culling off, front faces counter-clockwise).
    void viewport(int x, int y, int width, int height);
    void depth_range(float near_value, float far_value);
    std::array<float, 2> depth_range() const;  // near, far as set (clamped to [0, 1])
    void depth_func(DepthFunc f);
    void depth_test(bool on);
    void depth_write(bool on);
    void cull(CullMode m);
    void front_face_ccw(bool ccw);
    void clear_color(float r, float g, float b, float a);
    void clear_depth(float z);
    // Clears the whole framebuffer, or with the scissor test on only the rectangle, and of the
    // colour only the channels color_mask writes (GL's glClear).
    void clear(bool color, bool depth);

    // The compositor (GL's meaning and defaults: blending off, equations Add, factors One and
    // Zero, constant (0, 0, 0, 0), every channel written, scissor test off). Colour is
    // premultiplied by alpha, OpenEXR's convention: "over" is blend_func(One, OneMinusSrcAlpha).
    // A pixel's fragments are composited in the order they were drawn, for any thread count.
    // Arithmetic and special values: blend.hpp. A value outside an enum throws smash::Error.
    void blend(bool on);
    void blend_equation(BlendEquation color_and_alpha);
    void blend_equation(BlendEquation color, BlendEquation alpha);
    void blend_func(BlendFactor src, BlendFactor dst);  // colour and alpha
    void blend_func(BlendFactor src_color, BlendFactor dst_color, BlendFactor src_alpha, BlendFactor dst_alpha);
    void blend_color(float r, float g, float b, float a);  // the constant, not clamped
    const BlendState& blend_state() const;
    void color_mask(bool r, bool g, bool b, bool a);
    // Only pixels with x in [x, x + width) and y in [y, y + height) are drawn (and cleared) while
    // the scissor test is on. The rectangle may reach past the framebuffer; width and height
    // must be 0 .. 2^30 and |x|, |y| <= 2^30, else smash::Error.
    void scissor_test(bool on);
    void scissor(int x, int y, int width, int height);
    // The alpha test (GL's GL_ALPHA_TEST with glAlphaFunc(GL_GEQUAL, ref); off by default, ref
    // 0.5): a fragment is kept only where its alpha (1 for a 3-component colour) is >= ref; one
    // below it, or NaN, is discarded before the depth test and writes neither depth nor colour.
    // glTF's MASK materials. While it is on, depth is tested after shading. A NaN ref throws
    // smash::Error.
    void alpha_test(bool on);
    void alpha_ref(float ref);

    // Binds a shader (SmBindShader) and sends its program down the chain now, so that a unit's
    // capability error surfaces here. Shaders bound with SmBindShader directly load at the next draw.
    void bind(const SmShader& shader);

    // Immediate mode. Parameters accumulate into a vertex packet that vertex() completes with the
    // position; in checked mode each call is compared with the vertex shader's next input.
    void begin(Primitive mode);
    void param(const float* v, int n, ir::Semantic kind, const char* call);
    void vertex(const float* v, int n, const char* call);
    void end();
    bool in_begin() const;  // between begin() and end()

    // Vertex arrays: input `index` of the vertex shader reads `size` floats per vertex from
    // `vertices` vertices (stride_bytes apart, 0: tightly packed). A draw that reaches past an
    // array's last vertex (an index >= vertices, first + count > vertices) throws smash::Error
    // naming the draw, the position in the index list and the array's length, before any vertex
    // is read.
    void param_pointer(int index, int size, size_t stride_bytes, const float* data, size_t vertices);
    // The same for an array of unknown length (the older form): draws cannot check it, only that
    // they reach at most max_unchecked_vertices vertices (so that a stray index cannot make the
    // vertex store allocate gigabytes). Give the length instead wherever it is known.
    void param_pointer(int index, int size, size_t stride_bytes, const float* data);
    static constexpr size_t max_unchecked_vertices = size_t(1) << 24;
    void draw_arrays(Primitive mode, int first, int count);
    // Vertices are shaded once over the range of indices the list references.
    void draw_elements(Primitive mode, int count, const uint32_t* indices);

    // Resolves pending clears; draws are already complete when they return.
    void finish();
    const Framebuffer& framebuffer();  // finishes first
    void read_color(float* rgba);
    void read_depth(float* depth);
    void write_exr(const std::string& path, const ExrOptions& options = {});

    const Stats& stats() const;
    void reset_stats();
    // Where the draws (and finish's resolves) spent their time, by phase; from the context's
    // creation or the last reset_timings().
    const PhaseTimes& timings() const;
    void reset_timings();

    // The control path: vertex units, rasterizer, fragment unit, compositor.
    Chain& chain();
    ProgramTable& programs();

private:
    std::unique_ptr<detail::ContextImpl> impl_;
};

}  // namespace smash::pipeline
