// SmShader and SmBeginShader/SmEndShader/SmBindShader; ShaderKernel, a compiled shader that a
// renderer runs on its own arrays (the embedding API).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "smash/ir/program.hpp"
#include "smash/ir/texture.hpp"
#include "smash/jit/kernel.hpp"

namespace smash {

namespace detail {
struct ShaderState;
class AttributeBase;
class TextureBase;
}

class ShaderKernel;
class SmShader;

// Which attribute or texture object a name in a shader file binds to, for SmShader::load in a
// program that has several objects of one name. Names not given here are looked up among all
// live attributes and textures (there must be exactly one of the name).
class SmBindings {
public:
    // The objects `shader` uses now, under the names save() writes: loading a file of `shader`
    // with these binds it to the same objects, whatever else shares their names.
    static SmBindings of(const SmShader& shader);
    SmBindings& attribute(const std::string& name, const detail::AttributeBase& a);
    SmBindings& texture(const std::string& name, const detail::TextureBase& t);
    SmBindings& attribute_id(const std::string& name, uint32_t id) { return attributes_.push_back({name, id}), *this; }
    SmBindings& texture_id(const std::string& name, uint32_t id) { return textures_.push_back({name, id}), *this; }
    const std::vector<std::pair<std::string, uint32_t>>& attributes() const { return attributes_; }
    const std::vector<std::pair<std::string, uint32_t>>& textures() const { return textures_; }

private:
    std::vector<std::pair<std::string, uint32_t>> attributes_, textures_;
};

// A captured shader. Cheap to copy (shared state).
class SmShader {
public:
    SmShader() = default;

    bool valid() const { return state_ != nullptr; }
    const std::string& name() const;
    int depth() const;
    // The optimised program (after SmEndShader).
    const ir::Program& program() const;
    // The program as captured, before optimisation.
    const ir::Program& captured() const;
    // The optimised program with every attribute marked constant folded in: what compile()
    // compiles and save() writes.
    ir::Program specialized_program() const;
    // The optimised program's text (ir::print).
    std::string dump() const;

    // Precision tier of this shader (default: smash::default_tier()). Takes effect at the next compile.
    void set_tier(ir::Tier tier);
    ir::Tier tier() const;

    // Band limiting (default on): in a fragment shader, fractal() and turbulence() fade out,
    // over one octave, the octaves above the pixel's frequency and skip evaluating those no lane
    // of a SIMD step needs (docs/precision.md, "Band-limited noise"). false gives the plain sum,
    // bit for bit. Takes effect at the next link (draw); shader files carry it.
    void set_band_limit(bool on);
    bool band_limit() const;

    // Iterations a loop may run per entry before its remaining lanes are forced out (and counted:
    // ShaderKernel::run returns how many). Default 65536.
    void set_loop_limit(uint32_t iterations);
    uint32_t loop_limit() const;

    // The same shader for a unit without noise support: every noise() becomes a lookup in a
    // periodic noise texture (8 noise units, 8 texels per cell, linearly filtered), each op but
    // the first with a rotation of its own so that octaves do not tile together (the paper's
    // section 7). A noise of the same character, not the same values.
    SmShader with_noise_in_textures() const;

    // Shader files (docs/shader-files.md): save() writes the optimised program (attributes marked
    // constant folded in), its packet layout, its attribute and texture bindings by name, its tier
    // and loop limit, atomically. Throws smash::Error for an attribute or texture without a name
    // of its own (a loading program could not find it) or a file that cannot be written.
    void save(const std::string& path) const;
    // A shader read from a file save() wrote: it binds and draws as the saved one did, with its
    // attributes and textures found by name in this program (`bindings` first). Throws
    // smash::Error naming the file: not a shader file, a newer format, a bad checksum, a damaged
    // field, or a name this program lacks, has twice, or has with another size, kind or sampler.
    static SmShader load(const std::string& path, const SmBindings& bindings = {});

    // Loads every attribute and texture the shader uses, as binding it does: throws smash::Error
    // for a destroyed one or a singular matrix bound as an inverse.
    void check_bindings() const;

    // The shader's kernel for the host (or options.width); compiled once per width and tier.
    ShaderKernel compile(const jit::Options& options = {}) const;

