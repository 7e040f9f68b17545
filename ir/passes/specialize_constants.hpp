// specialize_constants: constant register blocks become immediate values.
#pragma once

#include <vector>

#include "smash/ir/link.hpp"
#include "smash/ir/program.hpp"

namespace smash::ir {

// Replaces the reads of every block's constant registers by its values (specialize_uniforms per
// block). Returns whether there was any block; run optimize() afterwards to fold what depended
// on them and unbind the blocks.
bool specialize_constants(Program& p, const std::vector<ConstantBlock>& constants);

}  // namespace smash::ir
