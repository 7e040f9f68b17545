// Checked mode (the paper's "test mode"): immediate-mode calls and vertex arrays compared with the
// bound vertex shader's declared inputs in number, order and kind; the first mismatch throws.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "smash/ir/program.hpp"

namespace smash::pipeline::detail {

// "Normal3f", "Param2us": the paper's name of a slot's type.
std::string slot_type_name(const ir::Slot& s);
std::string slot_type_name(ir::Semantic kind, int width);

// Parameter call number `param` (0-based) of vertex `vertex` supplies `width` floats of `kind`;
// `generic` (smParam*) matches any kind.
void check_param(const ir::Program& vs, size_t vertex, int param, ir::Semantic kind, int width, bool generic,
                 const char* call);
// The position call (smVertex*) after `params` parameter calls.
void check_vertex(const ir::Program& vs, size_t vertex, int params, int width, const char* call);
// Vertex arrays set since the last draw: `sizes[i]` floats per vertex for input i (0 where none
// was set for this draw).
void check_arrays(const ir::Program& vs, const std::vector<int>& sizes);

}  // namespace smash::pipeline::detail
