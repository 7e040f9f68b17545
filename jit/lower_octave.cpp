// One fractal/turbulence octave (and its gradient): plain, or band limited with the noise skipped
// where no lane keeps part of it.
#include <cstdint>

#include <llvm/IR/Intrinsics.h>

#include "lowering.hpp"

namespace smash::jit {

using ir::Op;
using llvm::Value;

// Op::Octave (and the OctaveGrad paired with it, or an OctaveGrad alone). Plain (no footprint):
// the ops the expanded form runs, in its order (mul, noise, abs, mul), so the bits are the same.
// Band limited: the weight per lane, then the noise in a block of its own that a step enters only
// when some executing lane keeps part of the octave; a step that skips it counts its lanes. A lane
// whose weight is 0 gets alpha * m on both paths (0 * g + 1 * m is m exactly), so what a lane
// gets does not depend on its neighbours: frames stay the same at every SIMD width.
void Lowering::lower_octave(size_t v) {
    const ir::Inst& i = p_.insts[v];
    const bool is_grad = i.op == Op::OctaveGrad;
    const size_t grad = is_grad ? v : octave_grad_of_[v];
    const bool want_value = !is_grad, want_grad = grad != SIZE_MAX;
    const int n = p_.insts[i.args[0]].type.width;
    const float f = i.imm[0], m = i.imm[2];
    const bool absolute = i.imm[1] != 0;
    const Components& p = vals_[i.args[0]];
    Value* alpha = vals_[i.args[1]][0];
    Value* one = math_.splat(1.0f);
    Value* zero = math_.splat(0.0f);

    // The octave in the lanes that evaluate it; w null: weight 1 (plain).
    auto evaluate = [&](Value* w, Value* drop, Value*& value, Value** gradient) {
        Value* q[4] = {nullptr, nullptr, nullptr, nullptr};
        for (int c = 0; c < n; ++c) q[c] = f == 1.0f ? p[c] : b_.CreateFMul(p[c], math_.splat(f));
        Value* noise = (want_value || absolute) ? tex_.noise(q, n) : nullptr;
        if (want_value) {
            Value* g = absolute ? math_.elementwise(Op::Abs, noise, nullptr, nullptr) : noise;
            value = w ? b_.CreateFMul(alpha, b_.CreateFAdd(b_.CreateFMul(w, g),
                                                           b_.CreateFMul(b_.CreateFSub(one, w), math_.splat(m))))
                      : b_.CreateFMul(alpha, g);
        }
        if (want_grad) {
            Value* g[4] = {nullptr, nullptr, nullptr, nullptr};
            tex_.noise_gradient(q, n, g);
            Value* coef = w ? b_.CreateFMul(alpha, w) : alpha;
            if (absolute) coef = b_.CreateSelect(b_.CreateFCmpOLT(noise, zero), b_.CreateFNeg(coef), coef);
            coef = b_.CreateFMul(coef, math_.splat(f));
            for (int c = 0; c < n; ++c) {
                gradient[c] = b_.CreateFMul(coef, g[c]);
                if (drop) gradient[c] = b_.CreateSelect(drop, zero, gradient[c]);
            }
        }
    };

    Value* value = nullptr;
    Value* gradient[4] = {nullptr, nullptr, nullptr, nullptr};
    if (i.nargs == 2) {
        evaluate(nullptr, nullptr, value, gradient);
    } else {
        Value* x = b_.CreateFMul(math_.splat(f), vals_[i.args[2]][0]);
        Value* keep = b_.CreateFCmpULE(x, math_.splat(0.5f));  // also NaN: the plain sum
        Value* drop = b_.CreateFCmpOGE(x, one);
        Value* s = b_.CreateFSub(b_.CreateFMul(math_.splat(2.0f), x), one);
        Value* fade = b_.CreateFSub(
            one,
            b_.CreateFMul(b_.CreateFMul(s, s), b_.CreateFSub(math_.splat(3.0f), b_.CreateFMul(math_.splat(2.0f), s))));
        Value* w = b_.CreateSelect(keep, one, b_.CreateSelect(drop, zero, fade));
        auto* eval_bb = block("octave");
        auto* skip_bb = block("octave.skip");
        auto* merge = block("octave.done");
        b_.CreateCondBr(any(b_.CreateAnd(exec_, b_.CreateNot(drop))), eval_bb, skip_bb);
        b_.SetInsertPoint(eval_bb);
        Value* eval_value = nullptr;
        Value* eval_gradient[4] = {nullptr, nullptr, nullptr, nullptr};
        evaluate(w, drop, eval_value, eval_gradient);
        llvm::BasicBlock* eval_end = b_.GetInsertBlock();
        b_.CreateBr(merge);
        b_.SetInsertPoint(skip_bb);
        Value* skip_value = want_value ? b_.CreateFMul(alpha, math_.splat(m)) : nullptr;
        if (want_value) {  // an OctaveGrad alone is not counted: its octave was
            Value* lanes = b_.CreateBitCast(b_.CreateAnd(exec_, active_), b_.getIntNTy(width_));
            Value* count = b_.CreateZExt(b_.CreateUnaryIntrinsic(llvm::Intrinsic::ctpop, lanes), b_.getInt64Ty());
            b_.CreateStore(b_.CreateAdd(b_.CreateLoad(b_.getInt64Ty(), skips_), count), skips_);
        }
        b_.CreateBr(merge);
        b_.SetInsertPoint(merge);
        auto phi = [&](Value* a, Value* b) {
            llvm::PHINode* ph = b_.CreatePHI(a->getType(), 2);
            ph->addIncoming(a, eval_end);
            ph->addIncoming(b, skip_bb);
            return ph;
        };
        if (want_value) value = phi(eval_value, skip_value);
        if (want_grad)
            for (int c = 0; c < n; ++c) gradient[c] = phi(eval_gradient[c], zero);
    }
    if (want_value) vals_[v][0] = value;
    if (want_grad)
        for (int c = 0; c < n; ++c) vals_[grad][c] = gradient[c];
}

}  // namespace smash::jit
