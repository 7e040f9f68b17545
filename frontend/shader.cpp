#include "smash/frontend/shader.hpp"

#include <atomic>
#include <cstring>
#include <map>
#include <mutex>

#include "capture_state.hpp"
#include "smash/error.hpp"
#include "smash/frontend/attribute.hpp"
#include "smash/frontend/texture.hpp"
#include "smash/ir/passes.hpp"
#include "smash/ir/printer.hpp"

namespace smash {

namespace detail {
uint64_t next_serial();
}  // namespace detail

namespace {

std::atomic<ir::Tier> g_default_tier{ir::Tier::Accurate};
std::atomic<int> g_shader_count{0};

// The shaders bound per depth (SmBindShader), shared by the process.
struct Bound {
    std::mutex mutex;
    std::map<int, SmShader> by_depth;
    std::map<int, uint64_t> version;
};
Bound& bound() {
    static Bound b;
    return b;
}

// Keeps a shader being captured alive until SmEndShader.
thread_local std::shared_ptr<detail::ShaderState> t_capturing;

const detail::ShaderState& complete_state(const std::shared_ptr<detail::ShaderState>& s, const char* what) {
    if (!s) throw Error(std::string(what) + " on an empty SmShader; assign it from SmBeginShader(depth)");
    if (!s->complete)
        throw Error("shader '" + s->name + "': " + what + " before SmEndShader(); finish the shader first");
    return *s;
}

}  // namespace

void set_default_tier(ir::Tier tier) { g_default_tier = tier; }
ir::Tier default_tier() { return g_default_tier; }

SmShader SmBeginShader(int depth, const char* name) {
    if (t_capturing)
        throw Error("SmBeginShader(" + std::to_string(depth) + ") inside shader '" + t_capturing->name +
                    "': shaders do not nest; call SmEndShader() first");
    if (depth < 0) throw Error("SmBeginShader(" + std::to_string(depth) + "): the depth must be 0 or more");
    auto s = std::make_shared<detail::ShaderState>();
    s->name = name ? name : "shader" + std::to_string(g_shader_count++);
    s->depth = depth;
    s->tier = default_tier();
    s->capture = std::make_unique<detail::Capture>();
    s->capture->serial = detail::next_serial();
    s->capture->shader = s->name;
    t_capturing = s;
    detail::current_state() = s.get();
    return SmShader(s);
}

void SmEndShader() {
    if (!t_capturing) throw Error("SmEndShader() without SmBeginShader(depth)");
    std::shared_ptr<detail::ShaderState> s = std::move(t_capturing);
    t_capturing.reset();
    detail::current_state() = nullptr;
    std::unique_ptr<detail::Capture> capture = std::move(s->capture);
    if (!capture->for_increments.empty())
        throw Error("shader '" + s->name + "': SmEndShader() while an SmFOR is still open; close it with SmENDFOR()");
    s->captured = detail::parse_capture(*capture, s->name, s->depth, s->tier, s->loop_limit);
    s->program = s->captured;
    ir::optimize(s->program);
    s->complete = true;
}

const std::string& SmShader::name() const { return complete_state(state_, "name()").name; }
int SmShader::depth() const { return complete_state(state_, "depth()").depth; }
const ir::Program& SmShader::program() const { return complete_state(state_, "program()").program; }
const ir::Program& SmShader::captured() const { return complete_state(state_, "captured()").captured; }
std::string SmShader::dump() const { return ir::print(program()); }
ir::Tier SmShader::tier() const { return complete_state(state_, "tier()").tier; }

void SmShader::set_tier(ir::Tier tier) {
    complete_state(state_, "set_tier()");
    state_->tier = state_->program.tier = state_->captured.tier = tier;
}

void SmShader::set_loop_limit(uint32_t iterations) {
    complete_state(state_, "set_loop_limit()");
    if (iterations == 0) throw Error("shader '" + state_->name + "': set_loop_limit(0): loops need at least 1 iteration");
    state_->loop_limit = state_->program.loop_limit = state_->captured.loop_limit = iterations;
}

void SmShader::set_band_limit(bool on) {
    complete_state(state_, "set_band_limit()");
    state_->program.band_limit = state_->captured.band_limit = on;
}

bool SmShader::band_limit() const { return complete_state(state_, "band_limit()").program.band_limit; }

uint32_t SmShader::loop_limit() const { return complete_state(state_, "loop_limit()").loop_limit; }

SmShader SmShader::with_noise_in_textures() const {
    const detail::ShaderState& s = complete_state(state_, "with_noise_in_textures()");
    auto copy = std::make_shared<detail::ShaderState>();
    copy->name = s.name + "_noise_texture";
    copy->depth = s.depth;
    copy->tier = s.tier;
    copy->loop_limit = s.loop_limit;
    copy->captured = s.captured;
    copy->program = s.program;
    ir::TextureBinding t = detail::texture_binding(detail::noise_texture().id());
    ir::replace_noise_with_texture(copy->program, t, static_cast<float>(detail::noise_texture_period));
    ir::optimize(copy->program);
    copy->program.name = copy->name;
    copy->complete = true;
    return SmShader(copy);
}

// The program with every attribute marked constant folded in (a copy; the shader keeps the
// generic one).
ir::Program detail::specialized(const ir::Program& p) {
    bool any = false;
    for (const ir::UniformBlock& b : p.uniforms) any = any || detail::attribute_is_constant(b.attribute);
    if (!any) return p;
    ir::Program q = p;
    for (const ir::UniformBlock& b : p.uniforms) {
        if (!detail::attribute_is_constant(b.attribute)) continue;
        std::vector<float> values(b.words);
        detail::attribute_load(b.attribute, b.form, values.data(), b.words, p.name);
        ir::specialize_uniforms(q, b.offset, b.words, values.data());
    }
    ir::optimize(q);
    return q;
}

ir::Program SmShader::specialized_program() const { return detail::specialized(program()); }

ShaderKernel SmShader::compile(const jit::Options& options) const {
    const detail::ShaderState& s = complete_state(state_, "compile()");
    const ir::Program p = detail::specialized(s.program);
    return ShaderKernel(jit::compile(p, options), p);
}

std::vector<ShaderKernel> compile_all(const std::vector<SmShader>& shaders, const jit::Options& options) {
    std::vector<ir::Program> specialised;
    for (const SmShader& s : shaders) specialised.push_back(detail::specialized(s.program()));
    std::vector<const ir::Program*> programs;
    for (const ir::Program& p : specialised) programs.push_back(&p);
    std::vector<std::shared_ptr<const jit::Kernel>> kernels = jit::compile_all(programs, options);
    std::vector<ShaderKernel> out;
    for (size_t i = 0; i < shaders.size(); ++i) out.emplace_back(std::move(kernels[i]), *programs[i]);
    return out;
}

namespace {

// Loads every attribute and texture descriptor a program binds into `out` (its uniform words),
// throwing smash::Error for a destroyed attribute or texture or a singular inverse. `uploads`
// receives the uploads whose descriptors' addresses the words hold.
void load_bindings(const std::vector<ir::UniformBlock>& blocks, const std::vector<ir::TextureBinding>& textures,
                   const std::string& shader, float* out,
                   std::vector<std::shared_ptr<const ir::TextureData>>& uploads) {
    for (const ir::UniformBlock& b : blocks) detail::attribute_load(b.attribute, b.form, out + b.offset, b.words, shader);
    // A texture's two registers hold its descriptor's address.
    for (const ir::TextureBinding& t : textures) {
        std::shared_ptr<const ir::TextureData> d = detail::texture_descriptor(t.texture, shader);
        const ir::TextureData* address = d.get();
        std::memcpy(out + t.offset, &address, sizeof address);
        uploads.push_back(std::move(d));
    }
}

}  // namespace

void SmShader::check_bindings() const {
    const ir::Program& p = program();
    std::vector<float> scratch(p.uniform_words());
    std::vector<std::shared_ptr<const ir::TextureData>> uploads;
    load_bindings(p.uniforms, p.textures, p.name, scratch.data(), uploads);
}

void SmBindShader(const SmShader& shader) {
    // The mistakes show where they are made; the kernels are compiled when a pipeline links the
    // bound stages (only what they need of them).
    shader.check_bindings();
    Bound& b = bound();
    std::lock_guard lock(b.mutex);
    b.by_depth[shader.depth()] = shader;
    ++b.version[shader.depth()];
}

SmShader bound_shader(int depth, uint64_t* version) {
    Bound& b = bound();
    std::lock_guard lock(b.mutex);
    if (version) *version = b.version[depth];
    auto it = b.by_depth.find(depth);
    return it == b.by_depth.end() ? SmShader() : it->second;
}

ShaderKernel::ShaderKernel(std::shared_ptr<const jit::Kernel> kernel, const ir::Program& program)
    : kernel_(std::move(kernel)), blocks_(program.uniforms), textures_(program.textures) {}

bool ShaderKernel::upgrade() {
    std::shared_ptr<const jit::Kernel> next = kernel_->successor();
    if (!next) return false;
    kernel_ = std::move(next);
    return true;
}

UniformSnapshot ShaderKernel::uniforms() const {
    UniformSnapshot u;
    load_uniforms(u);
    return u;
}

void ShaderKernel::load_uniforms(UniformSnapshot& into) const {
    into.words_.assign(size_t(uniform_words()), 0.0f);
    // Cleared only after the new uploads are taken: an upload in both stays alive throughout.
    std::vector<std::shared_ptr<const ir::TextureData>> uploads;
    uploads.reserve(textures_.size());
    try {
        load_bindings(blocks_, textures_, kernel_->program.name, into.words_.data(), uploads);
    } catch (...) {
        into.words_.clear();  // no words left that point at uploads it does not hold
        into.uploads_.clear();
        throw;
    }
    into.uploads_ = std::move(uploads);
}

}  // namespace smash