    explicit SmShader(std::shared_ptr<detail::ShaderState> s) : state_(std::move(s)) {}
    const std::shared_ptr<detail::ShaderState>& state() const { return state_; }

private:
    std::shared_ptr<detail::ShaderState> state_;
};

// Starts capturing a shader for pipeline depth `depth` (0: vertex unit, 1: fragment unit).
SmShader SmBeginShader(int depth, const char* name = nullptr);
// Ends the capture: parses the statements, optimises, verifies. Throws smash::Error on misuse.
void SmEndShader();
// Binds a shader to its depth, checking that every attribute and texture it uses can be loaded
// (throws smash::Error naming the shader otherwise). A pipeline compiles its kernels when it links
// the bound stages at the next draw. Every pipeline::Context draws with it from its next draw on (the paper's one pipeline), until
// Context::bind gives that context another.
void SmBindShader(const SmShader& shader);
// The shader bound at `depth`, or an invalid SmShader; `version` (if given) counts the
// SmBindShader calls at that depth so far, so a context can tell a new binding from an old one.
SmShader bound_shader(int depth, uint64_t* version = nullptr);

// Compiles several shaders at once, in parallel (e.g. a vertex and fragment pair).
std::vector<ShaderKernel> compile_all(const std::vector<SmShader>& shaders, const jit::Options& options = {});

void set_default_tier(ir::Tier tier);
ir::Tier default_tier();

// A snapshot of a kernel's uniform words (attribute values, texture descriptors' addresses) that
// shares ownership of the texture uploads those descriptors belong to: runs with it keep
// sampling the texels it was taken with after their textures are reloaded or destroyed, and an
// upload is freed with the last snapshot (or texture) that holds it. Pass data() to
// ShaderKernel::run; keep the snapshot alive while a run uses it. Copying the words elsewhere
// drops that ownership.
class UniformSnapshot {
public:
    float* data() { return words_.data(); }
    const float* data() const { return words_.data(); }
    size_t size() const { return words_.size(); }
    bool empty() const { return words_.empty(); }
    float& operator[](size_t i) { return words_[i]; }
    float operator[](size_t i) const { return words_[i]; }
    std::vector<float>::iterator begin() { return words_.begin(); }
    std::vector<float>::iterator end() { return words_.end(); }
    std::vector<float>::const_iterator begin() const { return words_.begin(); }
    std::vector<float>::const_iterator end() const { return words_.end(); }
    const std::vector<float>& words() const { return words_; }

private:
    friend class ShaderKernel;
    std::vector<float> words_;
    std::vector<std::shared_ptr<const ir::TextureData>> uploads_;
};

// A compiled shader plus the table that loads its attributes into constant registers.
// Re-entrant: run it from any number of threads.
class ShaderKernel {
public:
    ShaderKernel(std::shared_ptr<const jit::Kernel> kernel, const ir::Program& program);

    int width() const { return kernel_->width; }
    int input_words() const { return kernel_->program.input_words(); }
    int output_words() const { return kernel_->program.output_words(); }
    int uniform_words() const { return kernel_->program.uniform_words(); }
    double compile_ms() const { return kernel_->compile_ms; }
    const jit::Kernel& jit_kernel() const { return *kernel_; }
    // A kernel compiled with jit::Optimization::Auto starts Quick; once its Full build is ready
    // (jit::Kernel::successor), this swaps to it and returns true. Not while another thread runs it.
    bool upgrade();

    // A snapshot of the attributes' current values (matrix forms computed here, on the host)
    // and the textures' current uploads; load_uniforms refills one, reusing its memory.
    UniformSnapshot uniforms() const;
    void load_uniforms(UniformSnapshot& into) const;

    // SoA: in[k] / out[k] point to the n values of packet word k; optional lane mask (see
    // jit::KernelFn). Returns how many lanes a loop forced out at the shader's iteration limit;
    // `counters` (if given) adds what the kernel skipped.
    uint64_t run(const float* const* in, float* const* out, size_t n, const float* uniforms,
                 const uint32_t* mask = nullptr, jit::KernelCounters* counters = nullptr) const {
        return kernel_->run_soa(in, out, uniforms, n, mask, counters);
    }
    // AoS: n packets in the paper's word layout.
    uint64_t run_packets(const uint32_t* in, uint32_t* out, size_t n, const float* uniforms) const {
        return kernel_->run_packets(in, input_words(), out, output_words(), uniforms, n);
    }

private:
    std::shared_ptr<const jit::Kernel> kernel_;
    std::vector<ir::UniformBlock> blocks_;
    std::vector<ir::TextureBinding> textures_;
};

}  // namespace smash
