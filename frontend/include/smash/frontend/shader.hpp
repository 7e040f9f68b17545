// SmShader and SmBeginShader/SmEndShader/SmBindShader: capture and binding, which need the IR
// alone. What compiles a shader (SmShader::compile, save and load, which carry native kernels)
// is defined a layer above, with ShaderKernel (<smash/kernel/shader_kernel.hpp>).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "smash/ir/link.hpp"
#include "smash/ir/program.hpp"
#include "smash/ir/texture.hpp"

namespace smash {

namespace detail {
struct ShaderState;
class AttributeBase;
class TextureBase;
}  // namespace detail

namespace jit {
struct Options;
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
    // Defined with ShaderKernel (<smash/kernel/shader_kernel.hpp>, in <smash/smash.hpp>).
    ShaderKernel compile() const;
    ShaderKernel compile(const jit::Options& options) const;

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
// the bound stages at the next draw. Every pipeline::Context draws with it from its next draw on (the paper's one
// pipeline), until Context::bind gives that context another.
void SmBindShader(const SmShader& shader);
// The shader bound at `depth`, or an invalid SmShader; `version` (if given) counts the
// SmBindShader calls at that depth so far, so a context can tell a new binding from an old one.
SmShader bound_shader(int depth, uint64_t* version = nullptr);

void set_default_tier(ir::Tier tier);
ir::Tier default_tier();

// For the layers above the frontend (ShaderKernel, shader files, the pipeline's link): what they
// need of attributes and textures, which the frontend owns.
namespace detail {
// Throws smash::Error unless `shader` is a finished capture (SmEndShader), naming `what` (the
// call made on it).
void check_complete(const SmShader& shader, const char* what);
// The uniform blocks of `p` whose attributes are marked constant, with their current values
// (throws smash::Error naming `p` for a destroyed attribute or a singular inverse).
std::vector<ir::ConstantBlock> constant_blocks(const ir::Program& p);
// Loads every attribute and texture descriptor a program binds into `out` (its uniform words),
// throwing smash::Error for a destroyed attribute or texture or a singular inverse. `uploads`
// receives the uploads whose descriptors' addresses the words hold.
void load_bindings(const std::vector<ir::UniformBlock>& blocks, const std::vector<ir::TextureBinding>& textures,
                   const std::string& shader, float* out, std::vector<std::shared_ptr<const ir::TextureData>>& uploads);
// What SmShader::save writes of `shader` (its specialised program with every attribute's and
// texture's name); throws smash::Error for one without a name of its own.
ir::Program shader_file_program(const SmShader& shader, const std::string& path);
// The shader of a program read from file `path`, its attributes and textures found by name in
// this program (`bindings` first); throws smash::Error for a name it lacks, has twice, or has
// with another size or sampler.
SmShader shader_from_file(ir::Program p, const SmBindings& bindings, const std::string& path);
}  // namespace detail

}  // namespace smash
