// The IR passes, one per file under ir/passes/, and the pipeline that runs them in order.
#pragma once

#include "smash/ir/program.hpp"

namespace smash::ir {

// Evaluates pure ops whose operands are all constants (double precision, rounded once).
void fold_constants(Program& p);
// Algebraic identities that hold bit-exactly under IEEE rules (x*1, x-0, --x, swizzle chains).
void simplify(Program& p);
// Merges identical pure instructions.
void eliminate_common_subexpressions(Program& p);
// Drops instructions no output needs, then renumbers.
void eliminate_dead_code(Program& p);

// Replaces reads of constant registers [offset, offset + words) by the given values (an attribute
// marked constant). Run optimize() afterwards to fold what depended on them.
void specialize_uniforms(Program& p, int offset, int words, const float* values);

// For units without noise support: every Noise op becomes a lookup in `noise_texture` (a 3D,
// 1-channel, repeat-wrapped, linearly filtered texture holding one period, `period` noise units
// wide, of Perlin's noise). Binds the texture after the program's other constant registers.
void replace_noise_with_texture(Program& p, const TextureBinding& noise_texture, float period);

// For fragment programs run by a rasterizer that knows the interpolation planes: rewrites every
// DerivX/DerivY by forward-mode differentiation of its operand down to the inputs, whose
// derivatives become new inputs (Slot::derivative_of) appended after the others. Returns false,
// leaving the program unchanged, when some derivative's operand depends on an op it cannot
// differentiate (then the derivatives stay quad differences). Run optimize() afterwards.
bool analytic_derivatives(Program& p);

// For fragment programs with Program::band_limit set: gives every top-level Octave of frequency
// above 1 whose operands do not yet include one the pixel footprint of its point, sqrt(|ddx p|
// |ddy p|), so that it fades out above the pixel's frequency (Op::Octave). Octaves under control
// flow (derivatives are top-level only) and the first octave are left as they are. Returns
// whether it changed anything. Run before analytic_derivatives, then optimize().
bool band_limit_octaves(Program& p);
// Rewrites every Octave without a footprint as the plain ops that compute it (mul, noise, abs,
// mul): the program fractal() and turbulence() recorded before band limiting, instruction for
// instruction once optimised. Returns whether it changed anything.
bool expand_octaves(Program& p);
// Whether analytic_derivatives can differentiate v (its operand cone has only ops it knows).
bool has_analytic_derivative(const Program& p, ValueId v);

// verify → fold → simplify → CSE → DCE → verify. With SMASH_DUMP_IR set, prints the program
// after each pass to stderr.
void optimize(Program& p);

}  // namespace smash::ir
