// Internal: lowering of derivatives, texture lookups and noise to LLVM IR on <W x float> lanes (one
// class, its parts in texture.cpp, quad_derivatives.cpp, sampling.cpp and noise.cpp).
#pragma once

#include <vector>

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Module.h>

#include "math.hpp"
#include "smash/ir/program.hpp"
#include "smash/ir/texture.hpp"

namespace smash::jit {

class TextureLowering {
public:
    TextureLowering(llvm::IRBuilder<>& b, llvm::Module& m, MathLowering& math, int width, ir::Tier tier);

    // Fragment lanes are quad-major (lanes 4q..4q+3: the 2x2 quad q, x fastest).
    llvm::Value* derivative(ir::Op op, llvm::Value* v);
    llvm::Value* lod(const ir::TextureBinding& t, llvm::Value* uniforms, const llvm::Value* const* dx,
                     const llvm::Value* const* dy, int n);
    void sample(const ir::TextureBinding& t, llvm::Value* uniforms, const llvm::Value* const* coord, llvm::Value* lod,
                llvm::Value** out);
    llvm::Value* noise(const llvm::Value* const* p, int n);
    void noise_gradient(const llvm::Value* const* p, int n, llvm::Value** out);

private:
    llvm::Function* declare_shared(const std::string& name, llvm::FunctionType* type);
    llvm::CallInst* call_shared(llvm::Function* f, llvm::ArrayRef<llvm::Value*> args);
    llvm::Value* descriptor(const ir::TextureBinding& t, llvm::Value* uniforms);
    llvm::Value* scalar_i32(llvm::Value* desc, size_t offset);
    llvm::Value* level_i32(llvm::Value* desc, size_t array_offset, llvm::Value* level);  // per-lane gather
    llvm::Value* gather_f32(llvm::Value* base, llvm::Value* index);
    llvm::Value* gather_i32(llvm::Value* base, llvm::Value* index);
    void fetch_pairs(llvm::Value* texels, llvm::Value* const* row, llvm::Value* const* x, int corners,
                     llvm::Value** out);
    void fetch_window(llvm::Value* desc, llvm::Value* texels, llvm::Value* const* row, llvm::Value* const* x,
                      const llvm::Value* const* y, llvm::Value** out);
    llvm::Value* wrap(llvm::Value* i, llvm::Value* n, ir::Wrap mode);
    void sample_level(const ir::TextureBinding& t, llvm::Value* desc, llvm::Value* level, bool level_zero,
                      const llvm::Value* const* u, int dims, llvm::Value* layer, const ir::Wrap* wraps,
                      llvm::Value** out);
    void sample_level_inline(const ir::TextureBinding& t, llvm::Value* desc, llvm::Value* level, bool level_zero,
                             const llvm::Value* const* u, int dims, llvm::Value* layer, const ir::Wrap* wraps,
                             llvm::Value** out);
    bool byte_permutes() const;
    std::vector<llvm::Value*> permute_lookup(const std::vector<llvm::Value*>& index);
    void noise_hashes(llvm::Value* const* cell, int dims, llvm::Value** hash);
    llvm::Value* noise_inline(const llvm::Value* const* p, int n);
    void noise_gradient_inline(const llvm::Value* const* p, int n, llvm::Value** out);
    void noise_lattice(const llvm::Value* const* p, int n, int dims, llvm::Value** cell, llvm::Value** frac);
    llvm::Value* fsplat(float v) { return math_.splat(v); }
    llvm::Value* isplat(int v);

    llvm::IRBuilder<>& b_;
    llvm::Module& m_;
    MathLowering& math_;
    int width_;
    ir::Tier tier_;
    llvm::VectorType *vf_, *vi_;
    llvm::GlobalVariable* perm_ = nullptr;
    llvm::Constant* perm_bytes_[4] = {};  // byte permutes: the permutation's 256 entries, 64 a register
};

}  // namespace smash::jit
