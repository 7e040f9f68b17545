// The IR's operations, listed once (X-macro), with the semantics every backend must follow.
#pragma once

#include <cstdint>
#include <string_view>

namespace smash::ir {

// Semantics shared by all ops:
// - Lanes. A program describes one lane (one packet). Backends run many lanes at once; no op
//   looks at another lane.
// - Elementwise. Float ops apply per component; their operands have equal types, except where
//   an entry says otherwise. The frontend broadcasts scalars with Swizzle before an op.
// - Precision. The interpreter evaluates every op in double precision from float operands: it
//   is the oracle. Kernels meet the bounds in docs/precision.md for the program's tier.
// - Special values. IEEE 754 unless an entry says otherwise. Kernels run without
//   flush-to-zero: denormal inputs and results are kept in both tiers.
//
// X(Name, arity, mnemonic). Arity -1: 1 to 4 operands.
#define SMASH_IR_OPS(X)                                                                     \
    /* Leaves. */                                                                           \
    X(Const, 0, "const")     /* imm[0..w) as the components; bit-exact (NaN payloads kept) */ \
    X(Input, 0, "input")     /* packet word `slot` onwards, w words; packed: one word holding */ \
                             /* two u16 values (low half first) read as floats 0..65535 */     \
    X(Uniform, 0, "uniform") /* constant registers `slot`..`slot`+w, the same for all lanes */ \
    /* Tuples. */                                                                           \
    X(Construct, -1, "construct") /* concatenation of the operands' components, total <= 4 */ \
    X(Swizzle, 1, "swizzle")      /* components swz[0..w) of the operand; also broadcast and */ \
                                  /* extract; works on bool tuples too */                   \
    /* Arithmetic. */                                                                       \
    X(Neg, 1, "neg")   /* -x; flips the sign of zero and NaN */                             \
    X(Add, 2, "add")   /* correctly rounded; never reassociated in the accurate tier */     \
    X(Sub, 2, "sub")                                                                        \
    X(Mul, 2, "mul")                                                                        \
    X(Div, 2, "div")   /* accurate: correctly rounded; fast: <= 2.5 ULP; x/0 = inf, 0/0 = NaN */ \
    X(Abs, 1, "abs")                                                                        \
    X(Floor, 1, "floor")                                                                    \
    X(Frac, 1, "frac") /* x - floor(x), clamped below 1: in [0, 1) for finite x; NaN for inf. */ \
                       /* A tiny negative x, whose x - floor(x) rounds to 1, gives 1 - 2^-24 */ \
                       /* (0x1.fffffep-1), the float nearest the exact value in [0, 1) */       \
    X(Min, 2, "min")   /* IEEE minimumNumber: a NaN operand loses; min(-0, +0) = -0 */      \
    X(Max, 2, "max")   /* IEEE maximumNumber: a NaN operand loses; max(-0, +0) = +0 */      \
    X(Clamp, 3, "clamp") /* min(max(x, lo), hi): clamp(NaN, lo, hi) = lo; lo > hi gives hi */ \
    X(Lerp, 3, "lerp")   /* lerp(a, b, t) = a + t*(b - a) */                                \
    X(Sqrt, 1, "sqrt")   /* accurate: correctly rounded; sqrt(-0) = -0, sqrt(x<0) = NaN */  \
    X(Rsqrt, 1, "rsqrt") /* 1/sqrt(x): rsqrt(+0) = +inf, rsqrt(-0) = -inf, rsqrt(inf) = 0. */ \
                         /* Accurate: a double 1/sqrt rounded once. Fast: < 1.5 ULP at 4 and 8 */ \
                         /* lanes (float sqrt, divide), < 1.1 at 16 (rsqrt14, Newton step) */     \
    X(Exp, 1, "exp")                                                                        \
    X(Exp2, 1, "exp2")                                                                      \
    X(Log, 1, "log")   /* log(0) = -inf, log(x<0) = NaN, log(inf) = inf */                  \
    X(Log2, 1, "log2")                                                                      \
    X(Sin, 1, "sin")   /* any |x|; |result| <= 1; sin(inf) = NaN; sin(+-0) = +-0. Fast tier: */ \
                       /* the reduction ends at |x| = 2^22; beyond, the result is one of 0, */  \
                       /* +-1, with no significant bits (the bound there, |x| 2^-12, is > 1000) */ \
    X(Cos, 1, "cos")                                                                        \
    X(Pow, 2, "pow")   /* C99 powf special values: pow(x, 0) = 1, pow(0, y<0) = inf, */     \
                       /* negative base: signed for integer y, NaN otherwise */             \
    /* Geometry: operands are tuples of equal width; the result width is given. */          \
    X(Dot, 2, "dot")             /* f32x1; sum in component order, no FMA contraction */    \
    X(Cross, 2, "cross")         /* f32x3 operands and result */                           \
    X(Length, 1, "length")       /* f32x1, sqrt(dot(x, x)) without overflow or underflow */ \
    X(Normalize, 1, "normalize") /* x / length(x); the zero vector gives the zero vector, */ \
                                 /* also when |x|^2 under- or overflows. Accurate: in double, */ \
                                 /* rounded once, the same bits at every width */                \
    /* Screen-space derivatives (fragment lanes are quad-major: lanes 4q..4q+3 are the 2x2 */ \
    /* pixel quad q, x fastest). The difference to the other pixel in the quad's row/column; */ \
    /* 0 where a lane has no quad (the interpreter's single-lane run). Top level only. The */  \
    /* pipeline rewrites derivatives of interpolated inputs into exact per-pixel ones */       \
    /* (ir::analytic_derivatives) and then shades no helper lanes. */                          \
    X(DerivX, 1, "ddx")                                                                     \
    X(DerivY, 1, "ddy")                                                                     \
    /* Textures: `slot` indexes Program::textures. */                                        \
    X(Lod, 2, "lod")       /* f32x1 mip level log2(max(|dx|, |dy|) in texels) from the */    \
                           /* coordinate's derivatives; 0 for zero derivatives; clamped to */ \
                           /* [0, levels - 1] */                                            \
    X(Sample, 2, "sample") /* (coord, lod): the filtered texel, f32 x channels. 1D/2D/3D: */  \
                           /* coordinates in [0, 1) per texture size, wrapped per axis; cube: */ \
                           /* an unnormalised direction. NaN coordinates read texel 0 of the */ \
                           /* wrap; fp32 weights */                                          \
    /* Noise: Perlin's improved noise (2002 reference: permutation, fade, 12 gradients). */  \
    X(Noise, 1, "noise")   /* f32x1 in [-1, 1] from a 1-4 component point (non-finite */      \
                           /* components read as 0): 1-3 components are */                   \
                           /* Perlin's 3D noise (missing ones 0), 4 the 4D extension */       \
                           /* (ir::reference_noise4); period 256 in each axis */              \
    X(NoiseGrad, 1, "noise_grad") /* d noise(p) / d p_i per component of p (0 where noise */  \
                                  /* reads a non-finite component as 0) */                  \
    /* One octave of fractal/turbulence: operands (p, alpha) or (p, alpha, footprint); imm[0] */ \
    /* = the frequency f, imm[1] = 1 for |noise| (turbulence), 0 for noise (fractal), imm[2] */ \
    /* = m, the mean of g(noise) (0 for fractal). g(n) = |n| or n; p is f32x1..4, alpha and */   \
    /* footprint f32x1. Without footprint: alpha * g(noise(f p)), each step as the plain ops */ \
    /* (mul, noise, abs, mul) compute it. With it (band limited, docs/precision.md): x = f * */   \
    /* footprint, w = 1 if !(x > 1/2) (also NaN), 0 if x >= 1, else 1 - s^2 (3 - 2s) with */    \
    /* s = 2x - 1; alpha * (w g(n) + (1 - w) m). Where w = 0 in every lane of a step, the */   \
    /* noise is not evaluated (alpha m; kernels count the lanes: KernelCounters). */           \
    X(Octave, -1, "octave")                                                                 \
    X(OctaveGrad, -1, "octave_grad") /* d octave / d p per component of p, w held constant: */ \
                                     /* alpha w g'(n) f grad noise(f p), g' = -1 where n < 0 */ \
                                     /* for |noise|, else 1; 0 where w = 0 */                  \
    /* Comparisons: float operands, bool result of the same width; false on NaN but Ne. */  \
    X(Lt, 2, "lt")                                                                          \
    X(Le, 2, "le")                                                                          \
    X(Gt, 2, "gt")                                                                          \
    X(Ge, 2, "ge")                                                                          \
    X(Eq, 2, "eq")                                                                          \
    X(Ne, 2, "ne")                                                                          \
    /* Logic on bool tuples. */                                                             \
    X(And, 2, "and")                                                                        \
    X(Or, 2, "or")                                                                          \
    X(Not, 1, "not")                                                                        \
    X(Select, 3, "select") /* cond ? a : b per component; cond is a bool tuple of a's width */ \
    /* Statements. */                                                                       \
    X(Output, 1, "output") /* writes the operand to packet words `slot`..; packed: rounds to */ \
                           /* nearest, clamps to 0..65535, NaN -> 0, two values in one word */ \
    /* Variables: Program::vars[slot], for values assigned under control flow; every */     \
    /* variable starts at 0 in every lane. */                                               \
    X(Load, 0, "load")     /* the variable's current value in this lane */                  \
    X(Store, 1, "store")   /* sets the variable in the lanes that execute the store */      \
    /* Structured control flow. Markers nest like brackets; a value defined inside a region */ \
    /* is used only inside it. Lanes run the region's code only while active; kernels run */  \
    /* a side no active lane takes not at all. */                                            \
    X(If, 1, "if")         /* bool operand: lanes where it is false skip to else/endif */   \
    X(Else, 0, "else")                                                                      \
    X(EndIf, 0, "endif")                                                                    \
    X(Loop, 0, "loop")     /* runs the body again until every lane has left; at most */     \
                           /* Program::loop_limit iterations per entry, then the lanes still */ \
                           /* in the loop leave it and are counted as limit hits */          \
    X(Break, 1, "break")   /* lanes where the bool operand is true leave the innermost loop */ \
    X(Continue, 1, "continue") /* lanes where it is true skip to the innermost loop's latch */ \
    X(Latch, 0, "latch")   /* where continuing lanes rejoin (a for loop's increment follows) */ \
    X(EndLoop, 0, "endloop")

enum class Op : uint8_t {
#define SMASH_X(name, arity, mnemonic) name,
    SMASH_IR_OPS(SMASH_X)
#undef SMASH_X
};

inline constexpr int op_count = 0
#define SMASH_X(name, arity, mnemonic) +1
    SMASH_IR_OPS(SMASH_X)
#undef SMASH_X
    ;

// Number of operands, or -1 for 1 to 4.
int op_arity(Op op);
std::string_view op_name(Op op);
// Looks an op up by mnemonic; returns false if there is none.
bool op_from_name(std::string_view name, Op& out);

// Ops whose result depends only on the operands (no packet, register or side effect).
bool op_is_pure(Op op);
// Structured control-flow markers (If .. EndLoop).
bool op_is_control(Op op);
// Ops evaluated per component with operands and result of one type.
bool op_is_elementwise(Op op);

}  // namespace smash::ir
