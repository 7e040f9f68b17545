// Internal: the lowering's decisions that the interpreted tier must make the same way (no LLVM
// here: both the backend plugin and smash_jit's interpreter include it), so that interpreted and
// compiled kernels give the same bits.
#pragma once

#include <cmath>

#include "smash/ir/program.hpp"

namespace smash::jit {

// dot(normalize(a), normalize(b)) in the accurate tier is one fused cosine (MathLowering::cosine),
// which reads a and b; the normalizes are left to whoever else reads them.
inline bool fused_cosine(const ir::Program& p, const ir::Inst& i) {
    return i.op == ir::Op::Dot && p.tier == ir::Tier::Accurate && p.insts[i.args[0]].op == ir::Op::Normalize &&
           p.insts[i.args[1]].op == ir::Op::Normalize;
}

// A constant exponent pow takes by repeated squaring (MathLowering::integer_pow): an integer of at
// most 64 in magnitude.
inline bool integer_exponent(double e) { return std::fabs(e) <= 64 && e == std::floor(e); }

}  // namespace smash::jit
