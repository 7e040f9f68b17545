// ShaderKernel and the one compile path: SmShader::compile, compile_all and the pipeline's link
// all make their kernels with compile_kernels.
#include "smash/kernel/shader_kernel.hpp"

namespace smash {

std::vector<ShaderKernel> compile_kernels(const std::vector<const ir::Program*>& programs,
                                          const jit::Options& options) {
    std::vector<std::shared_ptr<const jit::Kernel>> kernels = jit::compile_all(programs, options);
    std::vector<ShaderKernel> out;
    out.reserve(programs.size());
    for (size_t i = 0; i < programs.size(); ++i) out.emplace_back(std::move(kernels[i]), *programs[i]);
    return out;
}

std::vector<ShaderKernel> compile_all(const std::vector<SmShader>& shaders, const jit::Options& options) {
    std::vector<ir::Program> specialized;
    specialized.reserve(shaders.size());
    for (const SmShader& s : shaders) specialized.push_back(s.specialized_program());
    std::vector<const ir::Program*> programs;
    for (const ir::Program& p : specialized) programs.push_back(&p);
    return compile_kernels(programs, options);
}

ShaderKernel SmShader::compile() const { return compile(jit::Options{}); }

ShaderKernel SmShader::compile(const jit::Options& options) const {
    detail::check_complete(*this, "compile()");
    const ir::Program p = specialized_program();
    return std::move(compile_kernels({&p}, options)[0]);
}

std::string host_cpu() { return jit::host_cpu(); }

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
        detail::load_bindings(blocks_, textures_, kernel_->program.name, into.words_.data(), uploads);
    } catch (...) {
        into.words_.clear();  // no words left that point at uploads it does not hold
        into.uploads_.clear();
        throw;
    }
    into.uploads_ = std::move(uploads);
}

}  // namespace smash
