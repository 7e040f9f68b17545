#include "smash/frontend/shader.hpp"

#include <atomic>
#include <cstring>
#include <map>
#include <mutex>

#include "capture_state.hpp"
#include "smash/error.hpp"
#include "smash/frontend/attribute.hpp"
#include "smash/frontend/texture.hpp"
#include "smash/ir/link.hpp"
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
    if (iterations == 0)
        throw Error("shader '" + state_->name + "': set_loop_limit(0): loops need at least 1 iteration");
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

void detail::check_complete(const SmShader& shader, const char* what) { complete_state(shader.state(), what); }

std::vector<ir::ConstantBlock> detail::constant_blocks(const ir::Program& p) {
    std::vector<ir::ConstantBlock> blocks;
    for (const ir::UniformBlock& b : p.uniforms) {
        if (!detail::attribute_is_constant(b.attribute)) continue;
        ir::ConstantBlock c;
        c.offset = b.offset;
        c.values.resize(size_t(b.words));
        detail::attribute_load(b.attribute, b.form, c.values.data(), b.words, p.name);
        blocks.push_back(std::move(c));
    }
    return blocks;
}

// A copy: the shader keeps the generic program.
ir::Program SmShader::specialized_program() const {
    return ir::specialize(program(), detail::constant_blocks(program()));
}

void detail::load_bindings(const std::vector<ir::UniformBlock>& blocks, const std::vector<ir::TextureBinding>& textures,
                           const std::string& shader, float* out,
                           std::vector<std::shared_ptr<const ir::TextureData>>& uploads) {
    for (const ir::UniformBlock& b : blocks)
        detail::attribute_load(b.attribute, b.form, out + b.offset, b.words, shader);
    // A texture's two registers hold its descriptor's address.
    for (const ir::TextureBinding& t : textures) {
        std::shared_ptr<const ir::TextureData> d = detail::texture_descriptor(t.texture, shader);
        const ir::TextureData* address = d.get();
        std::memcpy(out + t.offset, &address, sizeof address);
        uploads.push_back(std::move(d));
    }
}

void SmShader::check_bindings() const {
    const ir::Program& p = program();
    std::vector<float> scratch(p.uniform_words());
    std::vector<std::shared_ptr<const ir::TextureData>> uploads;
    detail::load_bindings(p.uniforms, p.textures, p.name, scratch.data(), uploads);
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

}  // namespace smash
