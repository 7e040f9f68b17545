// Kernel::run_packets against the kernel's SoA entry on the same lanes: the same bits in every
// output word, for word counts below, at and across the transposes' tile sizes (4 and 8), for n
// of one packet, of odd counts, and around the 256-packet block, with packets tightly packed and a
// stride apart (the words between packets, and the packets after n, left untouched).
#include "op_harness.hpp"

namespace smash::test {
namespace {

using ir::Op;
using ir::ValueId;

class JitPackets : public JitTest {};
SMASH_JIT_CONFIGS(JitPackets);

// Slots of widths up to 4 that cover `words` words.
std::vector<int> slot_widths(int words) {
    std::vector<int> widths;
    for (int left = words; left > 0; left -= 4) widths.push_back(std::min(left, 4));
    return widths;
}

// Output word j: input word j passed through while there is one (bits kept, NaN payloads and
// denormals included, as far as the tier keeps them), after that in[j % in] * (j + 1) + in[(j + 1) % in],
// so that every output word is its own function of its packet's words.
ir::Program mixing_program(int in_words, int out_words) {
    ir::Program p = make_program("packets_" + std::to_string(in_words) + "_" + std::to_string(out_words),
                                 slot_widths(in_words), slot_widths(out_words));
    ir::Builder b(p);
    auto word = [&](int k) { return b.swizzle(b.input(k / 4), {k % 4}); };
    for (size_t o = 0; o < p.outputs.size(); ++o) {
        std::vector<ValueId> parts;
        for (int c = 0; c < p.outputs[o].width; ++c) {
            const int j = p.outputs[o].word + c;
            parts.push_back(j < in_words
                                ? word(j)
                                : b.binary(Op::Add, b.binary(Op::Mul, word(j % in_words), b.constant(float(j + 1))),
                                           word((j + 1) % in_words)));
        }
        b.output(static_cast<int>(o), parts.size() == 1 ? parts[0] : b.construct(parts));
    }
    return p;
}

TEST_P(JitPackets, SameBitsAsSoA) {
    constexpr uint32_t sentinel = 0x7fa5a5a5u;
    const std::pair<int, int> shapes[] = {{1, 1}, {2, 3},  {3, 5}, {4, 4},   {5, 7},
                                          {7, 9}, {8, 15}, {9, 8}, {16, 17}, {23, 40}};
    const size_t counts[] = {1, 3, 4, 7, 8, 9, 15, 16, 17, 255, 256, 257, 600};
    Random rng(20);
    for (auto [in_words, out_words] : shapes) {
        ir::Program p = mixing_program(in_words, out_words);
        p.tier = config().tier;
        ir::optimize(p);
        const std::shared_ptr<const jit::Kernel> k = jit::compile(p, {.width = config().width});
        ASSERT_EQ(k->program.input_words(), in_words);
        ASSERT_EQ(k->program.output_words(), out_words);
        const size_t most = counts[std::size(counts) - 1];
        Lanes lanes(in_words);
        for (size_t i = 0; i < most; ++i) {
            std::vector<float> lane(in_words);
            for (float& f : lane) f = rng.chance(0.2) ? rng.any_bits() : static_cast<float>(rng.uniform(-4, 4));
            lanes.add(lane);
        }
        const std::vector<std::vector<float>> soa = run_kernel(*k, lanes);
        for (int gap : {0, 3}) {
            const size_t in_stride = in_words + gap, out_stride = out_words + gap + 2;
            std::vector<uint32_t> in(most * in_stride, sentinel);
            for (size_t i = 0; i < most; ++i)
                for (int w = 0; w < in_words; ++w) in[i * in_stride + w] = bits(lanes.word(w)[i]);
            for (size_t n : counts) {
                std::vector<uint32_t> out((n + 2) * out_stride, sentinel);
                k->run_packets(in.data(), in_stride, out.data(), out_stride, nullptr, n);
                for (size_t i = 0; i < n + 2; ++i)
                    for (size_t w = 0; w < out_stride; ++w) {
                        const uint32_t got = out[i * out_stride + w];
                        if (i < n && w < size_t(out_words))
                            ASSERT_EQ(got, bits(soa[w][i]))
                                << in_words << " -> " << out_words << " words, n = " << n << ", stride " << out_stride
                                << ": packet " << i << ", word " << w;
                        else
                            ASSERT_EQ(got, sentinel)
                                << in_words << " -> " << out_words << " words, n = " << n << ", stride " << out_stride
                                << ": packet " << i << ", word " << w << " (outside the outputs) was written";
                    }
            }
        }
    }
}

}  // namespace
}  // namespace smash::test
