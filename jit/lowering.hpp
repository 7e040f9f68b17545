// Internal: the Lowering class, which turns one ir::Program into the body of one SoA kernel
// function; its parts are in lower.cpp, lower_control.cpp, lower_value.cpp and lower_octave.cpp.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <set>
#include <utility>
#include <vector>

#include <llvm/IR/IRBuilder.h>
#include <llvm/IR/Module.h>

#include "math.hpp"
#include "smash/error.hpp"
#include "smash/ir/program.hpp"
#include "texture.hpp"

namespace smash::jit {

// One IR value in SoA form: a <W x float> (or <W x i1>) per component.
using Components = std::array<llvm::Value*, 4>;

// The kernel is one loop over chunks of W lanes (lower.cpp: run). Per chunk: masked loads of every
// input word (the tail mask keeps reads inside [0, n)), the program's body on component vectors,
// and masked stores under tail & active masks. All loads precede all stores, so in-place use
// (out[k] == in[k]) is safe without alias analysis.
//
// Control flow runs on masks (lower_control.cpp). `exec_` holds the lanes executing the current
// instruction. An if runs its then-part only when some executing lane takes it (and likewise its
// else-part), so a side no lane takes costs one mask test. A loop repeats while any lane is still in it; break and
// continue remove lanes from `alive` / add them to `cont`, and a lane that has left keeps its
// variables. Variables live in allocas, written with select(exec, new, old); LLVM's mem2reg turns
// them back into SSA. Values: lower_value.cpp; fractal/turbulence octaves: lower_octave.cpp.
class Lowering {
public:
    Lowering(const ir::Program& p, int width, llvm::Module& m, llvm::Function* fn)
        : p_(p), width_(width), ctx_(m.getContext()), b_(ctx_), alloca_b_(ctx_), math_(b_, m, width, p.tier),
          tex_(b_, m, math_, width, p.tier), fn_(fn), vals_(p.insts.size()) {
        vbool_ = llvm::FixedVectorType::get(b_.getInt1Ty(), width);
    }

    void run();

private:
    struct Frame {
        ir::Op kind;              // If or Loop
        llvm::Value* entry_exec;  // lanes executing when the region was entered
        llvm::Value* cond = nullptr;
        llvm::BasicBlock* else_check = nullptr;  // If: tests whether any lane takes the else-part
        llvm::BasicBlock* merge = nullptr;       // If: after endif; Loop: the exit
        llvm::BasicBlock* header = nullptr;      // Loop
        llvm::AllocaInst* alive = nullptr;       // Loop: lanes still in the loop
        llvm::AllocaInst* cont = nullptr;        // Loop: lanes that continued this iteration
        llvm::AllocaInst* trips = nullptr;       // Loop: iterations since entry
        bool has_else = false;
    };

    llvm::AllocaInst* entry_alloca(llvm::Type* t, const char* name) { return alloca_b_.CreateAlloca(t, nullptr, name); }
    llvm::BasicBlock* block(const char* name) { return llvm::BasicBlock::Create(ctx_, name, fn_); }
    llvm::Value* any(llvm::Value* mask) { return b_.CreateOrReduce(mask); }
    llvm::Value* all_true() { return llvm::ConstantInt::getTrue(vbool_); }
    // Lanes of the innermost loop that may still run this iteration.
    llvm::Value* loop_active() {
        for (auto it = frames_.rbegin(); it != frames_.rend(); ++it)
            if (it->kind == ir::Op::Loop)
                return b_.CreateAnd(b_.CreateLoad(vbool_, it->alive), b_.CreateNot(b_.CreateLoad(vbool_, it->cont)));
        return all_true();
    }
    Frame& innermost_loop() {
        for (auto it = frames_.rbegin(); it != frames_.rend(); ++it)
            if (it->kind == ir::Op::Loop) return *it;
        SMASH_ASSERT(false, "break/continue outside a loop passed the verifier");
    }

    void lower_control(const ir::Inst& i);
    void lower_value(size_t v);
    void lower_octave(size_t v);
    llvm::Value* output_value(llvm::Value* v);
    bool bits_kept(llvm::Value* v) const;

    const ir::Program& p_;
    int width_;
    llvm::LLVMContext& ctx_;
    llvm::IRBuilder<> b_, alloca_b_;
    MathLowering math_;
    TextureLowering tex_;
    llvm::Function* fn_;
    llvm::VectorType* vbool_;
    std::vector<Components> vals_;
    std::vector<std::array<llvm::AllocaInst*, 4>> vars_;
    std::vector<Frame> frames_;
    std::map<int, llvm::Value*> loaded_, out_ptr_;
    std::vector<std::pair<int, llvm::Value*>> stores_;
    std::set<llvm::Value*> passed_through_;  // input words and uniforms as loaded: their bits are kept
    llvm::Value* exec_ = nullptr;
    llvm::Value* active_ = nullptr;  // lanes in range whose mask bit is set: the ones counted and stored
    llvm::AllocaInst* hits_ = nullptr;
    llvm::AllocaInst* skips_ = nullptr;   // KernelCounters::octaves_skipped of this call
    std::vector<size_t> octave_grad_of_;  // Octave -> the OctaveGrad lowered with it (or none)
    std::vector<bool> lowered_early_;     // OctaveGrads lowered with their Octave
};

}  // namespace smash::jit
