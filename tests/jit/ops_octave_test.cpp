// One octave of fractal/turbulence (Op::Octave) and its gradient (Op::OctaveGrad), plain and band
// limited, against the interpreter at every width and tier; the skip branch and its counter.
#include "op_harness.hpp"
#include "smash/ir/texture.hpp"

namespace smash::test {
namespace {

using ir::Op;

class JitOctave : public JitTest {};
SMASH_JIT_CONFIGS(JitOctave);

// Inputs: the point (n words), the weight alpha, the footprint. Outputs: the octave, its gradient.
ir::Program octave_program(int n, float frequency, bool absolute, bool limited) {
    ir::Program p = make_program("octave" + std::to_string(n) + (absolute ? "abs" : "signed") + (limited ? "_bl" : ""),
                                 {n, 1, 1}, {1, n});
    ir::Builder b(p);
    ir::Inst i;
    i.op = Op::Octave;
    i.type = ir::Type::f32(1);
    i.nargs = limited ? 3 : 2;
    i.args = {b.input(0), b.input(1), limited ? b.input(2) : ir::no_value, ir::no_value};
    i.imm = {frequency, absolute ? 1.0f : 0.0f, absolute ? float(ir::noise_abs_mean[n]) : 0.0f, 0.0f};
    b.output(0, b.append(i));
    i.op = Op::OctaveGrad;
    i.type = ir::Type::f32(n);
    b.output(1, b.append(i));
    return p;
}

// Footprints around every regime of the weight: 0, full, fading, exactly on both ends of the fade
// (x = f * footprint = 1/2 and 1), beyond, and the special values.
std::vector<float> footprints(float frequency) {
    return {0.0f,
            -0.0f,
            1e-30f,
            0.01f,
            0.5f / frequency,
            std::nextafter(0.5f / frequency, 1.0f),
            0.6f / frequency,
            0.75f / frequency,
            0.9f / frequency,
            std::nextafter(1.0f / frequency, 0.0f),
            1.0f / frequency,
            2.0f / frequency,
            1e30f,
            inf_f,
            nan_f,
            -1.0f};
}

Lanes octave_lanes(int n, float frequency, uint64_t seed) {
    Random rng(seed);
    Lanes lanes(n + 2);
    const std::vector<float> fw = footprints(frequency);
    const std::vector<float> edges = {0.0f, -0.0f, 1.0f, -1.0f, 255.5f, 0x1p23f, 1e30f, inf_f, nan_f};
    for (int i = 0; i < 6007; ++i) {
        std::vector<float> v(n + 2);
        for (int c = 0; c < n; ++c) v[c] = i % 5 == 0 ? rng.pick(edges) : static_cast<float>(rng.uniform(-40, 40));
        v[n] = i % 7 == 0 ? rng.pick(std::vector<float>{0.0f, -1.0f, 1e-30f, 3e4f})
                          : static_cast<float>(rng.uniform(-2, 2));
        v[n + 1] =
            i % 2 ? rng.pick(fw) : static_cast<float>(std::ldexp(rng.uniform(0.5, 1), rng.integer(-12, 3)) / frequency);
        lanes.add(v);
    }
    return lanes;
}

double reference_noise_at(const float* args, int n, float frequency) {
    double x[4] = {0, 0, 0, 0};
    for (int c = 0; c < n; ++c) {
        const double v = double(frequency) * args[c];
        x[c] = std::isfinite(v) ? v : 0.0;
    }
    return n == 4 ? ir::reference_noise4(x[0], x[1], x[2], x[3]) : ir::reference_noise(x[0], x[1], x[2]);
}

// Bounds: the noise's own (docs/precision.md: 2^-20 accurate, 2^-11 fast) times |alpha|, plus the
// float rounding of the weight (s exact, s^2 (3 - 2s) and 1 - that: a few 2^-24) and of the sum and
// products (relative 2^-22). The gradient: 2e-5 per component times |alpha| f, and unchecked where
// the noise is so near 0 that the kernel's and the reference's signs of it may differ (|noise|).
TEST_P(JitOctave, MatchesTheReference) {
    const double noise_bound = fast() ? 0x1p-11 : 0x1p-20;
    for (int n : {1, 3, 4})
        for (float f : {2.0f, 8.0f})
            for (bool absolute : {true, false})
                for (bool limited : {false, true}) {
                    SCOPED_TRACE("width " + std::to_string(n) + " frequency " + std::to_string(f) +
                                 (absolute ? " abs" : " signed") + (limited ? " band-limited" : " plain"));
                    const Lanes lanes = octave_lanes(n, f, 300 + n * 10 + int(f) + absolute);
                    check_program(octave_program(n, f, absolute, limited), config(), lanes,
                                  [=](const float* a, int comp, double ref) {
                                      const double alpha = std::fabs(a[n]);
                                      if (!std::isfinite(ref)) return exact();
                                      if (comp == 0)
                                          return within_abs(alpha * (noise_bound + 0x1p-20) + 0x1p-22 * std::fabs(ref) +
                                                            0x1p-140);
                                      if (absolute && std::fabs(reference_noise_at(a, n, f)) <= 2 * noise_bound)
                                          return unchecked();
                                      return within_abs(alpha * f * 2e-5 + 0x1p-22 * std::fabs(ref) + 0x1p-140);
                                  });
                }
}

// A finite point and weight never give NaN, whatever the footprint (NaN: the plain sum; infinite:
// faded out), and the ends of the fade are exact: weight 1 at x = 1/2, 0 at x = 1 and beyond.
TEST_P(JitOctave, SpecialFootprintsGiveDefinedValues) {
    const int n = 3;
    const float f = 4.0f;
    Lanes lanes(n + 2);
    Random rng(7);
    for (float fw : {nan_f, inf_f, -inf_f, 0.5f / f, 1.0f / f, 0.0f, 1e30f})
        for (int i = 0; i < 40; ++i)
            lanes.add({float(rng.uniform(-9, 9)), float(rng.uniform(-9, 9)), float(rng.uniform(-9, 9)), 0.75f, fw});
    const auto limited = run_program(octave_program(n, f, true, true), config(), lanes);
    const auto plain = run_program(octave_program(n, f, true, false), config(), lanes);
    const float faded = 0.75f * float(ir::noise_abs_mean[n]);
    for (size_t l = 0; l < lanes.size(); ++l) {
        const float fw = lanes.word(n + 1)[l];
        const float v = limited[0][l];
        ASSERT_FALSE(std::isnan(v)) << "footprint " << fw;
        for (int c = 0; c < n; ++c) ASSERT_FALSE(std::isnan(limited[1 + c][l])) << "footprint " << fw;
        if (std::isnan(fw) || !(f * fw > 0.5f)) {
            EXPECT_EQ(bits(v), bits(plain[0][l])) << "footprint " << fw << ": weight 1 is the plain octave";
        } else if (f * fw >= 1.0f) {
            EXPECT_EQ(bits(v), bits(faded)) << "footprint " << fw << ": weight 0 is alpha * mean|noise|";
            for (int c = 0; c < n; ++c) EXPECT_EQ(limited[1 + c][l], 0.0f);
        }
    }
}

// The noise of an octave no lane keeps is not evaluated, and the kernel counts its lanes; a step
// where one lane keeps it evaluates it for all. What a faded lane gets is the same either way.
TEST_P(JitOctave, SkipsAndCountsOctavesNoLaneKeeps) {
    const int n = 3, w = config().width;
    const float f = 8.0f;
    ir::Program p = octave_program(n, f, true, true);
    p.tier = config().tier;
    ir::optimize(p);
    const auto kernel = jit::compile(p, {.width = w});
    const size_t lanes_n = size_t(4 * w + 3);  // a partial last step
    auto run = [&](const std::vector<float>& fw, const uint32_t* mask, jit::KernelCounters& counters) {
        std::vector<std::vector<float>> in(n + 2, std::vector<float>(lanes_n));
        for (size_t l = 0; l < lanes_n; ++l) {
            for (int c = 0; c < n; ++c) in[c][l] = 0.37f * float(l) + 1.3f * float(c);
            in[n][l] = 0.5f;
            in[n + 1][l] = fw[l];
        }
        std::vector<std::vector<float>> out(1 + n, std::vector<float>(lanes_n));
        std::vector<const float*> ip;
        std::vector<float*> op;
        for (auto& v : in) ip.push_back(v.data());
        for (auto& v : out) op.push_back(v.data());
        kernel->run_soa(ip.data(), op.data(), nullptr, lanes_n, mask, &counters);
        return out[0];
    };
    std::vector<float> dropped(lanes_n, 1.0f / f), one_kept = dropped;
    for (size_t l = 0; l < lanes_n; l += size_t(w)) one_kept[l] = 0.0f;  // lane 0 of every step keeps it
    jit::KernelCounters none, some, masked;
    const auto all_faded = run(dropped, nullptr, none);
    const auto mixed = run(one_kept, nullptr, some);
    EXPECT_EQ(none.octaves_skipped, lanes_n) << "every step skipped: every lane in [0, n) counted";
    EXPECT_EQ(some.octaves_skipped, 0u) << "every step had a lane keeping the octave";
    for (size_t l = 0; l < lanes_n; ++l)
        if (l % size_t(w) != 0) {
            EXPECT_EQ(bits(mixed[l]), bits(all_faded[l])) << "lane " << l;
        }
    std::vector<uint32_t> mask((lanes_n + 31) / 32, 0x55555555u);  // every other lane
    run(dropped, mask.data(), masked);
    size_t active = 0;
    for (size_t l = 0; l < lanes_n; ++l) active += (mask[l / 32] >> (l % 32)) & 1;
    EXPECT_EQ(masked.octaves_skipped, active) << "masked-off lanes are not counted";
    jit::KernelCounters plain_counts;
    run(std::vector<float>(lanes_n, 0.0f), nullptr, plain_counts);
    EXPECT_EQ(plain_counts.octaves_skipped, 0u) << "footprint 0 keeps every octave";
}

// Without a footprint an octave is the plain ops it replaced, bit for bit (expand_octaves writes
// them out; the kernel lowers the op the same way).
TEST_P(JitOctave, PlainOctaveIsTheExpandedOps) {
    for (int n : {1, 2, 3, 4})
        for (bool absolute : {true, false}) {
            const Lanes lanes = octave_lanes(n, 4.0f, 500 + n + absolute);
            ir::Program op = make_program("plain", {n, 1, 1}, {1});
            {
                ir::Builder b(op);
                ir::Inst i;
                i.op = Op::Octave;
                i.type = ir::Type::f32(1);
                i.nargs = 2;
                i.args = {b.input(0), b.input(1), ir::no_value, ir::no_value};
                i.imm = {4.0f, absolute ? 1.0f : 0.0f, 0.0f, 0.0f};
                b.output(0, b.append(i));
            }
            ir::Program expanded = op;
            ASSERT_TRUE(ir::expand_octaves(expanded));
            for (const ir::Inst& i : expanded.insts) ASSERT_NE(i.op, Op::Octave);
            const auto a = run_program(op, config(), lanes);
            const auto b = run_program(expanded, config(), lanes);
            for (size_t l = 0; l < lanes.size(); ++l) ASSERT_EQ(bits(a[0][l]), bits(b[0][l])) << "lane " << l;
        }
}

// The accurate tier gives the same bits at every width, skipped steps or not.
TEST(JitOctaveWidths, SameBitsAtEveryWidth) {
    const ir::Program p = octave_program(4, 4.0f, true, true);
    const Lanes lanes = octave_lanes(4, 4.0f, 77);
    std::vector<std::vector<float>> first;
    for (int w : {4, 8, 16}) {
        if (!jit::width_supported(w)) continue;
        const auto out = run_program(p, {ir::Tier::Accurate, w}, lanes);
        if (first.empty()) {
            first = out;
            continue;
        }
        for (size_t k = 0; k < out.size(); ++k)
            for (size_t l = 0; l < lanes.size(); ++l)
                ASSERT_EQ(bits(out[k][l]), bits(first[k][l])) << "width " << w << " word " << k << " lane " << l;
    }
}

// The interpreted tier gives the compiled kernels' bits and counts the same skipped lanes: plain
// and band-limited octaves and their gradients, 1 to 4 components, under a lane mask.
TEST(JitOctaveInterpreted, SameBitsAndCountsAsCompiled) {
    const int w = jit::host_width();
    if (!jit::interpreted_width(w))
        GTEST_SKIP() << "no interpreter for " << w << "-lane kernels on " << jit::host_cpu();
    Random rng(91);
    for (int n = 1; n <= 4; ++n)
        for (bool absolute : {false, true})
            for (bool limited : {false, true}) {
                ir::Program p = octave_program(n, 4.0f, absolute, limited);
                ir::optimize(p);
                // Runs of 37 lanes whose footprint drops the octave, so that whole steps skip it.
                const Lanes random = octave_lanes(n, 4.0f, 600 + n * 4 + absolute * 2 + limited);
                Lanes lanes(n + 2);
                for (size_t l = 0; l < random.size(); ++l) {
                    std::vector<float> v = random.lane(l);
                    if ((l / 37) % 3 == 0) v[size_t(n) + 1] = 0.5f;
                    lanes.add(v);
                }
                std::vector<uint32_t> mask((lanes.size() + 31) / 32);
                for (uint32_t& m : mask) m = static_cast<uint32_t>(rng.integer(0, 0x7fffffff)) * 2u + 1u;
                jit::KernelCounters compiled_counts, interpreted_counts;
                const auto compiled = jit::compile(p, {.width = w, .optimization = jit::Optimization::Full});
                const auto interpreted = jit::compile(p, {.width = w, .optimization = jit::Optimization::Interpret});
                ASSERT_EQ(interpreted->optimization, jit::Optimization::Interpret) << p.name;
                auto run = [&](const jit::Kernel& k, jit::KernelCounters& counts) {
                    std::vector<std::vector<float>> out(k.program.output_words(), std::vector<float>(lanes.size()));
                    std::vector<float*> o;
                    for (auto& v : out) o.push_back(v.data());
                    const std::vector<const float*> in = lanes.pointers();
                    k.run_soa(in.data(), o.data(), nullptr, lanes.size(), mask.data(), &counts);
                    return out;
                };
                const auto a = run(*compiled, compiled_counts), b = run(*interpreted, interpreted_counts);
                EXPECT_EQ(interpreted_counts.octaves_skipped, compiled_counts.octaves_skipped) << p.name;
                if (limited) {
                    EXPECT_GT(compiled_counts.octaves_skipped, 0u) << p.name << ": the lanes skip no step";
                }
                size_t differ = 0;
                for (size_t k = 0; k < a.size(); ++k)
                    for (size_t l = 0; l < lanes.size(); ++l)
                        if ((mask[l / 32] >> (l % 32) & 1) && bits(a[k][l]) != bits(b[k][l]) && ++differ <= 3)
                            ADD_FAILURE() << p.name << " word " << k << " lane " << l << ": compiled " << a[k][l]
                                          << ", interpreted " << b[k][l];
                EXPECT_EQ(differ, 0u) << p.name;
            }
}

}  // namespace
}  // namespace smash::test
