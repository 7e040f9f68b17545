// ddx/ddy across the 2x2 pixel quads of quad-major fragment lanes.
#include "texture.hpp"

namespace smash::jit {

using llvm::Value;

// Coarse-per-row derivatives over the quad: ddx = v[x=1] - v[x=0] in the lane's row, ddy likewise
// down the lane's column, so both pixels of a row (column) share one value.
Value* TextureLowering::derivative(ir::Op op, Value* v) {
    const int bit = op == ir::Op::DerivX ? 1 : 2;
    llvm::SmallVector<int, 16> hi, lo;
    for (int l = 0; l < width_; ++l) hi.push_back(l | bit), lo.push_back(l & ~bit);
    return b_.CreateFSub(b_.CreateShuffleVector(v, hi), b_.CreateShuffleVector(v, lo));
}

}  // namespace smash::jit
