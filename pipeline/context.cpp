// Context: render state, immediate mode and vertex arrays, forwarded into the draw phases.
#include "smash/pipeline/context.hpp"

#include <algorithm>
#include <bit>
#include <chrono>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string>
#include <thread>

#include "checked.hpp"
#include "context_impl.hpp"
#include "smash/env.hpp"
#include "smash/error.hpp"

namespace smash::pipeline {

namespace detail {

namespace {

int resolve_threads(int threads) {
    if (threads < 0) throw Error("context with " + std::to_string(threads) + " threads: use 1 or more (0: all)");
    if (threads == 0) threads = int(std::max(1u, std::thread::hardware_concurrency()));
    return std::min(threads, 256);
}

int executor_threads(const Executor& e) {
    const int n = e.concurrency();
    if (n < 1 || n > 1024)
        throw Error("ContextOptions::executor: concurrency() is " + std::to_string(n) +
                    "; an executor runs 1 to 1024 calls at once");
    return n;
}

std::string widths_this_cpu_runs() {
    std::string list;
    for (int w : {4, 8, 16})
        if (jit::width_supported(w)) list += (list.empty() ? "" : ", ") + std::to_string(w);
    return list;
}

// The lanes per kernel step: SMASH_SIMD_WIDTH when it is set (it forces every context), else the
// option; 0 is the widest the CPU runs. Anything but a width this CPU runs is an error.
int resolve_simd_width(int option) {
    int width = option;
    std::string source = "ContextOptions::simd_width = " + std::to_string(option);
    if (const char* env = std::getenv("SMASH_SIMD_WIDTH"); env && *env) {
        const std::string v = env;
        if (v != "4" && v != "8" && v != "16")
            throw Error("SMASH_SIMD_WIDTH='" + v + "' is not a SIMD width: use 4, 8 or 16 (lanes per kernel step; " +
                        "this CPU, " + jit::host_cpu() + ", runs " + widths_this_cpu_runs() +
                        "), or unset it for the widest");
        width = std::stoi(v);
        source = "SMASH_SIMD_WIDTH=" + v;
    } else if (option != 0 && option != 4 && option != 8 && option != 16) {
        throw Error(source + " is not a SIMD width: use 4, 8 or 16 (lanes per kernel step), or 0 for the widest");
    }
    if (width == 0) return jit::host_width();
    if (!jit::width_supported(width))
        throw Error(source + ": this CPU (" + jit::host_cpu() + ") cannot run " + std::to_string(width) +
                    " lanes a step (" +
                    (width == 16  ? "AVX-512F"
                     : width == 8 ? "AVX2 and FMA"
                                  : "SSE4.1") +
                    "); it runs " + widths_this_cpu_runs());
    return width;
}

ContextOptions resolved(ContextOptions o) {
    o.threads = o.executor ? executor_threads(*o.executor) : resolve_threads(o.threads);
    o.simd_width = resolve_simd_width(o.simd_width);
    if (env_switch("SMASH_CHECKED", false)) o.checked = true;
    if (o.samples != 1 && o.samples != 4 && o.samples != 8)
        throw Error("ContextOptions::samples = " + std::to_string(o.samples) +
                    ": use 1 (no multisampling), 4 or 8 (MSAA with the standard sample positions)");
    if (o.vertex_units < 1 || o.vertex_units > 254)
        throw Error("context with " + std::to_string(o.vertex_units) + " vertex units: use 1 to 254");
    return o;
}

}  // namespace

void VertexStore::prepare(size_t n, int nattrs) {
    const size_t attr_floats = n * size_t(nattrs) + attr_slack;
    if (n > capacity || attr_floats > attrs.size()) {
        capacity = std::max(n, capacity);
        const auto line = [](size_t bytes) { return (bytes + 63) / 64 * 64; };
        const size_t data_bytes = line(capacity * 4 * sizeof(float));
        const size_t attr_bytes = line(std::max(attr_floats, attrs.size()) * sizeof(float));
        const size_t win_bytes = line((capacity + 1) * sizeof(Window));  // the rasterizer loads 32 bytes from each
        memory = FreshArray<std::byte>(data_bytes + attr_bytes + win_bytes + capacity);
        std::byte* p = memory.data();
        data = {reinterpret_cast<float*>(p), data_bytes / sizeof(float)};
        attrs = {reinterpret_cast<float*>(p + data_bytes), attr_bytes / sizeof(float)};
        win = {reinterpret_cast<Window*>(p + data_bytes + attr_bytes), capacity + 1};
        code = {reinterpret_cast<uint8_t*>(p + data_bytes + attr_bytes + win_bytes), capacity};
    }
    count = n;
}

ContextImpl::ContextImpl(const ContextOptions& o)
    : options(resolved(o)), fb(options.width, options.height, options.tile_size, options.samples),
      pool(options.executor ? ThreadPool(options.executor, options.threads) : ThreadPool(options.threads)) {
    const int T = options.threads;
    for (int d = 0; d <= options.vertex_units; ++d) {
        const bool vertex = d < options.vertex_units;
        std::vector<std::unique_ptr<Unit>> copies;
        unit_copies.emplace_back();
        for (int t = 0; t < T; ++t) {
            auto u = std::make_unique<ShadingUnit>(
                (vertex ? "vertex unit " + std::to_string(d) : std::string("fragment unit")) + " (copy " +
                    std::to_string(t) + ")",
                vertex ? options.vertex_caps : options.fragment_caps, &programs);
            unit_copies.back().push_back(u.get());
            copies.push_back(std::move(u));
        }
        if (vertex) vertex_units.push_back(unit_copies.back()[0]);
        chain.add_stage(std::move(copies));
        if (d + 1 == options.vertex_units) {
            std::vector<std::unique_ptr<Unit>> rasterizers;
            for (int t = 0; t < T; ++t) rasterizers.push_back(std::make_unique<ForwardingUnit>("rasterizer"));
            chain.add_stage(std::move(rasterizers));
        }
    }
    std::vector<std::unique_ptr<Unit>> compositors;
    for (int t = 0; t < T; ++t) compositors.push_back(std::make_unique<ForwardingUnit>("compositor"));
    chain.add_stage(std::move(compositors));
    sent.assign(options.vertex_units + 1, nullptr);
    seen_binding.assign(options.vertex_units + 1, 0);
    for (int t = 0; t < T; ++t) scratch.emplace_back(options.tile_size, options.samples);
    vp[0] = vp[1] = 0, vp[2] = options.width, vp[3] = options.height;
    pattern = sample_pattern(options.samples);
    fb.clear(true, true, clear_rgba, clear_z);
}

}  // namespace detail

using detail::ContextImpl;

Context::Context(const ContextOptions& options) : impl_(std::make_unique<ContextImpl>(options)) {}
Context::~Context() = default;

int Context::width() const { return impl_->fb.width(); }
int Context::height() const { return impl_->fb.height(); }
int Context::threads() const { return impl_->options.threads; }
bool Context::checked() const { return impl_->options.checked; }
int Context::simd_width() const { return impl_->options.simd_width; }
int Context::samples() const { return impl_->options.samples; }

void Context::viewport(int x, int y, int w, int h) {
    // |x| <= 65536 as a range: std::abs(INT_MIN) overflows.
    if (w <= 0 || h <= 0 || w > 32768 || h > 32768 || x < -65536 || x > 65536 || y < -65536 || y > 65536)
        throw Error("viewport(" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(w) + ", " +
                    std::to_string(h) + "): width and height must be 1 .. 32768 and |x|, |y| <= 65536");
    impl_->vp[0] = x, impl_->vp[1] = y, impl_->vp[2] = w, impl_->vp[3] = h;
}
void Context::depth_range(float n, float f) {
    impl_->depth_near = std::clamp(n, 0.0f, 1.0f);
    impl_->depth_far = std::clamp(f, 0.0f, 1.0f);
}
std::array<float, 2> Context::depth_range() const { return {impl_->depth_near, impl_->depth_far}; }
void Context::depth_func(DepthFunc f) { impl_->func = f; }
void Context::depth_test(bool on) { impl_->depth_test = on; }
void Context::depth_write(bool on) { impl_->depth_write = on; }
void Context::cull(CullMode m) { impl_->cull = m; }
void Context::front_face_ccw(bool ccw) { impl_->front_ccw = ccw; }
void Context::clear_color(float r, float g, float b, float a) {
    impl_->clear_rgba[0] = r, impl_->clear_rgba[1] = g, impl_->clear_rgba[2] = b, impl_->clear_rgba[3] = a;
}
void Context::clear_depth(float z) { impl_->clear_z = std::clamp(z, 0.0f, 1.0f); }
void Context::clear(bool color, bool depth) {
    ContextImpl& c = *impl_;
    const detail::CompositeState& cs = c.composite;
    if (!cs.scissor && (!color || cs.mask == 15)) {
        c.stats.tile_clears_skipped += c.fb.clear(color, depth, c.clear_rgba, c.clear_z);
        return;
    }
    // Part of the framebuffer, or some channels: at once, pixel by pixel.
    int64_t x0 = 0, y0 = 0, x1 = c.fb.width() - 1, y1 = c.fb.height() - 1;
    if (cs.scissor) {
        const int* r = cs.scissor_rect;
        x0 = std::max<int64_t>(x0, r[0]), y0 = std::max<int64_t>(y0, r[1]);
        x1 = std::min<int64_t>(x1, int64_t(r[0]) + r[2] - 1), y1 = std::min<int64_t>(y1, int64_t(r[1]) + r[3] - 1);
    }
    if (x0 > x1 || y0 > y1) return;
    c.fb.clear_rect(int(x0), int(y0), int(x1), int(y1), color ? cs.mask : 0, depth, c.clear_rgba, c.clear_z);
}

namespace {

BlendEquation valid(BlendEquation e, const char* call) {
    if (!to_string(e))
        throw Error(std::string(call) + ": " + std::to_string(int(e)) +
                    " is not a BlendEquation (Add, Subtract, ReverseSubtract, Min, Max)");
    return e;
}

BlendFactor valid(BlendFactor f, const char* call) {
    if (!to_string(f))
        throw Error(std::string(call) + ": " + std::to_string(int(f)) +
                    " is not a BlendFactor (Zero .. SrcAlphaSaturate, blend.hpp)");
    return f;
}

}  // namespace

void Context::blend(bool on) { impl_->composite.blend.enabled = on; }
void Context::blend_equation(BlendEquation e) { blend_equation(e, e); }
void Context::blend_equation(BlendEquation color, BlendEquation alpha) {
    BlendState& b = impl_->composite.blend;
    const BlendEquation ec = valid(color, "blend_equation"), ea = valid(alpha, "blend_equation");
    b.color_equation = ec, b.alpha_equation = ea;
}
void Context::blend_func(BlendFactor src, BlendFactor dst) { blend_func(src, dst, src, dst); }
void Context::blend_func(BlendFactor src_color, BlendFactor dst_color, BlendFactor src_alpha, BlendFactor dst_alpha) {
    const BlendFactor f[4] = {valid(src_color, "blend_func"), valid(dst_color, "blend_func"),
                              valid(src_alpha, "blend_func"), valid(dst_alpha, "blend_func")};
    BlendState& b = impl_->composite.blend;
    b.src_color = f[0], b.dst_color = f[1], b.src_alpha = f[2], b.dst_alpha = f[3];
}
void Context::blend_color(float r, float g, float b, float a) {
    float* k = impl_->composite.blend.constant;
    k[0] = r, k[1] = g, k[2] = b, k[3] = a;
}
const BlendState& Context::blend_state() const { return impl_->composite.blend; }
void Context::color_mask(bool r, bool g, bool b, bool a) {
    impl_->composite.mask = uint8_t(r | g << 1 | b << 2 | a << 3);
}
void Context::scissor_test(bool on) { impl_->composite.scissor = on; }
void Context::alpha_test(bool on) { impl_->composite.alpha_test = on; }
void Context::alpha_ref(float ref) {
    if (ref != ref)
        throw Error(
            "alpha_ref(NaN): the alpha test's reference must be a number (fragments with alpha >= ref are kept)");
    impl_->composite.alpha_ref = ref;
}
void Context::scissor(int x, int y, int w, int h) {
    constexpr int limit = 1 << 30;
    if (w < 0 || h < 0 || w > limit || h > limit || x < -limit || x > limit || y < -limit || y > limit)
        throw Error("scissor(" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(w) + ", " +
                    std::to_string(h) + "): width and height must be 0 .. 2^30 and |x|, |y| <= 2^30");
    int* r = impl_->composite.scissor_rect;
    r[0] = x, r[1] = y, r[2] = w, r[3] = h;
}

void Context::bind(const SmShader& shader) {
    shader.check_bindings();  // as SmBindShader; the kernels come when the stages are linked
    impl_->sync_programs();   // earlier SmBindShader calls must not override this binding later
    impl_->send_program(shader.depth(), shader);
}

void Context::begin(Primitive mode) {
    ContextImpl& c = *impl_;
    if (c.in_begin) throw Error("smBegin inside smBegin/smEnd: call smEnd first");
    c.sync_programs();
    c.begin_shader = c.vertex_units[0]->program();
    if (!c.begin_shader.valid())
        throw Error("smBegin without a vertex shader: capture one with SmBeginShader(0) and bind it with SmBindShader");
    c.in_begin = true;
    c.mode = mode;
    c.immediate.clear();
    c.current.clear();
    c.current_params = 0;
    c.vertex_number = 0;
}

void Context::param(const float* v, int n, ir::Semantic kind, const char* call) {
    ContextImpl& c = *impl_;
    if (!c.in_begin) throw Error(std::string(call) + " outside smBegin/smEnd: parameters belong to a vertex");
    const ir::Program& vs = c.begin_shader.program();
    if (c.options.checked)
        detail::check_param(vs, c.vertex_number, c.current_params, kind, n, std::strncmp(call, "smParam", 7) == 0,
                            call);
    if (c.current.size() + n > max_packet_words)
        throw Error(std::string(call) + ": vertex " + std::to_string(c.vertex_number) +
                    " has more than 255 words; a packet holds at most 255");
    const bool packed = c.current_params < int(vs.inputs.size()) && vs.inputs[c.current_params].packed && n == 2;
    if (packed) {
        auto u16 = [](float f) { return uint32_t(f >= 0 ? (f < 65535.0f ? __builtin_lrintf(f) : 65535) : 0); };
        c.current.push_back(u16(v[0]) | u16(v[1]) << 16);
    } else {
        for (int i = 0; i < n; ++i) c.current.push_back(std::bit_cast<uint32_t>(v[i]));
    }
    ++c.current_params;
}

void Context::vertex(const float* v, int n, const char* call) {
    ContextImpl& c = *impl_;
    if (!c.in_begin) throw Error(std::string(call) + " outside smBegin/smEnd");
    const ir::Program& vs = c.begin_shader.program();
    if (c.options.checked) detail::check_vertex(vs, c.vertex_number, c.current_params, n, call);
    // Cheap even when unchecked: a packet of the wrong size would shift every word after it.
    if (int(c.current.size()) + n != vs.input_words())
        throw Error(std::string(call) + ": vertex " + std::to_string(c.vertex_number) + " has " +
                    std::to_string(c.current.size() + n) + " words but shader '" + vs.name + "' takes " +
                    std::to_string(vs.input_words()) + "; run with SMASH_CHECKED=1 to find the first mismatching call");
    for (int i = 0; i < n; ++i) c.current.push_back(std::bit_cast<uint32_t>(v[i]));
    c.immediate.push_back(PacketHeader{uint8_t(PacketType::Vertex), uint8_t(c.current.size()), 0, false}.pack());
    c.immediate.insert(c.immediate.end(), c.current.begin(), c.current.end());
    c.current.clear();
    c.current_params = 0;
    ++c.vertex_number;
}

void Context::end() {
    ContextImpl& c = *impl_;
    if (!c.in_begin) throw Error("smEnd without smBegin");
    c.in_begin = false;
    if (!c.current.empty())
        throw Error("smEnd after parameter calls without a vertex: finish each vertex with smVertex*");
    const ir::Program& vs = c.begin_shader.program();
    const size_t stride = size_t(vs.input_words()) + 1;  // the header word, then the packet
    std::vector<detail::Source> src;
    for (const ir::Slot& s : vs.inputs)
        src.push_back({reinterpret_cast<const float*>(c.immediate.data()) + 1 + s.word, stride, s.words(), false});
    const size_t n = c.vertex_number;
    if (n) c.draw(c.mode, src, n, 0, int(n), nullptr);
}

bool Context::in_begin() const { return impl_->in_begin; }

void Context::param_pointer(int index, int size, size_t stride_bytes, const float* data, size_t vertices) {
    ContextImpl& c = *impl_;
    if (index < 0 || index >= max_packet_words || size < 1 || size > 4 || stride_bytes % sizeof(float))
        throw Error("smParamPointer(" + std::to_string(index) + ", " + std::to_string(size) + ", " +
                    std::to_string(stride_bytes) + "): index must be 0..254, size 1..4, stride a multiple of 4 bytes");
    if (int(c.arrays.size()) <= index) c.arrays.resize(index + 1), c.arrays_fresh.resize(index + 1);
    c.arrays_fresh[index] = true;
    c.arrays[index] = {data, stride_bytes ? stride_bytes / sizeof(float) : size_t(size), data ? size : 0, false,
                       vertices};
}

void Context::param_pointer(int index, int size, size_t stride_bytes, const float* data) {
    param_pointer(index, size, stride_bytes, data, detail::Source::unknown_length);
}

namespace {

// The vertex shader's inputs as array sources from vertex `first` on; checked mode first compares
// the arrays with the shader's declared inputs. `shortest` is the input whose array holds the
// fewest vertices (SIZE_MAX for a shader without inputs).
std::vector<detail::Source> array_sources(detail::ContextImpl& c, const SmShader& vs, size_t first, size_t* shortest) {
    std::vector<int> fresh_sizes;
    for (size_t i = 0; i < c.arrays.size(); ++i) fresh_sizes.push_back(c.arrays_fresh[i] ? c.arrays[i].size : 0);
    c.arrays_fresh.assign(c.arrays_fresh.size(), false);
    if (c.options.checked) detail::check_arrays(vs.program(), fresh_sizes);
    std::vector<detail::Source> src;
    *shortest = SIZE_MAX;
    for (size_t i = 0; i < vs.program().inputs.size(); ++i) {
        const ir::Slot& s = vs.program().inputs[i];
        if (i >= c.arrays.size() || !c.arrays[i].base)
            throw Error("draw: shader '" + vs.name() + "' input " + std::to_string(i) + " '" + s.name +
                        "' has no array; set it with smParamPointer(" + std::to_string(i) + ", ...)");
        detail::Source a = c.arrays[i];
        if (a.size != s.width)
            throw Error("draw: shader '" + vs.name() + "' input " + std::to_string(i) + " '" + s.name + "' is " +
                        detail::slot_type_name(s) + " but its array has " + std::to_string(a.size) +
                        " floats per vertex");
        if (*shortest == SIZE_MAX || a.vertices < c.arrays[*shortest].vertices) *shortest = i;
        a.pack = s.packed;
        a.base += a.stride * first;
        src.push_back(a);
    }
    return src;
}

// Refuses a draw that reads vertices [lo, hi] before anything is read or allocated: past the
// shortest array, or more than max_unchecked_vertices where the arrays' lengths are unknown.
// `indices` (when given) is searched for the first index out of range, to name its position.
void check_range(detail::ContextImpl& c, const SmShader& vs, size_t shortest, const char* call, size_t lo, size_t hi,
                 int count, const uint32_t* indices) {
    const size_t length = shortest < c.arrays.size() ? c.arrays[shortest].vertices : detail::Source::unknown_length;
    const bool unknown = length == detail::Source::unknown_length;
    if (unknown ? hi - lo < Context::max_unchecked_vertices : hi < length) return;
    const std::string draw = std::string(call) + " (array draw " + std::to_string(c.array_draws) + " of this context)";
    std::string where = "vertices " + std::to_string(lo) + " to " + std::to_string(hi);
    if (indices) {
        int at = 0;
        while (at < count && (unknown ? indices[at] != hi : indices[at] < length)) ++at;
        where = "index " + std::to_string(indices[at]) + " at position " + std::to_string(at) + " of the index list";
    }
    if (unknown)
        throw detail::RangeError(draw + ": " + where + " makes it read " + std::to_string(hi - lo + 1) + " vertices (" +
                                 std::to_string(lo) + " to " + std::to_string(hi) +
                                 ") from arrays of unknown length, more than " +
                                 std::to_string(Context::max_unchecked_vertices) +
                                 "; give each array its length (smParamArray, or param_pointer's `vertices`)");
    throw detail::RangeError(draw + ": " + where + " is past the vertex arrays: input " + std::to_string(shortest) +
                             " '" + vs.program().inputs[shortest].name + "''s array holds " + std::to_string(length) +
                             " vertices" + (length ? " (0 to " + std::to_string(length - 1) + ")" : std::string()) +
                             "; fix the " + (indices ? "index" : "count") + " or the arrays' lengths");
}

}  // namespace

void Context::draw_arrays(Primitive mode, int first, int count) {
    ContextImpl& c = *impl_;
    if (c.in_begin) throw Error("smDrawArrays inside smBegin/smEnd");
    if (first < 0 || count < 0) throw Error("smDrawArrays: first and count must be >= 0");
    ++c.array_draws;
    if (count == 0) return;
    c.sync_programs();
    const SmShader vs = c.vertex_units[0]->program();
    if (!vs.valid()) throw Error("smDrawArrays without a vertex shader: bind one with SmBindShader");
    size_t shortest = 0;
    std::vector<detail::Source> src = array_sources(c, vs, size_t(first), &shortest);
    check_range(c, vs, shortest, "smDrawArrays", size_t(first), size_t(first) + size_t(count) - 1, count, nullptr);
    c.draw(mode, src, size_t(count), 0, count, nullptr);
}

void Context::draw_elements(Primitive mode, int count, const uint32_t* indices) {
    ContextImpl& c = *impl_;
    if (c.in_begin) throw Error("smDrawElements inside smBegin/smEnd");
    if (count < 0 || (count && !indices)) throw Error("smDrawElements: count must be >= 0 and indices not null");
    ++c.array_draws;
    if (count == 0) return;
    // The referenced range, in a loop the compiler vectorises (minmax_element's is serial, and
    // this runs on one thread before the draw's parallel phases); it also bounds every index.
    uint32_t lo = indices[0], hi = indices[0];
    for (int i = 1; i < count; ++i) lo = std::min(lo, indices[i]), hi = std::max(hi, indices[i]);
    // Shade the referenced range once (a post-transform cache the size of the draw).
    c.sync_programs();
    const SmShader vs = c.vertex_units[0]->program();
    if (!vs.valid()) throw Error("smDrawElements without a vertex shader: bind one with SmBindShader");
    size_t shortest = 0;
    std::vector<detail::Source> src = array_sources(c, vs, lo, &shortest);
    check_range(c, vs, shortest, "smDrawElements", lo, hi, count, indices);
    c.draw(mode, src, size_t(hi) - lo + 1, lo, count, indices);
}

void Context::finish() {
    ContextImpl& c = *impl_;
    std::vector<int> pending;
    for (int t = 0; t < c.fb.tiles(); ++t)
        if (c.fb.tile_pending(t)) pending.push_back(t);
    if (pending.empty()) return;
    const auto t0 = std::chrono::steady_clock::now();
    c.times.busy_ms[PhaseTimes::resolve] +=
        c.pool.run(pending.size(), [&](size_t i, int) { c.fb.resolve_tile(pending[i]); });
    c.times.wall_ms[PhaseTimes::resolve] += detail::ms_since(t0);
}

const Framebuffer& Context::framebuffer() {
    finish();
    return impl_->fb;
}
void Context::read_color(float* rgba) {
    const auto& v = framebuffer().color();
    std::copy(v.begin(), v.end(), rgba);
}
void Context::read_depth(float* depth) {
    const auto& v = framebuffer().depth();
    std::copy(v.begin(), v.end(), depth);
}
void Context::write_exr(const std::string& path, const ExrOptions& options) {
    pipeline::write_exr(path, framebuffer(), options);
}

const Stats& Context::stats() const { return impl_->stats; }
void Context::reset_stats() { impl_->stats = Stats(); }
const PhaseTimes& Context::timings() const { return impl_->times; }
void Context::reset_timings() { impl_->times = PhaseTimes(); }
Chain& Context::chain() { return impl_->chain; }
ProgramTable& Context::programs() { return impl_->programs; }

}  // namespace smash::pipeline
