// Shader files' program text (ir/serialize.cpp): a round trip keeps every field, and each kind of
// damage is refused with a message naming the file.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <limits>
#include <string>

#include "smash/error.hpp"
#include "smash/ir/ir.hpp"
#include "smash/ir/serialize.hpp"
#include "smash/sha256.hpp"

using namespace smash::ir;

namespace {

// Every section: inputs (one packed, one a derivative), outputs, a uniform block, a texture,
// a variable under control flow, constants with a NaN payload and -0.
Program everything() {
    Program p;
    p.name = "every thing\n%";  // a name that needs escapes
    p.depth = 1;
    p.tier = Tier::Fast;
    p.loop_limit = 77;
    p.inputs.push_back({"uv", Semantic::TexCoord, 2, false, 0});
    p.inputs.push_back({"pos", Semantic::Param, 2, true, 2});
    p.inputs.push_back({"duv", Semantic::TexCoord, 2, false, 3, 0, 1});
    p.outputs.push_back({"c", Semantic::Color, 3, false, 0});
    p.uniforms.push_back({7, "tint", MatrixForm::Plain, 0, 3});
    TextureBinding t;
    t.name = "kd";
    t.kind = TextureKind::Tex2D;
    t.channels = 3;
    t.wrap[0] = 2;
    t.offset = 4;
    p.textures.push_back(t);
    Builder b(p);
    const ValueId uv = b.input(0), tint = b.uniform(0, 3);
    const int var = b.variable(Type::f32(3));
    b.store(var, tint);
    b.marker(Op::If, b.binary(Op::Gt, b.swizzle(uv, {0}), b.constant(std::bit_cast<float>(0x7fc01234u))));
    b.store(var, b.binary(Op::Mul, tint, b.constant(Type::f32(3), {-0.0f, 1e-40f, 3.5f, 0})));
    b.marker(Op::EndIf);
    b.output(0, b.binary(Op::Add, b.load(var), b.swizzle(b.input(2), {0, 1, 1})));
    return p;
}

void expect_refused(const std::string& bytes, const std::string& part) {
    try {
        read_program(bytes, "file.smsh");
        ADD_FAILURE() << "accepted; expected '" << part << "'";
    } catch (const smash::Error& e) {
        EXPECT_NE(std::string(e.what()).find("file.smsh"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
}

// Replaces the first `from` after `after` and fixes the checksum, so that the field checks are
// what refuses it.
std::string edited(std::string text, const std::string& after, const std::string& from, const std::string& to) {
    const size_t at = text.find(from, text.find(after));
    EXPECT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    const size_t sum = text.rfind("sha256 ");
    text = text.substr(0, sum);
    return text + "sha256 " + smash::sha256_hex(text) + "\n";
}

}  // namespace

TEST(ShaderFile, RoundTripKeepsEveryField) {
    const Program p = everything();
    verify(p);
    const std::string text = write_program(p);
    const Program q = read_program(text, "file.smsh");
    EXPECT_EQ(print(q), print(p));
    EXPECT_EQ(q.name, p.name);
    EXPECT_EQ(q.depth, 1);
    EXPECT_EQ(q.tier, Tier::Fast);
    EXPECT_EQ(q.loop_limit, 77u);
    ASSERT_EQ(q.insts.size(), p.insts.size());
    for (size_t i = 0; i < p.insts.size(); ++i) EXPECT_TRUE(q.insts[i] == p.insts[i]) << i;
    EXPECT_EQ(q.inputs[2].derivative_of, 0);
    EXPECT_EQ(q.inputs[2].derivative_axis, 1);
    EXPECT_TRUE(q.inputs[1].packed);
    EXPECT_EQ(q.textures[0].wrap[0], 2);
    EXPECT_EQ(q.uniforms[0].name, "tint");
    EXPECT_EQ(write_program(q), text);
}

// Kernel blobs (any bytes: newlines, "sha256 ", NULs) come back as they went; a version 1 file
// (before kernels) still reads; a blob longer than the file, or a count beyond it, is refused.
TEST(ShaderFile, KernelBlobsRoundTrip) {
    const std::vector<std::string> kernels = {std::string("a\nkernel 3\nsha256 x\n\0z", 22), std::string(5000, '\n'),
                                              "k"};
    const std::string text = write_program(everything(), kernels);
    std::vector<std::string> back;
    const Program q = read_program(text, "file.smsh", &back);
    EXPECT_EQ(back, kernels);
    EXPECT_EQ(print(q), print(everything()));
    EXPECT_NO_THROW(read_program(text, "file.smsh"));  // the kernels may be left unread

    // Version 1: the same program without the kernels section (nor format 3's band_limit line).
    std::string v1 = write_program(everything());
    v1.replace(0, 14, "smash-shader 1");
    v1.erase(v1.find("band_limit 1\n"), 13);
    v1 = v1.substr(0, v1.find("kernels 0\n"));
    v1 += "sha256 " + smash::sha256_hex(v1) + "\n";
    back.clear();
    EXPECT_EQ(print(read_program(v1, "old.smsh", &back)), print(everything()));
    EXPECT_TRUE(back.empty());

    expect_refused(edited(text, "kernels 3", "kernel 22", "kernel 999999"), "kernel size");
    expect_refused(edited(text, "kernels 3", "kernel 22", "kernel 23"), "does not match its bytes");
    expect_refused(edited(text, "", "kernels 3", "kernels 99999999"), "count");
}

// Format 3 carries Program::band_limit; a format 2 file (no band_limit line) reads with the
// default, on (its programs predate octave ops, so it changes nothing in them).
TEST(ShaderFile, BandLimitRoundTripsAndOlderFilesDefaultToOn) {
    Program p = everything();
    p.band_limit = false;
    const std::string text = write_program(p);
    EXPECT_NE(text.find("\nband_limit 0\n"), std::string::npos);
    EXPECT_FALSE(read_program(text, "file.smsh").band_limit);
    p.band_limit = true;
    EXPECT_TRUE(read_program(write_program(p), "file.smsh").band_limit);

    std::string v2 = write_program(everything());
    v2.replace(0, 14, "smash-shader 2");
    v2.erase(v2.find("band_limit 1\n"), 13);
    v2 = v2.substr(0, v2.rfind("sha256 "));
    v2 += "sha256 " + smash::sha256_hex(v2) + "\n";
    const Program q = read_program(v2, "old.smsh");
    EXPECT_TRUE(q.band_limit);
    EXPECT_EQ(print(q), print(everything()));
    expect_refused(edited(text, "", "band_limit 0", "band_limit 2"), "band limit");
}

TEST(ShaderFile, DamageIsRefused) {
    const std::string text = write_program(everything());
    expect_refused("", "not a smash shader file");
    expect_refused("hello\n", "not a smash shader file");
    expect_refused(text.substr(0, text.size() / 2), "checksum");
    std::string flipped = text;
    flipped[text.find("inst add") + 5] = 'b';
    expect_refused(flipped, "checksum mismatch");
    expect_refused(text + "x\n", "checksum");
    std::string newer = text;
    newer.replace(0, 14, "smash-shader 4");
    expect_refused(newer, "format version 4, newer than this smash reads (3)");
    // Field by field, checksum fixed: ranges, counts, ops, operands, the verifier.
    expect_refused(edited(text, "", "depth 1", "depth 999"), "depth '999'");
    expect_refused(edited(text, "", "tier 1", "tier 7"), "tier '7'");
    expect_refused(edited(text, "", "loop_limit 77", "loop_limit 0"), "loop limit");
    expect_refused(edited(text, "", "inputs 3", "inputs 99999999"), "count");
    expect_refused(edited(text, "input uv", " 2 0 0", " 5 0 0"), "width '5'");
    expect_refused(edited(text, "", "uniform tint 0 0 3", "uniform tint 9 0 3"), "matrix form");
    expect_refused(edited(text, "", "texture kd 1 3", "texture kd 9 3"), "texture kind");
    expect_refused(edited(text, "", "inst add", "inst frobnicate"), "unknown op 'frobnicate'");
    {
        // The mul's first operand pointing ahead of itself.
        const size_t at = text.find("inst mul 1 3 2 0 ") + 17;
        const std::string first = text.substr(at, text.find(' ', at) - at);
        expect_refused(edited(text, "inst mul", "inst mul 1 3 2 0 " + first, "inst mul 1 3 2 0 99"), "operand '99'");
    }
    expect_refused(edited(text, "", "inst input 1 2 0 0 -1", "inst input 1 2 0 0 0"), "operand");
    expect_refused(edited(text, "", "inst uniform 1 3 0 0 -1 -1 -1 -1 00000000 00000000 00000000 00000000 0 0 0 0 0",
                          "inst uniform 1 3 0 0 -1 -1 -1 -1 00000000 00000000 00000000 00000000 0 0 0 0 40"),
                   "outside the uniform blocks");
    expect_refused(edited(text, "", "inst endif", "inst else"), "IR verifier");
    expect_refused(edited(text, "", "sha256",
                          "inst neg 1 1 1 0 0 -1 -1 -1 00000000 00000000 00000000 00000000 0 0 0 0 -1\nsha256"),
                   "expected 'sha256'");
}
