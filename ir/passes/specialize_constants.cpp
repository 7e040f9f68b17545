#include "specialize_constants.hpp"

#include "smash/ir/passes.hpp"

namespace smash::ir {

bool specialize_constants(Program& p, const std::vector<ConstantBlock>& constants) {
    for (const ConstantBlock& b : constants) specialize_uniforms(p, b.offset, int(b.values.size()), b.values.data());
    return !constants.empty();
}

}  // namespace smash::ir
