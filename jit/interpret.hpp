// Internal: the interpreted tier (Optimization::Interpret). An optimised ir::Program prepared for
// smash's own SIMD interpreter, which runs it 64 lanes a pass with the JIT's lowering op for op
// (the same IEEE operations in the same order, the same SLEEF builds, the same masks), so its
// results are the compiled kernels' bit for bit. Preparing takes microseconds and needs no LLVM:
// it serves the first draws while the background compiles the Full kernel.
//
// Where it cannot promise that (the fast tier, whose polynomials differ per width; a width whose
// SLEEF build no copy here calls), prepare() says why and the caller compiles a Quick kernel instead.
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "smash/ir/program.hpp"
#include "smash/jit/kernel.hpp"

namespace smash::jit {

namespace interp {

inline constexpr int block = 64;  // lanes per pass: a register is 64 floats

// Which of smash's copies of the interpreter runs it: the instruction set of the kernels' width
// (16 lanes AVX-512, 8 AVX2 and FMA, 4 the SSE4.1 baseline), calling the SLEEF build the JIT's
// kernels call at that width.
enum class Isa : uint8_t { V4, V3, Base };

// One step of the interpreted program. Registers are indices into the pass's register file;
// a value's components may share registers with other values (swizzles, constructs, inputs,
// uniforms and constants are not copied).
struct Instr {
    ir::Op op = ir::Op::Const;
    uint8_t width = 0;      // result components (Output, Store: the operand's)
    uint8_t arg_width = 0;  // the first operand's components
    bool cosine = false;    // Dot of two Normalizes: the fused accurate cosine (src: their operands)
    bool packed = false;    // Input/Output: two u16 in one word
    uint8_t kept = 0;       // Output: bit c set where component c keeps its bits (no NaN made here)
    int32_t slot = -1;      // Output word, texture index, variable
    int32_t jump = -1;      // If: its Else or EndIf; Else: its EndIf; Loop: its EndLoop; EndLoop: its Loop
    int32_t dst[4] = {-1, -1, -1, -1};
    int32_t src[3][4] = {{-1, -1, -1, -1}, {-1, -1, -1, -1}, {-1, -1, -1, -1}};
    int32_t exponent[4] = {};  // Pow: the constant integer exponent per component (see int_pow)
    uint8_t int_pow = 0;       // Pow: bit c set where component c's exponent is such a constant
    float imm[3] = {};         // Octave, OctaveGrad: frequency, |noise| (1) or noise (0), mean
};

}  // namespace interp

class Interpreted {
public:
    interp::Isa isa = interp::Isa::Base;
    int width = 0;  // the SLEEF build's lanes (the kernels' width it stands for)
    std::vector<interp::Instr> code;
    int registers = 0;
    std::vector<std::pair<int32_t, float>> constants;   // register, value (all lanes)
    std::vector<std::pair<int32_t, int32_t>> uniforms;  // register, constant register
    std::vector<std::pair<int32_t, int32_t>> inputs;    // register, packet word
    std::vector<std::pair<int32_t, int32_t>> outputs;   // staging register, packet word
    std::vector<int32_t> variables;                     // every component register of every variable
    std::vector<ir::TextureBinding> textures;
    uint32_t loop_limit = 0;
    bool derivatives = false;  // helper lanes run everything (see jit::KernelFn)
    bool fma = false;          // the JIT's mul_add is a fused multiply-add on this host
    uint8_t sleef_build = 0;   // of the copy's SLEEF builds: 4 lanes: 0 avx2128 (FMA), 1 sse4
    int max_depth = 0;         // control-flow nesting
};

// The interpreted form of `p` at `width` lanes, or null with `why` saying what it cannot run.
std::shared_ptr<const Interpreted> prepare_interpreted(const ir::Program& p, int width, std::string* why);

namespace interp {
// The copies (interpret_v4.cpp, interpret_v3.cpp, interpret_base.cpp).
using Run = uint64_t(const Interpreted& k, const float* const* in, float* const* out, const float* uniforms, uint64_t n,
                     const uint32_t* mask, KernelCounters* counters);
namespace v4 {
Run run;
}
namespace v3 {
Run run;
}
namespace base {
Run run;
}
}  // namespace interp

}  // namespace smash::jit
