// The link of a vertex and a fragment program into the two programs a rasterizing pipeline runs:
// every IR transformation between a captured shader and its kernel, in one place, in order.
#pragma once

#include <vector>

#include "smash/ir/program.hpp"

namespace smash::ir {

// Constant register words known when the kernel is made (an attribute marked constant): the
// words [offset, offset + values.size()) of the program's uniforms.
struct ConstantBlock {
    int offset = 0;
    std::vector<float> values;
};

// `p` with the constant blocks folded in and optimised (`p` itself when there are none): what
// SmShader::compile compiles and a shader file holds.
Program specialize(const Program& p, const std::vector<ConstantBlock>& constants);

// Which unit a program runs on: fractal and turbulence octaves are band-limited by the pixel
// footprint in the fragment program (Program::band_limit) and written out as plain ops elsewhere.
enum class Stage { Vertex, Fragment };

// The first step of link_stages on its own, for the vertex units before the last: specialize,
// then the octaves for `stage`, optimised.
Program specialize_stage(const Program& p, const std::vector<ConstantBlock>& constants, Stage stage);

struct LinkOptions {
    std::vector<ConstantBlock> vertex_constants, fragment_constants;
    // Rewrite ddx/ddy of interpolated inputs by the chain rule (analytic_derivatives) where every
    // one can be: exact, and no 2x2 quads to shade.
    bool analytic_derivatives = true;
};

// Fragment input word `word` holds d/dx (axis 0) or d/dy (axis 1) of interpolated attribute
// LinkedStages::interp[attr].
struct LinkedDerivative {
    int word, attr, axis;
};

// The two programs the units run, and how the rasterizer feeds one from the other.
struct LinkedStages {
    Program vertex, fragment;
    int vertex_out_words = 0;      // the vertex program's outputs as run (unread ones dropped); position last
    int interp_words = 0;          // the vertex shader's outputs minus the position = fragment inputs before depth
    std::vector<int> interp;       // the fragment input words the fragment program reads
    std::vector<int> interp_src;   // for each, its word in the vertex program's outputs
    int skipped_words = 0;         // vertex output words not computed and not interpolated
    int depth_in = 0, pos_in = 0;  // the fragment inputs of depth and position
    // The fragment program's colour output and width; its depth and position outputs (-1: none,
    // or passed through and not stored: early_z).
    int color_out = 0, color_width = 3, depth_out = -1, pos_out = -1;
    bool pos_passthrough = true;  // the position output (if any) is the position input unchanged
    bool early_z = false;         // depth and position pass through unchanged: test before shading
    bool quads = false;           // the fragment program takes quad differences: shade 2x2 quads
    std::vector<LinkedDerivative> derivatives;
};

// Links the last vertex program and the fragment program, top to bottom: specialize
// (specialize_stage), derivatives (analytic_derivatives), drop the outputs nobody reads
// (drop_outputs: vertex outputs no fragment word reads; depth and position when they pass
// through), optimise, verify. Throws smash::Error naming the shader when the two do not fit
// (the position last among the vertex outputs, the fragment's last inputs depth and position,
// matching interpolated words, the colour first among the fragment outputs).
LinkedStages link_stages(const Program& vertex, const Program& fragment, const LinkOptions& options = {});

}  // namespace smash::ir
