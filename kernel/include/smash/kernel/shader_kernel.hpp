// ShaderKernel, a captured shader compiled for the host: what a renderer runs on its own arrays
// (the embedding API), with the snapshot of its uniforms. The layer above the frontend (capture,
// smash::SmShader) and the JIT (jit::compile): SmShader::compile, compile_all and the pipeline's
// link all compile through compile_kernels below.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "smash/frontend/shader.hpp"
#include "smash/ir/program.hpp"
#include "smash/ir/texture.hpp"
#include "smash/jit/kernel.hpp"

namespace smash {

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

// Compiles programs into kernels (jit::compile_all: LLVM's compiles in parallel threads): the one
// place a smash kernel is compiled (SmShader::compile, compile_all, the pipeline's link).
// Throws smash::Error for a width the CPU does not run or a program the JIT refuses.
std::vector<ShaderKernel> compile_kernels(const std::vector<const ir::Program*>& programs,
                                          const jit::Options& options = {});

// Compiles several shaders at once, in parallel (e.g. a vertex and fragment pair): each as
// SmShader::compile would.
std::vector<ShaderKernel> compile_all(const std::vector<SmShader>& shaders, const jit::Options& options = {});

// The host CPU as the JIT names it (e.g. "znver5"), which kernels are compiled for.
std::string host_cpu();

}  // namespace smash
