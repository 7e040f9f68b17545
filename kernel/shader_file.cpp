// SmShader::save / load: shader files, the paper's "precompiled shader programs". The program's
// bytes are ir::write_program's, its bindings by name the frontend's (frontend/shader_file.cpp);
// the native kernels this process made of it travel along (jit::kernel_entries).
#include "smash/atomic_file.hpp"
#include "smash/frontend/shader.hpp"
#include "smash/ir/serialize.hpp"
#include "smash/jit/cache.hpp"

namespace smash {

namespace {

constexpr size_t max_shader_file_bytes = 64u << 20;

}  // namespace

void SmShader::save(const std::string& path) const {
    const ir::Program p = detail::shader_file_program(*this, path);
    // A loading process on the same machine and build links these kernels instead of compiling
    // (jit::offer_kernel_entries).
    write_file_atomically(path, ir::write_program(p, jit::kernel_entries(p.name)), "shader file");
}

SmShader SmShader::load(const std::string& path, const SmBindings& bindings) {
    std::vector<std::string> kernels;
    ir::Program p = ir::read_program(read_file(path, "shader file", max_shader_file_bytes), path, &kernels);
    SmShader s = detail::shader_from_file(std::move(p), bindings, path);
    jit::offer_kernel_entries(kernels);
    return s;
}

}  // namespace smash
