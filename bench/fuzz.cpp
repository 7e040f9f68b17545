// The differential fuzzer's long run (tests/jit/fuzz.hpp): random programs with control flow,
// every kernel judged against the interpreter within propagated error bounds.
//
//   fuzz [--programs N] [--seed S] [--threads T] [--one-width] [--keep-going]
//   fuzz --program-seed X [--dump]      reruns one program (as a failure report names it)
//
// By default every program runs at every width the host supports in the accurate tier, every
// other one also in the fast tier at every width, every 4th also unoptimised. Exits 1 on a
// mismatch, after printing the program, its optimised form and the seed that reproduces it.
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <thread>

#include "../tests/jit/fuzz.hpp"

using namespace smash;

namespace {

void usage() {
    std::fprintf(stderr, "usage: fuzz [--programs N] [--seed S] [--threads T] [--one-width] [--keep-going]\n"
                         "       fuzz --program-seed X [--dump]\n");
    std::exit(2);
}

}  // namespace

int main(int argc, char** argv) {
    // Compiles measured from scratch, never from the disk cache (bench/startup measures that).
    smash::jit::set_cache_options({false, "", 0});
    uint64_t programs = 20000, seed = 1, one_seed = 0;
    bool single = false, dump = false, one_width = false, keep_going = false;
    int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&] {
            if (i + 1 >= argc) usage();
            return std::strtoull(argv[++i], nullptr, 0);
        };
        if (a == "--programs") programs = value();
        else if (a == "--seed") seed = value();
        else if (a == "--threads") threads = static_cast<int>(value());
        else if (a == "--program-seed") one_seed = value(), single = true;
        else if (a == "--dump") dump = true;
        else if (a == "--one-width") one_width = true;
        else if (a == "--keep-going") keep_going = true;
        else usage();
    }
    std::vector<int> widths;
    for (int w : {4, 8, 16})
        if (jit::width_supported(w)) widths.push_back(w);
    if (widths.empty()) {
        std::fprintf(stderr, "fuzz: no supported SIMD width\n");
        return 2;
    }
    auto plan_for = [&](uint64_t k) {
        fuzz::Plan plan;
        plan.widths = one_width ? std::vector<int>{widths[k % widths.size()]} : widths;
        if (single || k % 2 == 1)
            plan.fast_widths = one_width ? std::vector<int>{widths[(k + 1) % widths.size()]} : widths;
        plan.unoptimized_kernel = single || k % 4 == 3;
        return plan;
    };
    char repro[128];
    if (single) {
        if (dump) {
            fuzz::Generator gen(one_seed);
            std::printf("%s", ir::print(gen.generate("fuzz").program).c_str());
        }
        std::snprintf(repro, sizeof repro, "fuzz --program-seed %#llx", static_cast<unsigned long long>(one_seed));
        const fuzz::Result r = fuzz::run_program(one_seed, plan_for(0), repro);
        std::printf("%s\n", r.ok ? "ok" : r.failure.c_str());
        return r.ok ? 0 : 1;
    }

    const auto start = std::chrono::steady_clock::now();
    std::atomic<uint64_t> next{0};
    std::atomic<bool> stop{false};
    std::mutex mutex;
    fuzz::Stats total;
    uint64_t failures = 0;
    auto work = [&] {
        for (uint64_t k; !stop && (k = next++) < programs;) {
            const uint64_t s = fuzz::program_seed(seed, k);
            char rep[160];
            std::snprintf(rep, sizeof rep, "fuzz --program-seed %#llx   (program %llu of --seed %#llx)",
                          static_cast<unsigned long long>(s), static_cast<unsigned long long>(k),
                          static_cast<unsigned long long>(seed));
            const fuzz::Result r = fuzz::run_program(s, plan_for(k), rep);
            std::lock_guard lock(mutex);
            total.add(r.stats);
            if (!r.ok) {
                ++failures;
                std::printf("FAIL %s\n", r.failure.c_str());
                std::fflush(stdout);
                if (!keep_going) stop = true;
            }
            if (total.programs % 1000 == 0) {
                std::fprintf(stderr, "%llu programs, %llu failures\n", static_cast<unsigned long long>(total.programs),
                             static_cast<unsigned long long>(failures));
            }
        }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t) pool.emplace_back(work);
    for (auto& t : pool) t.join();
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("fuzz: seed %#llx, %zu programs (%.1f instructions each), %zu kernels at widths",
                static_cast<unsigned long long>(seed), total.programs,
                double(total.instructions) / std::max<size_t>(total.programs, 1), total.kernels);
    for (int w : widths) std::printf(" %d", w);
    std::printf(" on %s, %.1f ms compile each, %.1f s on %d threads\n", jit::host_cpu().c_str(),
                total.compile_ms / std::max<size_t>(total.kernels, 1), wall, threads);
    std::printf("fuzz: lanes judged %.2f%% (%zu tainted by an uncertain decision), components judged %.2f%%, "
                "%zu lanes hit the loop limit; %llu failures\n",
                100.0 * (total.lanes - total.lanes_tainted) / std::max<size_t>(total.lanes, 1), total.lanes_tainted,
                100.0 * (total.components - total.components_unknown) / std::max<size_t>(total.components, 1),
                total.limit_hits, static_cast<unsigned long long>(failures));
    return failures ? 1 : 0;
}
