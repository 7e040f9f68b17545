// smash_cache_child FIRST COUNT: compiles cache_program(k) for k = FIRST .. FIRST+COUNT-1 with the
// cache the environment names (SMASH_CACHE_DIR), checks each kernel against the interpreter on a
// few lanes, and prints "misses disk_hits refused stored bad load_ms compile_ms llvm", llvm being 1
// when LLVM (the backend plugin) is mapped in the process: the kernel cache tests run it as a separate process (a
// cold one), several at once on one directory. With a third argument SETTLED, the first SETTLED
// kernels' background builds (under SMASH_JIT_OPT=auto) finish before the rest are compiled, so that
// the process exits while builds of a warmed-up LLVM are still queued.
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "cache_programs.hpp"
#include "smash/ir/interpreter.hpp"
#include "smash/jit/kernel.hpp"

int main(int argc, char** argv) {
    if (argc != 3 && argc != 4) {
        std::fprintf(stderr, "usage: smash_cache_child FIRST COUNT [SETTLED]\n");
        return 2;
    }
    const int first = std::atoi(argv[1]), count = std::atoi(argv[2]), settled = argc == 4 ? std::atoi(argv[3]) : 0;
    int bad = 0;
    for (int i = first; i < first + count; ++i) {
        if (i == first + settled && settled > 0) smash::jit::wait_for_background_compiles();
        const float k = 1.0f + 0.125f * float(i);
        const smash::ir::Program p = smash::test::cache_program(k);
        const auto kernel = smash::jit::compile(p);
        float x[4] = {0.5f, -1.25f, 3.0f, 0.0f}, y[4] = {4.0f, -9.0f, 0.25f, 2.0f}, o[4] = {};
        const float* in[2] = {x, y};
        float* out[1] = {o};
        kernel->run_soa(in, out, nullptr, 4);
        for (int l = 0; l < 4; ++l) {
            const double want = std::sin(double(x[l]) * k) + std::sqrt(std::fabs(double(y[l]))) * k;
            if (!(std::fabs(o[l] - want) <= 1e-5 * (1 + std::fabs(want)))) ++bad;
        }
    }
    const smash::jit::CacheStats s = smash::jit::cache_stats();
    std::ifstream maps("/proc/self/maps");
    bool llvm = false;
    // LLVM is in the backend plugin (static components) or, built with SMASH_LLVM_SHARED, libLLVM.
    for (std::string line; std::getline(maps, line);)
        llvm = llvm || line.find("libsmash_jit_llvm") != std::string::npos || line.find("libLLVM") != std::string::npos;
    std::printf("%zu %zu %zu %zu %d %.3f %.3f %d\n", s.misses, s.disk_hits, s.refused, s.stored, bad, s.load_ms,
                s.compile_ms, llvm ? 1 : 0);
    return bad ? 1 : 0;
}
