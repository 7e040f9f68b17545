// TextureLowering's shared parts: its state, gathers, and the module-private functions that lookups
// and noise are compiled into once; sampling.cpp, noise.cpp and quad_derivatives.cpp lower the ops.
#include "texture.hpp"

#include <cstdint>
#include <string>

namespace smash::jit {

using llvm::Value;

TextureLowering::TextureLowering(llvm::IRBuilder<>& b, llvm::Module& m, MathLowering& math, int width, ir::Tier tier)
    : b_(b), m_(m), math_(math), width_(width), tier_(tier) {
    vf_ = llvm::FixedVectorType::get(b.getFloatTy(), width);
    vi_ = llvm::FixedVectorType::get(b.getInt32Ty(), width);
}

Value* TextureLowering::isplat(int v) {
    return llvm::ConstantInt::get(vi_, static_cast<uint64_t>(static_cast<int64_t>(v)), true);
}

Value* TextureLowering::gather_i32(Value* base, Value* index) {
    Value* ptrs = b_.CreateInBoundsGEP(b_.getInt32Ty(), base, index);
    return b_.CreateMaskedGather(vi_, ptrs, llvm::Align(4));
}

Value* TextureLowering::gather_f32(Value* base, Value* index) {
    Value* ptrs = b_.CreateInBoundsGEP(b_.getFloatTy(), base, index);
    return b_.CreateMaskedGather(vf_, ptrs, llvm::Align(4));
}

// A function of the module's own for code many call sites share (it is compiled once): not
// inlined, the fast calling convention, and the caller's target attributes, with an empty entry
// block for its body. Internal, not private: its local symbol lets SMASH_PERF_MAP and GDB name it.
llvm::Function* TextureLowering::declare_shared(const std::string& name, llvm::FunctionType* type) {
    llvm::Function* f = llvm::Function::Create(type, llvm::Function::InternalLinkage, name, m_);
    llvm::Function* caller = b_.GetInsertBlock()->getParent();
    for (const char* a : {"target-cpu", "target-features", "prefer-vector-width", "min-legal-vector-width"})
        if (caller->hasFnAttribute(a)) f->addFnAttr(caller->getFnAttribute(a));
    f->addFnAttr(llvm::Attribute::NoInline);
    f->setDoesNotThrow();
    f->setCallingConv(llvm::CallingConv::Fast);
    llvm::BasicBlock::Create(m_.getContext(), "entry", f);
    return f;
}

llvm::CallInst* TextureLowering::call_shared(llvm::Function* f, llvm::ArrayRef<Value*> args) {
    llvm::CallInst* call = b_.CreateCall(f, args);
    call->setCallingConv(llvm::CallingConv::Fast);
    call->setDoesNotThrow();
    return call;
}

}  // namespace smash::jit
