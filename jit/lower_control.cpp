// Structured control flow on lane masks: if/else/endif, loops with break, continue, the latch and
// the iteration limit.
#include <llvm/IR/Intrinsics.h>

#include "lowering.hpp"

namespace smash::jit {

using ir::Op;
using llvm::Value;

void Lowering::lower_control(const ir::Inst& i) {
    switch (i.op) {
    case Op::If: {
        Frame f{Op::If, exec_};
        f.cond = vals_[i.args[0]][0];
        f.else_check = block("else.check");
        f.merge = block("endif");
        auto* then_bb = block("then");
        Value* then_mask = b_.CreateAnd(exec_, f.cond);
        b_.CreateCondBr(any(then_mask), then_bb, f.else_check);
        b_.SetInsertPoint(then_bb);
        exec_ = then_mask;
        frames_.push_back(f);
        break;
    }
    case Op::Else: {
        Frame& f = frames_.back();
        b_.CreateBr(f.else_check);
        b_.SetInsertPoint(f.else_check);
        auto* else_bb = block("else");
        Value* else_mask = b_.CreateAnd(b_.CreateAnd(f.entry_exec, b_.CreateNot(f.cond)), loop_active());
        b_.CreateCondBr(any(else_mask), else_bb, f.merge);
        b_.SetInsertPoint(else_bb);
        exec_ = else_mask;
        f.has_else = true;
        break;
    }
    case Op::EndIf: {
        Frame f = frames_.back();
        frames_.pop_back();
        b_.CreateBr(f.merge);
        if (!f.has_else) {
            b_.SetInsertPoint(f.else_check);
            b_.CreateBr(f.merge);
        }
        b_.SetInsertPoint(f.merge);
        exec_ = b_.CreateAnd(f.entry_exec, loop_active());
        break;
    }
    case Op::Loop: {
        Frame f{Op::Loop, exec_};
        f.alive = entry_alloca(vbool_, "alive");
        f.cont = entry_alloca(vbool_, "cont");
        f.trips = entry_alloca(b_.getInt32Ty(), "trips");
        b_.CreateStore(exec_, f.alive);
        b_.CreateStore(b_.getInt32(0), f.trips);
        f.header = block("loop");
        f.merge = block("endloop");
        auto* body = block("body");
        b_.CreateBr(f.header);
        b_.SetInsertPoint(f.header);
        b_.CreateStore(llvm::ConstantInt::getFalse(vbool_), f.cont);
        Value* alive = b_.CreateLoad(vbool_, f.alive);
        b_.CreateCondBr(any(alive), body, f.merge);
        b_.SetInsertPoint(body);
        exec_ = alive;
        frames_.push_back(f);
        break;
    }
    case Op::Break: {
        Frame& f = innermost_loop();
        Value* leaving = b_.CreateAnd(exec_, vals_[i.args[0]][0]);
        b_.CreateStore(b_.CreateAnd(b_.CreateLoad(vbool_, f.alive), b_.CreateNot(leaving)), f.alive);
        exec_ = b_.CreateAnd(exec_, b_.CreateNot(leaving));
        break;
    }
    case Op::Continue: {
        Frame& f = innermost_loop();
        Value* skipping = b_.CreateAnd(exec_, vals_[i.args[0]][0]);
        b_.CreateStore(b_.CreateOr(b_.CreateLoad(vbool_, f.cont), skipping), f.cont);
        exec_ = b_.CreateAnd(exec_, b_.CreateNot(skipping));
        break;
    }
    case Op::Latch: {
        Frame& f = frames_.back();
        b_.CreateStore(llvm::ConstantInt::getFalse(vbool_), f.cont);
        exec_ = b_.CreateLoad(vbool_, f.alive);
        break;
    }
    case Op::EndLoop: {
        Frame f = frames_.back();
        frames_.pop_back();
        // The iteration limit: after loop_limit iterations the lanes still in the loop leave it
        // and are counted, so a runaway loop is reported instead of hanging.
        Value* trips = b_.CreateAdd(b_.CreateLoad(b_.getInt32Ty(), f.trips), b_.getInt32(1));
        b_.CreateStore(trips, f.trips);
        auto* over = block("loop.limit");
        b_.CreateCondBr(b_.CreateICmpUGE(trips, b_.getInt32(p_.loop_limit)), over, f.header);
        b_.SetInsertPoint(over);
        // Helper lanes (see run) are not counted.
        Value* stuck = b_.CreateBitCast(b_.CreateAnd(b_.CreateLoad(vbool_, f.alive), active_), b_.getIntNTy(width_));
        Value* count = b_.CreateZExt(b_.CreateUnaryIntrinsic(llvm::Intrinsic::ctpop, stuck), b_.getInt64Ty());
        b_.CreateStore(b_.CreateAdd(b_.CreateLoad(b_.getInt64Ty(), hits_), count), hits_);
        b_.CreateBr(f.merge);
        b_.SetInsertPoint(f.merge);
        exec_ = b_.CreateAnd(f.entry_exec, loop_active());
        break;
    }
    default: SMASH_ASSERT(false, "not a control marker");
    }
}

}  // namespace smash::jit
