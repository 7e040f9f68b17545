// drop_outputs: a program without some of its outputs.
#pragma once

#include <set>
#include <vector>

#include "smash/ir/program.hpp"

namespace smash::ir {

// Removes the outputs whose first word is in `words` and their Output statements; the remaining
// outputs close up, in order. Returns, for each old output word, its new word (-1: dropped).
// What only the dropped outputs needed stays until optimize() (dead-code elimination) runs.
std::vector<int> drop_outputs(Program& p, const std::set<int>& words);

}  // namespace smash::ir
