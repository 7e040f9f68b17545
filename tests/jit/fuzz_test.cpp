// The randomized differential fuzzer as a suite (fuzz.hpp): 2 000 random programs with control
// flow, JIT against the interpreter and the optimised program against the unoptimised one, plus
// directed tests for the bugs it found. SMASH_FUZZ_PROGRAMS and SMASH_FUZZ_SEED change the run;
// bench/fuzz runs longer ones at every width.
#include <gtest/gtest.h>

#include <atomic>
#include <bit>
#include <chrono>
#include <cstdlib>
#include <thread>

#include "fuzz.hpp"

namespace smash::fuzz {
namespace {

std::vector<int> host_widths() {
    std::vector<int> w;
    for (int width : {4, 8, 16})
        if (jit::width_supported(width)) w.push_back(width);
    return w;
}

uint64_t env_or(const char* name, uint64_t fallback) {
    const char* v = std::getenv(name);
    return v ? std::strtoull(v, nullptr, 0) : fallback;
}

// Compiling dominates (10-30 ms a kernel), so each program gets the accurate tier at one width,
// round robin, so that every width sees a share of the programs; every 4th also the fast tier at
// the next width, every 8th also its unoptimised form; every 3rd has its derivatives made
// analytic first (where they differentiate), as the pipeline does.
Plan plan_for(uint64_t k, const std::vector<int>& widths) {
    Plan plan;
    plan.widths = {widths[k % widths.size()]};
    if (k % 4 == 1) plan.fast_widths = {widths[(k + 1) % widths.size()]};
    plan.unoptimized_kernel = k % 8 == 3;
    plan.analytic_derivatives = k % 3 == 2;
    return plan;
}

TEST(Fuzz, RandomProgramsMatchTheInterpreter) {
    const uint64_t programs = env_or("SMASH_FUZZ_PROGRAMS", 2000);
    const uint64_t seed = env_or("SMASH_FUZZ_SEED", 0x5eed2024);
    const std::vector<int> widths = host_widths();
    ASSERT_FALSE(widths.empty());
    const auto start = std::chrono::steady_clock::now();
    std::vector<Result> results(programs);
    std::atomic<uint64_t> next{0};
    auto work = [&] {
        for (uint64_t k; (k = next++) < programs;) {
            const uint64_t s = program_seed(seed, k);
            char repro[160];
            std::snprintf(repro, sizeof repro, "SMASH_FUZZ_SEED=%#llx, program %llu; alone: fuzz --program-seed %#llx",
                          static_cast<unsigned long long>(seed), static_cast<unsigned long long>(k),
                          static_cast<unsigned long long>(s));
            results[k] = run_program(s, plan_for(k, widths), repro);
        }
    };
    std::vector<std::thread> threads;
    for (int t = 0; t < 2; ++t) threads.emplace_back(work);
    for (auto& t : threads) t.join();
    Stats total;
    int failures = 0;
    for (const Result& r : results) {
        total.add(r.stats);
        if (!r.ok && ++failures <= 5) ADD_FAILURE() << r.failure;
    }
    EXPECT_EQ(failures, 0) << failures << " of " << programs << " programs failed";
    const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::printf("[ fuzz     ] %llu programs (%.1f instructions each), %zu kernels (%.1f ms compile each), %.1f s\n",
                static_cast<unsigned long long>(programs), double(total.instructions) / programs, total.kernels,
                total.compile_ms / std::max<size_t>(total.kernels, 1), wall);
    std::printf("[ fuzz     ] %zu programs with ddx/ddy rewritten by ir::analytic_derivatives first\n", total.analytic);
    std::printf("[ fuzz     ] lanes judged %.1f%% (%zu tainted by an uncertain decision), components judged %.1f%%, "
                "%zu lanes hit the loop limit\n",
                100.0 * (total.lanes - total.lanes_tainted) / std::max<size_t>(total.lanes, 1), total.lanes_tainted,
                100.0 * (total.components - total.components_unknown) / std::max<size_t>(total.components, 1),
                total.limit_hits);
    // The bounds must stay useful: most components judged, few lanes lost to uncertain decisions.
    EXPECT_GT(total.components - total.components_unknown, total.components * 3 / 4);
    EXPECT_LT(total.lanes_tainted, total.lanes / 20);
}

// ---- What the fuzzer found, each reduced to a directed test. ----

using ir::Op;

ir::Program scalar_program(const char* name, int inputs) {
    ir::Program p;
    p.name = name;
    for (int k = 0; k < inputs; ++k) p.inputs.push_back({"in" + std::to_string(k), ir::Semantic::Param, 1, false, k});
    p.outputs.push_back({"out", ir::Semantic::Param, 1, false, 0});
    return p;
}

// Runs `p` optimised at every width on n lanes of input word 0 = lane + 1 (and word 1 = -lane);
// returns output word 0 per width.
std::vector<std::vector<float>> run_widths(const ir::Program& p, size_t n, const uint32_t* mask) {
    ir::Program opt = p;
    ir::optimize(opt);
    std::vector<std::vector<float>> in(p.input_words(), std::vector<float>(n));
    for (size_t l = 0; l < n; ++l) {
        in[0][l] = static_cast<float>(l + 1);
        if (in.size() > 1) in[1][l] = -static_cast<float>(l);
    }
    std::vector<const float*> in_ptrs;
    for (auto& w : in) in_ptrs.push_back(w.data());
    std::vector<std::vector<float>> results;
    for (int w : host_widths()) {
        std::vector<float> out(n, -7.0f);
        float* out_ptr = out.data();
        jit::compile(opt, {.width = w})->run_soa(in_ptrs.data(), &out_ptr, nullptr, n, mask);
        results.push_back(out);
    }
    return results;
}

// Masked-off lanes of a partly covered quad are helpers: ddx of a variable there must see the
// value the helper computed. Kernels ran no control flow and no stores in masked-off lanes, so the
// variable was undefined there (lane 1 got 11 instead of 3).
TEST(FuzzFound, HelperLanesFeedDerivativesOfVariables) {
    ir::Program p = scalar_program("helper_lanes", 1);
    p.depth = 1;
    ir::Builder b(p);
    const int v = b.variable(ir::Type::f32(1));
    const ir::ValueId x = b.input(0);
    b.marker(Op::If, b.binary(Op::Gt, x, b.constant(-1e30f)));
    b.store(v, b.binary(Op::Mul, x, x));
    b.marker(Op::EndIf);
    b.output(0, b.unary(Op::DerivX, b.load(v)));
    const uint32_t mask = 0xfffffffeu;  // lane 0, lane 1's partner, is a helper
    for (const auto& out : run_widths(p, 32, &mask)) {
        EXPECT_EQ(out[0], -7.0f) << "a helper lane's output was written";
        EXPECT_EQ(out[1], 2.0f * 2.0f - 1.0f * 1.0f);
        EXPECT_EQ(out[3], 4.0f * 4.0f - 3.0f * 3.0f);
    }
}

// A variable that no store reached reads 0, as in the interpreter, in every chunk: kernels left
// variables uninitialised (garbage, or the previous chunk's values).
TEST(FuzzFound, VariablesNoStoreReachedReadZero) {
    ir::Program p = scalar_program("unreached_variable", 1);
    ir::Builder b(p);
    const int v = b.variable(ir::Type::f32(1));
    const ir::ValueId x = b.input(0);
    b.marker(Op::If, b.binary(Op::Gt, x, b.constant(16.0f)));  // lanes 16.. store, the first chunk(s) not
    b.store(v, x);
    b.marker(Op::EndIf);
    b.output(0, b.load(v));
    for (const auto& out : run_widths(p, 40, nullptr))
        for (size_t l = 0; l < out.size(); ++l) EXPECT_EQ(out[l], l + 1 > 16 ? l + 1.0f : 0.0f) << "lane " << l;
}

// CSE merged the latch's `i + 1` constant into the same constant defined in the body after a
// continue; lanes that continued reach the latch without running it, so the interpreter read a
// stale 0 and the counter stopped. The optimised program must agree with the unoptimised one.
TEST(FuzzFound, CommonSubexpressionsDoNotReachAcrossTheLatch) {
    ir::Program p = scalar_program("cse_latch", 1);
    ir::Builder b(p);
    const int i = b.variable(ir::Type::f32(1)), sum = b.variable(ir::Type::f32(1));
    b.store(i, b.constant(0.0f));
    b.store(sum, b.constant(0.0f));
    b.marker(Op::Loop);
    const ir::ValueId iv = b.load(i);
    b.marker(Op::Break, b.binary(Op::Ge, iv, b.constant(5.0f)));
    b.marker(Op::Continue, b.binary(Op::Lt, iv, b.input(0)));
    b.store(sum, b.binary(Op::Add, b.load(sum), b.constant(1.0f)));
    b.marker(Op::Latch);
    b.store(i, b.binary(Op::Add, b.load(i), b.constant(1.0f)));
    b.marker(Op::EndLoop);
    b.output(0, b.load(sum));
    ir::Program opt = p;
    ir::optimize(opt);
    const ir::Interpreter before(p), after(opt);
    for (float x : {0.0f, 2.0f, 4.0f, 9.0f}) {
        const uint32_t word = std::bit_cast<uint32_t>(x);
        double r0 = 0, r1 = 0;
        EXPECT_EQ(before.run(&word, nullptr, &r0), 0);
        EXPECT_EQ(after.run(&word, nullptr, &r1), 0) << ir::print(opt);
        EXPECT_EQ(r0, std::max(0.0, 5.0 - std::ceil(x)));
        EXPECT_EQ(r1, r0) << "x = " << x << "\n" << ir::print(opt);
    }
}

// noise of NaN or infinite coordinates: kernels read them as 0; the interpreter converted NaN to
// int (undefined behaviour) and returned NaN, where noise promises [-1, 1].
TEST(FuzzFound, NoiseReadsNonFiniteCoordinatesAsZero) {
    ir::Program p = scalar_program("noise_nonfinite", 2);
    ir::Builder b(p);
    b.output(0, b.unary(Op::Noise, b.construct({b.input(0), b.input(1)})));
    const ir::Interpreter interp(p);
    const float values[] = {NAN, INFINITY, -INFINITY, 0.5f};
    for (float x : values) {
        const uint32_t in[2] = {std::bit_cast<uint32_t>(x), std::bit_cast<uint32_t>(0.25f)};
        double r = 0;
        interp.run(in, nullptr, &r);
        const double expected = std::isfinite(x) ? ir::reference_noise(x, 0.25, 0) : ir::reference_noise(0, 0.25, 0);
        EXPECT_EQ(r, expected) << "noise(" << x << ", 0.25)";
    }
}

}  // namespace
}  // namespace smash::fuzz
