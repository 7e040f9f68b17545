// The narrow kernel interface: compile an optimised ir::Program into a native SIMD kernel and run
// it on structure-of-arrays lanes or on packets. No LLVM type appears here.
#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "smash/ir/program.hpp"
#include "smash/jit/cache.hpp"

namespace smash::jit {

// The kernel ABI. Shades lanes [0, n): in[k] points to the n values of input word k, out[k] to
// the n values of output word k (a packed word holds its two u16 in the float's bits). `uniforms`
// holds Program::uniform_words() floats. `mask`, when not null, has one bit per lane
// (lane i is bit i % 32 of mask[i / 32]); inactive lanes leave their outputs untouched. When the
// program takes derivatives (ddx/ddy), inactive lanes in [0, n) are helper lanes: they run the
// whole program so that their quad neighbours see their values, and only their outputs are kept.
// Returns the number of lanes a loop forced out at Program::loop_limit (0 normally). `counters`,
// when not null, receives the work the kernel skipped (added to what it holds).
// Kernels are re-entrant: any number of threads may call one kernel at once (each with counters
// of its own).
struct KernelCounters {
    // Lanes x octaves of fractal/turbulence (Op::Octave) not evaluated: the octave was faded out
    // in every lane of its SIMD step. Lanes in [0, n) with their mask bit set are counted.
    uint64_t octaves_skipped = 0;
};
using KernelFn = uint64_t (*)(const float* const* in, float* const* out, const float* uniforms, uint64_t n,
                              const uint32_t* mask, KernelCounters* counters);

// How a kernel with no cache entry is made. All give the same results bit for bit: the kernels'
// LLVM IR carries no fast-math flags, so no pass or instruction selection may change a result, and
// the interpreter runs the lowering's own operations; only the time to make it and its speed differ.
enum class Optimization : uint8_t {
    Auto,       // Interpret now (Quick where the interpreter cannot run the program), Full in a
                // background thread; Kernel::successor() then holds it
    Quick,      // SROA, EarlyCSE and SimplifyCFG, then the fast instruction selector and register
                // allocator (FastISel, -O0 code generation): about 40% of Full's compile time
    Full,       // LLVM -O3 and the optimising code generator
    Interpret,  // smash's SIMD interpreter of the optimised program, no LLVM: ready in well under
                // a millisecond. Accurate tier at the widths interpreted_width() accepts, without
                // noise ops; other programs get Quick. Asked for alone, it skips the disk cache
                // and starts no background compile (benchmarks: the interpreter's own speed)
};
const char* to_string(Optimization o);
// SMASH_JIT_OPT=quick|full|auto|interpret forces one for every compile (benchmarks); otherwise
// `requested`.
Optimization effective_optimization(Optimization requested);

struct Options {
    int width = 0;  // SIMD lanes per step: 4, 8 or 16; 0 picks the widest the host runs
    Optimization optimization = Optimization::Full;
};

// Lanes per step the host supports best: 16 with AVX-512, 8 with AVX2, 4 otherwise.
int host_width();
bool width_supported(int width);
// The host CPU as LLVM names it (e.g. "znver5"). Loads the LLVM backend if no compile has yet.
std::string host_cpu();
// Whether the interpreter runs kernels of `width` lanes on this CPU (the widths whose SLEEF build
// it calls: 16 with AVX-512, 8 with AVX2 and FMA, 4 on any CPU smash runs on).
bool interpreted_width(int width);

class Interpreted;  // a program prepared for the interpreter (jit/interpret.hpp)
uint64_t run_interpreted(const Interpreted& k, const float* const* in, float* const* out, const float* uniforms,
                         uint64_t n, const uint32_t* mask, KernelCounters* counters);

class Kernel {
public:
    KernelFn fn = nullptr;  // null for an interpreted kernel
    int width = 0;
    Optimization optimization = Optimization::Full;  // Quick, Full or Interpret: how it was made
    ir::Program program;                             // the optimised program this kernel runs
    double compile_ms = 0;  // time to make it ready: lowering, optimisation, code generation and
                            // linking, or (from_disk) reading, verifying and linking its cached object
    bool from_disk = false;
    std::shared_ptr<void> code;  // the linked machine code: freed with the last copy of this kernel
    size_t code_bytes = 0;       // its relocatable object's size
    std::string object;          // that object, kept for Full kernels (shader files carry it)
    std::string key;             // the cache key: SHA-256 of the program text, tier, width, CPU, LLVM, smash
    std::shared_ptr<const Interpreted> interpreted;  // what the interpreter runs (Interpret), else null

    // A Quick or interpreted kernel made under Optimization::Auto: the Full kernel of the same program once
    // the background compile has finished (null before, and for every other kernel). Callers
    // swap at a point of their choosing; the pipeline does between draws.
    std::shared_ptr<const Kernel> successor() const;
    void set_successor(std::shared_ptr<const Kernel> next) const;

    // SoA: see KernelFn. Returns the lanes forced out of a loop at the iteration limit.
    uint64_t run_soa(const float* const* in, float* const* out, const float* uniforms, size_t n,
                     const uint32_t* mask = nullptr, KernelCounters* counters = nullptr) const {
        return fn ? fn(in, out, uniforms, n, mask, counters)
                  : run_interpreted(*interpreted, in, out, uniforms, n, mask, counters);
    }
    // AoS: n packets of input_words() words each, `in_stride` words apart; results to `out`,
    // `out_stride` words apart. Transposes blocks of packets to SoA and back.
    uint64_t run_packets(const uint32_t* in, size_t in_stride, uint32_t* out, size_t out_stride, const float* uniforms,
                         size_t n) const;

private:
    mutable std::mutex successor_mutex_;
    mutable std::shared_ptr<const Kernel> successor_;
};

// Waits until every background compile queued so far has finished (tests, benchmarks).
void wait_for_background_compiles();

// Compiles the kernel for an optimised program, or finds it: kept in this process, or as a verified
// object in the disk cache (smash/jit/cache.hpp). Thread-safe: the caches and the JIT are shared by
// the whole process. Throws smash::Error if the width is unsupported.
std::shared_ptr<const Kernel> compile(const ir::Program& optimized, const Options& options = {});

// Compiles several programs at once: those found in the caches or run by the interpreter one after
// another, then those LLVM compiles in parallel threads (a vertex and fragment shader pair costs
// about one compile instead of two). Results in the programs' order.
std::vector<std::shared_ptr<const Kernel>> compile_all(const std::vector<const ir::Program*>& programs,
                                                       const Options& options = {});

}  // namespace smash::jit
