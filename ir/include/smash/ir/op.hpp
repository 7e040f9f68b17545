// The IR's operations, each declared once (X-macro) with its properties and the semantics every
// backend must follow.
#pragma once

#include <cstdint>
#include <string_view>

namespace smash::ir {

// Semantics shared by all ops:
// - Lanes. A program describes one lane (one packet). Backends run many lanes at once; no op
//   looks at another lane (except ddx/ddy, within a 2x2 quad).
// - Elementwise. Float ops apply per component; their operands have equal types, except where
//   an entry says otherwise. The frontend broadcasts scalars with Swizzle before an op.
// - Precision. The interpreter evaluates every op in double precision from float operands: it
//   is the oracle. Kernels meet, per tier, the bound an entry gives (docs/precision.md has the
//   table and the stress cases). "Correctly rounded" holds in both tiers unless an entry says
//   otherwise; an ULP is one unit in the last place of the float nearest the reference.
// - Special values. IEEE 754 unless an entry says otherwise: NaN in, NaN out; no fast-math
//   flags. Kernels run without flush-to-zero: denormal inputs and results are kept in both tiers.
//
// X(Name, arity, mnemonic, flags, flops, lib):
// - arity: the number of operands; -1: 1 to 4.
// - flags (OpFlag, combined with |):
//     pure            the result depends only on the operands (no packet, register, texture or
//                     side effect): passes may fold, merge and move it
//     elementwise     per component, operands and result of one type (MathLowering::elementwise)
//     control         a structured control-flow marker
//     differentiable  ir::analytic_derivatives has a rule for it (Pow only with a constant or
//                     uniform exponent, Input only unpacked, Octave only with a constant or
//                     uniform weight: analytic_derivatives.cpp)
//     transcendental  a library-class function: SLEEF in the accurate tier, the fast tier's own
//                     polynomials (jit/fast_math.cpp) where the CPU has FMA
//     texture         reads a texture binding (Program::textures[slot])
//     noise           evaluates Perlin noise (value or gradient)
// - flops: (per result component, per component of the first operand, constant): the IEEE
//   basic operations (add, sub, mul, div, sqrt, min/max, compare) one evaluation counts, as
//   bench/roofline reads them; library functions, lookups and noise are counted apart.
// - lib: no_lib, or sleef(fn, variants): the SLEEF function the JIT calls (Sleef_<fn>f<W>_<ulp>
//   <isa>), u10 (1.0 ULP, the accurate tier) and with u10_u35 also u35 (3.5 ULP: the fast tier
//   on a CPU without FMA). jit/loader.cpp resolves exactly these entry points.
#define SMASH_IR_OPS(X)                                                                                       \
    /* ---- Leaves. */                                                                                        \
    /* imm[0..w) as the components; bit-exact (NaN payloads kept). */                                         \
    X(Const, 0, "const", pure | differentiable, (0, 0, 0), no_lib)                                            \
    /* Packet word `slot` onwards, w words, bits as stored; packed: one word holding two u16 */               \
    /* values (low half first) read as floats 0..65535. */                                                    \
    X(Input, 0, "input", differentiable, (0, 0, 0), no_lib)                                                   \
    /* Constant registers `slot`..`slot`+w, the same for all lanes; bits as stored. */                        \
    X(Uniform, 0, "uniform", differentiable, (0, 0, 0), no_lib)                                               \
    /* ---- Tuples. */                                                                                        \
    /* Concatenation of the operands' components, total <= 4; bits kept. */                                   \
    X(Construct, -1, "construct", pure | differentiable, (0, 0, 0), no_lib)                                   \
    /* Components swz[0..w) of the operand; also broadcast and extract; works on bool tuples too. */          \
    X(Swizzle, 1, "swizzle", pure | differentiable, (0, 0, 0), no_lib)                                        \
    /* ---- Arithmetic. */                                                                                    \
    /* -x: flips the sign bit, of zero and NaN too; exact. */                                                 \
    X(Neg, 1, "neg", pure | elementwise | differentiable, (0, 0, 0), no_lib)                                  \
    /* Correctly rounded in both tiers; never reassociated or contracted into an FMA. */                      \
    X(Add, 2, "add", pure | elementwise | differentiable, (1, 0, 0), no_lib)                                  \
    /* As add. */                                                                                             \
    X(Sub, 2, "sub", pure | elementwise | differentiable, (1, 0, 0), no_lib)                                  \
    /* As add: correctly rounded, never contracted; inf * 0 = NaN. */                                         \
    X(Mul, 2, "mul", pure | elementwise | differentiable, (1, 0, 0), no_lib)                                  \
    /* Accurate: correctly rounded. Fast: <= 2.5 ULP for |y| in [2^-126, 2^126] (does: correctly */           \
    /* rounded). x/0 = +-inf, 0/0 = NaN. */                                                                   \
    X(Div, 2, "div", pure | elementwise | differentiable, (1, 0, 0), no_lib)                                  \
    /* |x|: clears the sign bit (NaN stays NaN); exact. */                                                    \
    X(Abs, 1, "abs", pure | elementwise | differentiable, (1, 0, 0), no_lib)                                  \
    /* Rounds toward -inf; exact; floor(-0) = -0, infinities and NaN kept. */                                 \
    X(Floor, 1, "floor", pure | elementwise | differentiable, (1, 0, 0), no_lib)                              \
    /* x - floor(x), clamped below 1: in [0, 1) for finite x; NaN for inf. A tiny negative x, */              \
    /* whose x - floor(x) rounds to 1, gives 1 - 2^-24 (0x1.fffffep-1), the float nearest the */              \
    /* exact value in [0, 1). The same in both tiers. */                                                      \
    X(Frac, 1, "frac", pure | elementwise | differentiable, (2, 0, 0), no_lib)                                \
    /* IEEE minimumNumber: a NaN operand loses, in either position; min(-0, +0) = -0; exact. */               \
    X(Min, 2, "min", pure | elementwise | differentiable, (1, 0, 0), no_lib)                                  \
    /* IEEE maximumNumber: a NaN operand loses; max(-0, +0) = +0; exact. */                                   \
    X(Max, 2, "max", pure | elementwise | differentiable, (1, 0, 0), no_lib)                                  \
    /* min(max(x, lo), hi): clamp(NaN, lo, hi) = lo; lo > hi gives hi; exact. */                              \
    X(Clamp, 3, "clamp", pure | elementwise | differentiable, (2, 0, 0), no_lib)                              \
    /* lerp(a, b, t) = a + t*(b - a), each of the three ops rounded (no FMA) in both tiers. */                \
    X(Lerp, 3, "lerp", pure | elementwise | differentiable, (3, 0, 0), no_lib)                                \
    /* Accurate: correctly rounded. Fast: <= 3 ULP (does: correctly rounded, the same */                      \
    /* instruction). sqrt(-0) = -0, sqrt(inf) = inf, sqrt(x < 0) = NaN. */                                    \
    X(Sqrt, 1, "sqrt", pure | elementwise | differentiable, (1, 0, 0), no_lib)                                \
    /* 1/sqrt(x): rsqrt(+0) = +inf, rsqrt(-0) = -inf, rsqrt(inf) = 0, never NaN for x >= 0. */                \
    /* Accurate: <= 1.5 ULP (does: a double 1/sqrt rounded once, < 0.5 ULP + 2^-29). Fast: */                 \
    /* <= 2 ULP (does: < 1.5 ULP at 4 and 8 lanes, float sqrt and divide; < 1.1 at 16, rsqrt14 */             \
    /* and a Newton step). */                                                                                 \
    X(Rsqrt, 1, "rsqrt", pure | elementwise, (2, 0, 0), no_lib)                                               \
    /* e^x. Accurate: <= 1 ULP. Fast: <= 3 + 2|x| ULP. Overflow gives +inf, underflow 0 or a */               \
    /* denormal (no exponent wrap-around); exp(-inf) = 0, exp(inf) = inf. */                                  \
    X(Exp, 1, "exp", pure | elementwise | differentiable | transcendental, (0, 0, 0), sleef(exp, u10))        \
    /* 2^x, as exp; exp2 of an integer is exact in the fast tier. */                                          \
    X(Exp2, 1, "exp2", pure | elementwise | differentiable | transcendental, (0, 0, 0), sleef(exp2, u10_u35)) \
    /* Natural log. Accurate: <= 1 ULP. Fast: < 2^-21 absolute on [0.5, 2], <= 3 ULP outside. */              \
    /* log(+-0) = -inf, log(x < 0) = NaN, log(inf) = inf. */                                                  \
    X(Log, 1, "log", pure | elementwise | differentiable | transcendental, (0, 0, 0), sleef(log, u10_u35))    \
    /* log2, with log's bounds and special values; log2 of a power of two is exact (fast tier). */            \
    X(Log2, 1, "log2", pure | elementwise | differentiable | transcendental, (0, 0, 0), sleef(log2, u10_u35)) \
    /* Any |x|; |result| <= 1; sin(+-inf) = NaN; sin(+-0) = +-0. Accurate: <= 1 ULP, the same bits */         \
    /* at every width. Fast: <= 2^-11 absolute on [-pi, pi], <= |x| 2^-12 outside; the reduction */           \
    /* ends at |x| = 2^22: beyond, the result is one of 0, +-1, with no significant bits (the */              \
    /* bound there, |x| 2^-12, is > 1000). */                                                                 \
    X(Sin, 1, "sin", pure | elementwise | differentiable | transcendental, (0, 0, 0), sleef(sin, u10_u35))    \
    /* As sin; cos(+-0) = 1, cos(+-inf) = NaN. */                                                             \
    X(Cos, 1, "cos", pure | elementwise | differentiable | transcendental, (0, 0, 0), sleef(cos, u10_u35))    \
    /* sin(x)/cos(x), any |x|; tan(+-0) = +-0, tan(+-inf) = NaN; a float is never a pole, so the */           \
    /* result is finite for finite x. Accurate: <= 1 ULP, the same bits at every width. Fast: */              \
    /* <= max(4 ULP, 2^-48 |x| (1 + tan^2 x) absolute: the reduction's error in the argument */               \
    /* through tan's slope) for |x| < 2^22; beyond, like sin and cos, the reduction ends and the */           \
    /* result is +-0 or +-inf, with no significant bits. */                                                   \
    X(Tan, 1, "tan", pure | elementwise | differentiable | transcendental, (0, 0, 0), sleef(tan, u10_u35))    \
    /* C99 powf special values: pow(x, 0) = 1 (even for NaN), pow(1, y) = 1, pow(0, y<0) = inf, */            \
    /* negative base: signed for integer y, NaN otherwise. Accurate: <= 1 ULP. Fast: as */                    \
    /* exp2(y log2 x) with the fast log2 and exp2 (about 1.85 (1 + |y log2 x|) ULP). A constant */            \
    /* integer exponent |n| <= 64: repeated squaring in double, <= 0.5 ULP in both tiers. */                  \
    X(Pow, 2, "pow", pure | elementwise | differentiable | transcendental, (0, 0, 0), sleef(pow, u10))        \
    /* ---- Geometry: operands are tuples of equal width; the result width is given. */                       \
    /* f32x1. Accurate: products and sums in component order, each rounded, no FMA: */                        \
    /* <= gamma_n sum |x_i y_i| (gamma_n = nu/(1 - nu), u = 2^-24). Fast: FMAs, <= 2 gamma_n. */              \
    X(Dot, 2, "dot", pure | differentiable, (0, 2, -1), no_lib)                                               \
    /* f32x3 operands and result; each component a difference of rounded products (both tiers). */            \
    X(Cross, 2, "cross", pure, (3, 0, 0), no_lib)                                                             \
    /* f32x1, sqrt(dot(x, x)) without overflow or underflow. Accurate: <= 2 ULP (does: in double, */          \
    /* rounded once). Fast: <= 6 ULP (pre-scaled by a power of two). */                                       \
    X(Length, 1, "length", pure | differentiable, (0, 2, 0), no_lib)                                          \
    /* x / length(x); the zero vector gives the zero vector, also when |x|^2 under- or overflows; */          \
    /* infinite components give NaN. Accurate: <= 2.5 ULP per component (does: in double, rounded */          \
    /* once, the same bits at every width). Fast: <= 4 ULP (pre-scaled, times a float 1/sqrt). */             \
    X(Normalize, 1, "normalize", pure | differentiable, (0, 3, 1), no_lib)                                    \
    /* ---- Screen-space derivatives (fragment lanes are quad-major: lanes 4q..4q+3 are the 2x2 */            \
    /* pixel quad q, x fastest). The difference to the other pixel in the quad's row/column; */               \
    /* 0 where a lane has no quad (the interpreter's single-lane run). Top level only. The */                 \
    /* pipeline rewrites derivatives of interpolated inputs into exact per-pixel ones */                      \
    /* (ir::analytic_derivatives) and then shades no helper lanes. One subtraction, rounded. */               \
    X(DerivX, 1, "ddx", pure, (1, 0, 0), no_lib)                                                              \
    X(DerivY, 1, "ddy", pure, (1, 0, 0), no_lib)                                                              \
    /* ---- Textures: `slot` indexes Program::textures; the same in both tiers. */                            \
    /* (dx, dy) -> f32x1 mip level log2(max(|dx|, |dy|) in texels) from the coordinate's */                   \
    /* derivatives, from a log2 within 1 ULP; 0 for zero derivatives; clamped to [0, levels - 1]. */          \
    X(Lod, 2, "lod", texture, (0, 0, 0), no_lib)                                                              \
    /* (coord, lod): the filtered texel, f32 x channels. 1D/2D/3D: coordinates in [0, 1) per */               \
    /* texture size, wrapped per axis; cube: an unnormalised direction. NaN coordinates read */               \
    /* texel 0 of the wrap; fp32 weights, the sub-texel position in float. */                                 \
    X(Sample, 2, "sample", texture, (0, 0, 0), no_lib)                                                        \
    /* ---- Noise: Perlin's improved noise (2002 reference: permutation, fade, 12 gradients). */              \
    /* f32x1 in [-1, 1] from a 1-4 component point (non-finite components read as 0): 1-3 */                  \
    /* components are Perlin's 3D noise (missing ones 0), 4 the 4D extension */                               \
    /* (ir::reference_noise4); period 256 in each axis. Accurate: <= 2^-20 absolute against */                \
    /* ir::reference_noise. Fast: <= 2^-11. */                                                                \
    X(Noise, 1, "noise", pure | differentiable | noise, (0, 0, 0), no_lib)                                    \
    /* d noise(p) / d p_i per component of p (0 where noise reads a non-finite component as 0); */            \
    /* within 2e-5 absolute of the reference gradient in both tiers. */                                       \
    X(NoiseGrad, 1, "noise_grad", pure | noise, (0, 0, 0), no_lib)                                            \
    /* One octave of fractal/turbulence: operands (p, alpha) or (p, alpha, footprint); imm[0] */              \
    /* = the frequency f, imm[1] = 1 for |noise| (turbulence), 0 for noise (fractal), imm[2] */               \
    /* = m, the mean of g(noise) (0 for fractal). g(n) = |n| or n; p is f32x1..4, alpha and */                \
    /* footprint f32x1. Without footprint: alpha * g(noise(f p)), each step as the plain ops */               \
    /* (mul, noise, abs, mul) compute it. With it (band limited, docs/precision.md): x = f * */               \
    /* footprint, w = 1 if !(x > 1/2) (also NaN), 0 if x >= 1, else 1 - s^2 (3 - 2s) with */                  \
    /* s = 2x - 1; alpha * (w g(n) + (1 - w) m). Where w = 0 in every lane of a step, the */                  \
    /* noise is not evaluated (alpha m; kernels count the lanes: KernelCounters). Bounds: */                  \
    /* noise's, times |alpha|, plus the weight's float rounding (the same in both tiers). */                  \
    X(Octave, -1, "octave", pure | differentiable | noise, (0, 0, 0), no_lib)                                 \
    /* d octave / d p per component of p, w held constant: alpha w g'(n) f grad noise(f p), */                \
    /* g' = -1 where n < 0 for |noise|, else 1; 0 where w = 0. */                                             \
    X(OctaveGrad, -1, "octave_grad", pure | noise, (0, 0, 0), no_lib)                                         \
    /* ---- Comparisons: float operands, bool result of the same width; exact; false on NaN */                \
    /* but ne. */                                                                                             \
    X(Lt, 2, "lt", pure, (1, 0, 0), no_lib)                                                                   \
    X(Le, 2, "le", pure, (1, 0, 0), no_lib)                                                                   \
    X(Gt, 2, "gt", pure, (1, 0, 0), no_lib)                                                                   \
    X(Ge, 2, "ge", pure, (1, 0, 0), no_lib)                                                                   \
    X(Eq, 2, "eq", pure, (1, 0, 0), no_lib)                                                                   \
    X(Ne, 2, "ne", pure, (1, 0, 0), no_lib)                                                                   \
    /* ---- Logic on bool tuples, per component (both operands always evaluated). */                          \
    X(And, 2, "and", pure | elementwise, (0, 0, 0), no_lib)                                                   \
    X(Or, 2, "or", pure | elementwise, (0, 0, 0), no_lib)                                                     \
    X(Not, 1, "not", pure | elementwise, (0, 0, 0), no_lib)                                                   \
    /* cond ? a : b per component; cond is a bool tuple of a's width; bits of a or b kept. */                 \
    X(Select, 3, "select", pure | differentiable, (0, 0, 0), no_lib)                                          \
    /* ---- Statements. */                                                                                    \
    /* Writes the operand to packet words `slot`..; packed: rounds to nearest (ties to even), */              \
    /* clamps to 0..65535, NaN -> 0, two values in one word. Accurate tier: a NaN that */                     \
    /* arithmetic made is stored as the default quiet NaN (0x7fc00000), so that its bits do not */            \
    /* depend on the SIMD width; data passed through keeps its bits. */                                       \
    X(Output, 1, "output", 0, (0, 0, 0), no_lib)                                                              \
    /* ---- Variables: Program::vars[slot], for values assigned under control flow; every */                  \
    /* variable starts at 0 in every lane. */                                                                 \
    /* The variable's current value in this lane. */                                                          \
    X(Load, 0, "load", 0, (0, 0, 0), no_lib)                                                                  \
    /* Sets the variable in the lanes that execute the store. */                                              \
    X(Store, 1, "store", 0, (0, 0, 0), no_lib)                                                                \
    /* ---- Structured control flow. Markers nest like brackets; a value defined inside a region */           \
    /* is used only inside it. Lanes run the region's code only while active; kernels run */                  \
    /* a side no active lane takes not at all. */                                                             \
    /* Bool operand: lanes where it is false skip to else/endif. */                                           \
    X(If, 1, "if", control, (0, 0, 0), no_lib)                                                                \
    X(Else, 0, "else", control, (0, 0, 0), no_lib)                                                            \
    X(EndIf, 0, "endif", control, (0, 0, 0), no_lib)                                                          \
    /* Runs the body again until every lane has left; at most Program::loop_limit iterations */               \
    /* per entry, then the lanes still in the loop leave it and are counted as limit hits. */                 \
    X(Loop, 0, "loop", control, (0, 0, 0), no_lib)                                                            \
    /* Lanes where the bool operand is true leave the innermost loop. */                                      \
    X(Break, 1, "break", control, (0, 0, 0), no_lib)                                                          \
    /* Lanes where it is true skip to the innermost loop's latch. */                                          \
    X(Continue, 1, "continue", control, (0, 0, 0), no_lib)                                                    \
    /* Where continuing lanes rejoin (a for loop's increment follows). */                                     \
    X(Latch, 0, "latch", control, (0, 0, 0), no_lib)                                                          \
    X(EndLoop, 0, "endloop", control, (0, 0, 0), no_lib)

enum class Op : uint8_t {
#define SMASH_X(name, arity, mnemonic, flags, flops, lib) name,
    SMASH_IR_OPS(SMASH_X)
#undef SMASH_X
};

inline constexpr int op_count = 0
#define SMASH_X(name, arity, mnemonic, flags, flops, lib) +1
    SMASH_IR_OPS(SMASH_X)
#undef SMASH_X
    ;

// The flags column's names.
struct OpFlag {
    static constexpr uint32_t pure = 1u << 0;
    static constexpr uint32_t elementwise = 1u << 1;
    static constexpr uint32_t control = 1u << 2;
    static constexpr uint32_t differentiable = 1u << 3;
    static constexpr uint32_t transcendental = 1u << 4;
    static constexpr uint32_t texture = 1u << 5;
    static constexpr uint32_t noise = 1u << 6;
};

// The flops column: per_result * the result's width + per_operand * the first operand's width
// + constant.
struct OpFlops {
    int per_result = 0, per_operand = 0, constant = 0;
};

// The lib column: SLEEF's function name (empty for none), and whether its 3.5-ULP variant is
// called too.
struct OpLibrary {
    std::string_view sleef;
    bool fast_variant = false;
};

struct OpInfo {
    std::string_view name;
    int arity;
    uint32_t flags;
    OpFlops flops;
    OpLibrary library;
};

namespace detail {
// clang-format 14 reads the braces below as blocks and breaks each line in two.
// clang-format off
#define SMASH_IR_OP_FLOPS(r, o, c) OpFlops{r, o, c}
#define SMASH_IR_OP_LIB_no_lib OpLibrary{}
#define SMASH_IR_OP_LIB_sleef(fn, variants) SMASH_IR_OP_LIB_##variants(#fn)
#define SMASH_IR_OP_LIB_u10(fn) OpLibrary{fn, false}
#define SMASH_IR_OP_LIB_u10_u35(fn) OpLibrary{fn, true}
// clang-format on
// The flags column is read in the scope of OpFlag's members (a base class), so that its bare
// names cannot collide with anything in smash::ir.
struct OpTable : OpFlag {
    static constexpr OpInfo ops[] = {
#define SMASH_X(name, arity, mnemonic, flags, flops, lib) \
    OpInfo{mnemonic, arity, flags, SMASH_IR_OP_FLOPS flops, SMASH_IR_OP_LIB_##lib},
        SMASH_IR_OPS(SMASH_X)
#undef SMASH_X
    };
};
#undef SMASH_IR_OP_FLOPS
#undef SMASH_IR_OP_LIB_no_lib
#undef SMASH_IR_OP_LIB_sleef
#undef SMASH_IR_OP_LIB_u10
#undef SMASH_IR_OP_LIB_u10_u35
}  // namespace detail

// Every SLEEF entry the ops call, as SMASH_SLEEF_ENTRY(fn, ulp) (fn and ulp tokens: sin, u10),
// which the includer defines: SMASH_IR_SLEEF_ENTRIES expands it once per (function, variant).
#define SMASH_IR_SLEEF_OF(name, arity, mnemonic, flags, flops, lib) SMASH_IR_SLEEF_##lib
#define SMASH_IR_SLEEF_no_lib
#define SMASH_IR_SLEEF_sleef(fn, variants) SMASH_IR_SLEEF_##variants(fn)
#define SMASH_IR_SLEEF_u10(fn) SMASH_SLEEF_ENTRY(fn, u10)
#define SMASH_IR_SLEEF_u10_u35(fn) SMASH_SLEEF_ENTRY(fn, u10) SMASH_SLEEF_ENTRY(fn, u35)
#define SMASH_IR_SLEEF_ENTRIES SMASH_IR_OPS(SMASH_IR_SLEEF_OF)

constexpr const OpInfo& op_info(Op op) { return detail::OpTable::ops[static_cast<int>(op)]; }
constexpr bool op_has(Op op, uint32_t flag) { return (op_info(op).flags & flag) != 0; }

// Number of operands, or -1 for 1 to 4.
constexpr int op_arity(Op op) { return op_info(op).arity; }
constexpr std::string_view op_name(Op op) { return op_info(op).name; }
// Looks an op up by mnemonic; returns false if there is none.
bool op_from_name(std::string_view name, Op& out);

// Ops whose result depends only on the operands (no packet, register, texture or side effect).
constexpr bool op_is_pure(Op op) { return op_has(op, OpFlag::pure); }
// Structured control-flow markers (If .. EndLoop).
constexpr bool op_is_control(Op op) { return op_has(op, OpFlag::control); }
// Ops evaluated per component with operands and result of one type.
constexpr bool op_is_elementwise(Op op) { return op_has(op, OpFlag::elementwise); }
// Ops ir::analytic_derivatives differentiates (some only under the conditions OpFlag lists).
constexpr bool op_is_differentiable(Op op) { return op_has(op, OpFlag::differentiable); }
// Library-class functions (SLEEF in the accurate tier).
constexpr bool op_is_transcendental(Op op) { return op_has(op, OpFlag::transcendental); }
// The IEEE basic operations one evaluation counts (the flops column) for the given result and
// first-operand widths.
constexpr int op_flops(Op op, int result_width, int operand_width) {
    const OpFlops& f = op_info(op).flops;
    return f.per_result * result_width + f.per_operand * operand_width + f.constant;
}

}  // namespace smash::ir
