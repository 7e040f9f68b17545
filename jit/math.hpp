// Internal: lowering of the IR's math ops to LLVM IR on <W x float> vectors, per precision tier.
// The accurate tier calls SLEEF's 1-ULP functions and gives the same bits at every width (on a CPU
// with FMA); the fast tier inlines the polynomials of fast_math.cpp (each with its error bound), and
// at width 16 uses AVX-512's rsqrt14 estimate. One class, its parts in math.cpp (dispatch, SLEEF),
// geometry.cpp, packing.cpp and fast_math.cpp.
#pragma once

#include <initializer_list>
#include <string>

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Module.h>

#include "smash/ir/op.hpp"
#include "smash/ir/program.hpp"

namespace smash::jit {

// Emits body() in a block entered only when some lane of `need` is set (a vector of i1).
// values[0..n) hold the results for when it is skipped; body() overwrites them with its own, and
// afterwards each is the phi of the two.
template <class Body>
void when_any(llvm::IRBuilder<>& b, llvm::Value* need, const char* name, llvm::Value** values, int n, Body body) {
    llvm::BasicBlock* from = b.GetInsertBlock();
    llvm::Function* f = from->getParent();
    llvm::BasicBlock* then = llvm::BasicBlock::Create(b.getContext(), name, f);
    llvm::BasicBlock* done = llvm::BasicBlock::Create(b.getContext(), std::string(name) + ".done", f);
    b.CreateCondBr(b.CreateOrReduce(need), then, done);
    b.SetInsertPoint(then);
    llvm::SmallVector<llvm::Value*, 8> skipped(values, values + n);
    body();
    llvm::BasicBlock* then_end = b.GetInsertBlock();
    b.CreateBr(done);
    b.SetInsertPoint(done);
    for (int i = 0; i < n; ++i) {
        llvm::PHINode* phi = b.CreatePHI(values[i]->getType(), 2);
        phi->addIncoming(skipped[i], from);
        phi->addIncoming(values[i], then_end);
        values[i] = phi;
    }
}

class MathLowering {
public:
    MathLowering(llvm::IRBuilder<>& b, llvm::Module& m, int width, ir::Tier tier);

    llvm::VectorType* vf() const { return vf_; }
    llvm::Value* splat(float v);

    // Elementwise float ops (Neg .. Pow, Clamp, Lerp) on one component vector each.
    llvm::Value* elementwise(ir::Op op, llvm::Value* a, llvm::Value* b, llvm::Value* c);
    llvm::Value* compare(ir::Op op, llvm::Value* a, llvm::Value* b);
    llvm::Value* dot(const llvm::Value* const* a, const llvm::Value* const* b, int n);
    llvm::Value* length(const llvm::Value* const* a, int n);
    void normalize(const llvm::Value* const* a, int n, llvm::Value** out);
    llvm::Value* cosine(const llvm::Value* const* a, const llvm::Value* const* b, int n);  // dot of normalizes
    void cross(const llvm::Value* const* a, const llvm::Value* const* b, llvm::Value** out);

    // log2 for texture LOD: the fast tier's inline log2 where the target has FMA, whatever the
    // tier (within 1 ULP: far finer than the 8 LOD-fraction bits docs/precision.md asks), else SLEEF's.
    llvm::Value* lod_log2(llvm::Value* x);
    // a * b + c: one FMA where the target has it (rounded once), else a multiply and an add.
    llvm::Value* mul_add(llvm::Value* a, llvm::Value* b, llvm::Value* c);

    // Param2us: a packed word (as float bits) to two floats, and back.
    void unpack_u16(llvm::Value* word, llvm::Value** lo_hi);
    llvm::Value* pack_u16(llvm::Value* lo, llvm::Value* hi);

private:
    llvm::Value* integer_pow(llvm::Value* x, llvm::Value* y);
    // Fast-tier building blocks (fast_math.cpp documents each one's error).
    llvm::Value* fast_exp2(llvm::Value* x);
    llvm::Value* fast_exp(llvm::Value* x);
    void log_parts(llvm::Value* x, llvm::Value** e, llvm::Value** p);
    llvm::Value* log_specials(llvm::Value* x, llvm::Value* r);
    llvm::Value* fast_log(llvm::Value* x);
    llvm::Value* fast_log2(llvm::Value* x);
    llvm::Value* fast_pow(llvm::Value* x, llvm::Value* y);
    void reduce_quadrant(llvm::Value* x, bool exact_quadrant, llvm::Value** r, llvm::Value** quadrant);
    void sincos_polynomials(llvm::Value* r, llvm::Value** s, llvm::Value** c);
    llvm::Value* fast_sincos(llvm::Value* x, bool cosine);
    llvm::Value* fast_tan(llvm::Value* x);
    llvm::Value* fast_rsqrt(llvm::Value* x, bool exact_residual);
    void round_to_int(llvm::Value* t, llvm::Value** k, llvm::Value** k_bits);
    llvm::Value* scale_by_pow2(llvm::Value* p, llvm::Value* k, llvm::Value* k_bits);
    llvm::Value* keep_in(llvm::Value* x, float lo, float hi);
    llvm::Value* fma(llvm::Value* a, llvm::Value* b, llvm::Value* c);
    llvm::Value* horner(llvm::Value* x, std::initializer_list<float> c);
    llvm::Value* ints(uint32_t v);
    llvm::Value* as_ints(llvm::Value* a);
    llvm::Value* as_floats(llvm::Value* a);
    llvm::Value* avx512(llvm::Intrinsic::ID id, std::initializer_list<llvm::Value*> args);

    llvm::Value* min_number(llvm::Value* a, llvm::Value* b);
    llvm::Value* max_number(llvm::Value* a, llvm::Value* b);
    void prescale(const llvm::Value* const* a, int n, llvm::Value** v, llvm::Value** inverse);
    // Ends the current block with a branch to `join` and goes on there with out[i] = a[i] where
    // control came from `from_a`, b[i] where it came from the block just ended (n float vectors).
    void join_from(llvm::BasicBlock* join, llvm::Value* const* a, llvm::BasicBlock* from_a, llvm::Value* const* b,
                   int n, llvm::Value** out);
    llvm::Value* sleef(ir::Op op, const char* ulp, llvm::Value* a, llvm::Value* b = nullptr);
    llvm::Value* sleef_trig(ir::Op op, llvm::Value* x);  // accurate trigonometric functions: per-lane reduction
    llvm::Value* intrinsic(llvm::Intrinsic::ID id, llvm::Value* a);
    llvm::Value* to_double(const llvm::Value* a);
    llvm::Value* to_float(llvm::Value* a);

    llvm::IRBuilder<>& b_;
    llvm::Module& m_;
    int width_;
    ir::Tier tier_;
    bool has_fma_ = false;
    bool own_fast_ = false;  // fast tier with the inline polynomials (needs FMA)
    bool avx512_ = false;    // width 16: AVX-512 getexp/getmant/scalef/rsqrt14/rcp14
    std::string isa_;
    llvm::VectorType* vf_;
    llvm::VectorType* vd_;
    llvm::VectorType* vi_;
};

}  // namespace smash::jit
