// The kernel's data paths at every width and tier: packed Param2us words in and out, uniform
// registers, the tail mask for every short n, the active-lane mask, and in-place use.
#include "op_harness.hpp"

namespace smash::test {
namespace {

using ir::Op;
using ir::ValueId;

class JitIo : public JitTest {};
SMASH_JIT_CONFIGS(JitIo);

const BoundFn exactly = [](const float*, int, double) { return exact(); };

// The packed output rule, written independently of the interpreter: round to nearest even, clamp
// to 0..65535, NaN -> 0.
uint32_t to_u16(double x) {
    if (!(x > 0)) return 0;
    if (x >= 65535) return 65535;
    return static_cast<uint32_t>(std::nearbyint(x));
}

// q = (p - 30000) * 2.5 hits halves (ties to even) and both clamps; r = (p - 100) * inf gives
// -inf, NaN (p = 100) and inf; f unpacks p to floats.
TEST_P(JitIo, PackedParam2us) {
    ir::Program p;
    p.name = "packed";
    p.inputs = {{"p", ir::Semantic::Param, 2, true, 0}};
    p.outputs = {{"q", ir::Semantic::Param, 2, true, 0},
                 {"r", ir::Semantic::Param, 2, true, 1},
                 {"f", ir::Semantic::Param, 2, false, 2}};
    ir::Builder b(p);
    const ValueId in = b.input(0);
    b.output(0, b.binary(Op::Mul, b.binary(Op::Sub, in, b.constant(30000.0f, 2)), b.constant(2.5f, 2)));
    b.output(1, b.binary(Op::Mul, b.binary(Op::Sub, in, b.constant(100.0f, 2)), b.constant(inf_f, 2)));
    b.output(2, in);
    p.tier = config().tier;

    Random rng(80);
    const std::vector<uint32_t> special = {0, 1, 99, 100, 101, 29999, 30000, 30001, 30003, 56214, 56215, 65535};
    Lanes lanes(1);
    for (uint32_t lo : special)
        for (uint32_t hi : special) lanes.add({from_bits(lo | hi << 16)});
    for (int i = 0; i < 10007; ++i)
        lanes.add({from_bits(static_cast<uint32_t>(rng.integer(0, 0x7fffffff)) * 2 + (i & 1))});

    const std::vector<std::vector<float>> got = run_program(p, config(), lanes);
    const ir::Interpreter interp(p);
    for (size_t i = 0; i < lanes.size(); ++i) {
        const uint32_t word = bits(lanes.word(0)[i]);
        uint32_t ref[4];
        interp.run_packet(&word, nullptr, ref);
        const double lo = word & 0xffff, hi = word >> 16;
        const uint32_t expected[4] = {to_u16((lo - 30000) * 2.5) | to_u16((hi - 30000) * 2.5) << 16,
                                      to_u16((lo - 100) * inf_d) | to_u16((hi - 100) * inf_d) << 16,
                                      bits(static_cast<float>(lo)), bits(static_cast<float>(hi))};
        for (int k = 0; k < 4; ++k) {
            ASSERT_EQ(bits(got[k][i]), expected[k]) << "output word " << k << " of input word " << std::hex << word;
            ASSERT_EQ(ref[k], expected[k]) << "interpreter, output word " << k << " of input word " << std::hex << word;
        }
    }
}

// Uniform registers at two offsets, read whole, swizzled and mixed with inputs: the same value in
// every lane, bits unchanged.
TEST_P(JitIo, Uniforms) {
    ir::Program p = make_program("uniforms", {1}, {4, 1, 1, 2});
    p.uniforms = {{0, "u", ir::MatrixForm::Plain, 0, 4}, {1, "v", ir::MatrixForm::Plain, 4, 2}};
    ir::Builder b(p);
    const ValueId x = b.input(0), u = b.uniform(0, 4), v = b.uniform(4, 2);
    b.output(0, u);
    b.output(1, b.binary(Op::Mul, x, b.swizzle(u, {3})));
    b.output(2, b.binary(Op::Add, x, b.swizzle(v, {1})));
    b.output(3, b.construct({b.swizzle(u, {2}), b.swizzle(v, {0})}));
    const float uniforms[6] = {1.5f, -0.0f, nan_f, 3e38f, 7.25f, -2e-40f};
    Random rng(81);
    Lanes lanes(1);
    for (int i = 0; i < 1001; ++i) lanes.add({rng.any_bits()});
    const Checked r = check_program(p, config(), lanes, exactly, uniforms);
    for (size_t i = 0; i < lanes.size(); ++i) {
        for (int c = 0; c < 4; ++c) ASSERT_EQ(bits(r.got[c][i]), bits(uniforms[c]));
        ASSERT_EQ(bits(r.got[6][i]), bits(uniforms[2]));
        ASSERT_EQ(bits(r.got[7][i]), bits(uniforms[4]));
    }
}

ir::Program add_one_program() {
    ir::Program p = make_program("add_one", {1}, {1, 1});
    ir::Builder b(p);
    const ValueId x = b.input(0);
    b.output(0, b.binary(Op::Add, x, b.constant(1.0f)));
    b.output(1, b.unary(Op::Neg, x));
    return p;
}

// Every n from 0 to three chunks: lanes [0, n) written, nothing after them.
TEST_P(JitIo, TailLengths) {
    ir::Program p = add_one_program();
    p.tier = config().tier;
    ir::optimize(p);
    const auto kernel = jit::compile(p, {.width = config().width});
    for (int n = 0; n <= 3 * config().width + 1; ++n) {
        Lanes lanes(1);
        for (int i = 0; i < n; ++i) lanes.add({static_cast<float>(i)});
        const std::vector<std::vector<float>> got = run_kernel(*kernel, lanes);  // checks the guard lanes
        for (int i = 0; i < n; ++i) {
            ASSERT_EQ(got[0][i], i + 1.0f) << "n = " << n;
            ASSERT_EQ(got[1][i], -static_cast<float>(i)) << "n = " << n;
        }
    }
}

// Lanes whose mask bit is clear keep their old outputs; set ones get the result; nothing past n is
// written. Masks: random, none, alternate lanes, all.
TEST_P(JitIo, ActiveMask) {
    ir::Program p = add_one_program();
    p.tier = config().tier;
    ir::optimize(p);
    const auto kernel = jit::compile(p, {.width = config().width});
    constexpr size_t n = 1003, guard = 37;
    Random rng(82);
    std::vector<float> x(n);
    for (float& v : x) v = static_cast<float>(rng.uniform(-100, 100));
    for (int pattern = 0; pattern < 4; ++pattern) {
        std::vector<uint32_t> mask((n + 31) / 32);
        for (uint32_t& m : mask)
            m = pattern == 0   ? static_cast<uint32_t>(rng.integer(0, 0x7fffffff)) << 1 | rng.integer(0, 1)
                : pattern == 1 ? 0u
                : pattern == 2 ? 0x55555555u
                               : 0xffffffffu;
        std::vector<float> out0(n + guard), out1(n + guard);
        for (size_t i = 0; i < n + guard; ++i) out0[i] = -0.5f - i, out1[i] = 1e6f + i;
        const float* in[] = {x.data()};
        float* out[] = {out0.data(), out1.data()};
        kernel->run_soa(in, out, nullptr, n, mask.data());
        size_t active = 0;
        for (size_t i = 0; i < n + guard; ++i) {
            const bool on = i < n && (mask[i / 32] >> (i % 32) & 1);
            active += on;
            ASSERT_EQ(out0[i], on ? x[i] + 1.0f : -0.5f - i) << "pattern " << pattern << ", lane " << i;
            ASSERT_EQ(out1[i], on ? -x[i] : 1e6f + i) << "pattern " << pattern << ", lane " << i;
        }
        if (pattern == 1) {
            EXPECT_EQ(active, 0u);
        }
        if (pattern == 3) {
            EXPECT_EQ(active, n);
        }
    }
}

// out[k] == in[k]: a swap and a difference computed in place, with and without a mask. Every load
// of a chunk must precede its stores.
TEST_P(JitIo, InPlace) {
    ir::Program p = make_program("swap", {1, 1}, {1, 1});
    ir::Builder b(p);
    const ValueId x = b.input(0), y = b.input(1);
    b.output(0, y);
    b.output(1, b.binary(Op::Sub, x, y));
    p.tier = config().tier;
    ir::optimize(p);
    const auto kernel = jit::compile(p, {.width = config().width});
    constexpr size_t n = 777;
    Random rng(83);
    std::vector<float> x0(n), y0(n);
    for (size_t i = 0; i < n; ++i) x0[i] = rng.log_uniform(-10, 10), y0[i] = rng.log_uniform(-10, 10);
    std::vector<uint32_t> mask((n + 31) / 32);
    for (uint32_t& m : mask) m = static_cast<uint32_t>(rng.integer(0, 0x7fffffff)) << 1 | rng.integer(0, 1);
    for (bool masked : {false, true}) {
        std::vector<float> a = x0, c = y0;
        float* io[] = {a.data(), c.data()};
        kernel->run_soa(io, io, nullptr, n, masked ? mask.data() : nullptr);
        for (size_t i = 0; i < n; ++i) {
            const bool on = !masked || (mask[i / 32] >> (i % 32) & 1);
            ASSERT_EQ(bits(a[i]), bits(on ? y0[i] : x0[i])) << "lane " << i << (masked ? " (masked)" : "");
            ASSERT_EQ(bits(c[i]), bits(on ? x0[i] - y0[i] : y0[i])) << "lane " << i << (masked ? " (masked)" : "");
        }
    }
}

}  // namespace
}  // namespace smash::test
