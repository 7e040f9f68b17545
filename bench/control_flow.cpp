// Does a branch no lane takes cost (near) nothing, and a divergent one about both sides?
// Four shaders over the same lanes: a cheap part alone (a normalize, a dot and a divide), the
// cheap part plus an expensive SmIF body (24 transcendentals) no lane takes, the same with half
// the lanes taking it (alternating lanes, and runs of 16 so that whole SIMD chunks agree), and
// the expensive body unconditionally.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <vector>

#include <smash/smash.hpp>

using namespace smash;

namespace {

// Few enough lanes that inputs and outputs stay in L2: the question is compute, not bandwidth.
constexpr size_t lanes = 1 << 12;

enum class Variant { Cheap, NeverTaken, Divergent, Always };

// The expensive body: a chain of 24 transcendental ops.
template <class V>
auto expensive(const V& x) {
    SmExpr<SmKind::Param, 1> t = x;
    for (int k = 0; k < 8; ++k) t = sin(t * 1.3) + cos(t * 0.7) + exp(t * 0.01);
    return t;
}

SmShader make(Variant v) {
    SmShader s = SmBeginShader(0);
    {
        SmInputParam1f x, sel;
        SmOutputParam1f o;
        // The cheap part: a short lighting-like chain (normalize, dot, a divide), always run.
        SmRegParam3f d = SmParam3f(x, 1.0 - x, 0.5);
        o = (normalize(d) | SmParam3f(0.6, 0.0, 0.8)) / (1.0 + (d | d));
        if (v == Variant::Always) {
            o += expensive(x);
        } else if (v != Variant::Cheap) {
            // clang-format off
            SmIF(sel > 0.5); {
                o += expensive(x);
            } SmENDIF();
            // clang-format on
        }
    }
    SmEndShader();
    return s;
}

struct Data {
    std::vector<float> x, sel, out;
    explicit Data(int selected_pattern) : x(lanes), sel(lanes), out(lanes) {
        for (size_t i = 0; i < lanes; ++i) {
            x[i] = 0.001f * static_cast<float>(i % 1000);
            // 0: no lane, 1: alternating lanes, 2: alternating runs of 16 (whole chunks agree).
            sel[i] = selected_pattern == 0 ? 0.0f : selected_pattern == 1 ? float(i % 2) : float((i / 16) % 2);
        }
    }
};

void run(benchmark::State& state, Variant v, int pattern) {
    SmShader s = make(v);
    ShaderKernel k = s.compile();
    Data d(pattern);
    const float* in[] = {d.x.data(), d.sel.data()};
    float* out[] = {d.out.data()};
    for (auto _ : state) {
        k.run(in, out, lanes, nullptr);
        benchmark::DoNotOptimize(d.out.data());
    }
    state.SetItemsProcessed(static_cast<int64_t>(state.iterations() * lanes));
}

}  // namespace

int main(int argc, char** argv) {
    struct Case {
        const char* name;
        Variant v;
        int pattern;
    };
    const Case cases[] = {{"cheap", Variant::Cheap, 0},
                          {"if_never_taken", Variant::NeverTaken, 0},
                          {"if_50pct_alternating", Variant::Divergent, 1},
                          {"if_50pct_runs_of_16", Variant::Divergent, 2},
                          {"always_both_sides", Variant::Always, 0}};
    for (const Case& c : cases)
        benchmark::RegisterBenchmark(c.name, [c](benchmark::State& st) { run(st, c.v, c.pattern); })
            ->MinTime(0.2)
            ->Unit(benchmark::kMicrosecond);
    benchmark::Initialize(&argc, argv);
    benchmark::RunSpecifiedBenchmarks();

    // The summary: the same kernels timed again here, alternating, so the ratios come from one
    // placement of the vCPUs (medians of 15 rounds).
    std::vector<ShaderKernel> kernels;
    std::vector<Data> data;
    for (const Case& c : cases) {
        kernels.push_back(make(c.v).compile());
        data.emplace_back(c.pattern);
    }
    const int n = sizeof cases / sizeof cases[0];
    std::vector<std::vector<double>> times(n);
    for (int round = 0; round < 101; ++round)
        for (int i = 0; i < n; ++i) {
            const float* in[] = {data[i].x.data(), data[i].sel.data()};
            float* out[] = {data[i].out.data()};
            const auto t0 = std::chrono::steady_clock::now();
            kernels[i].run(in, out, lanes, nullptr);
            times[i].push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() /
                               lanes);
        }
    std::printf("\ncontrol flow cost, ns per lane (median of 101 alternating rounds, %d lanes per step):\n",
                kernels[0].width());
    std::vector<double> med(n);
    for (int i = 0; i < n; ++i) {
        std::sort(times[i].begin(), times[i].end());
        med[i] = times[i][times[i].size() / 2];
        std::printf("  %-22s %8.3f\n", cases[i].name, med[i]);
    }
    std::printf("  never-taken / cheap:           %.2fx (target <= 1.2x)\n", med[1] / med[0]);
    std::printf("  50%% alternating / both sides: %.2fx (masked SIMD runs both sides: about 1x)\n", med[2] / med[4]);
    std::printf("  50%% runs of 16 / both sides:  %.2fx (whole chunks agree: about 0.5x)\n", med[3] / med[4]);
    return 0;
}
