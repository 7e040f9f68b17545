#include "smash/ir/serialize.hpp"

#include <bit>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "smash/error.hpp"
#include "smash/ir/verify.hpp"
#include "smash/sha256.hpp"

namespace smash::ir {

namespace {

constexpr std::string_view magic = "smash-shader";

// Names as one word: bytes outside [A-Za-z0-9_.-] as %XX, so that spaces and newlines survive.
std::string encode(const std::string& s) {
    std::string out;
    for (unsigned char c : s) {
        const bool plain = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                           c == '.' || c == '-';
        if (plain) {
            out += char(c);
        } else {
            char buf[4];
            std::snprintf(buf, sizeof buf, "%%%02X", c);
            out += buf;
        }
    }
    return out.empty() ? "%" : out;  // "%" alone: the empty name
}

std::string slot_line(const char* tag, const Slot& s) {
    return std::string(tag) + " " + encode(s.name) + " " + std::to_string(int(s.semantic)) + " " +
           std::to_string(s.width) + " " + std::to_string(int(s.packed)) + " " + std::to_string(s.word) + " " +
           std::to_string(s.derivative_of) + " " + std::to_string(s.derivative_axis) + "\n";
}

// Reads the lines of a file one by one, each split into words, with errors that say where.
class Reader {
public:
    Reader(std::string_view text, const std::string& source) : text_(text), source_(source) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw Error("shader file '" + source_ + "', line " + std::to_string(line_) + ": " + what +
                    "; write it again with SmShader::save");
    }
    bool done() const { return at_ >= text_.size(); }
    size_t lines_left() const {
        size_t n = 0;
        for (size_t i = at_; i < text_.size(); ++i) n += text_[i] == '\n';
        return n;
    }
    // The next line, which must start with `tag`; its other words.
    std::vector<std::string_view> line(std::string_view tag) {
        if (done()) fail("the file ends early (expected '" + std::string(tag) + "')");
        const size_t nl = text_.find('\n', at_);
        if (nl == std::string_view::npos) fail("the last line has no end");
        std::string_view l = text_.substr(at_, nl - at_);
        at_ = nl + 1;
        ++line_;
        std::vector<std::string_view> words;
        for (size_t i = 0; i < l.size();) {
            const size_t sp = l.find(' ', i);
            words.push_back(l.substr(i, sp == std::string_view::npos ? std::string_view::npos : sp - i));
            if (sp == std::string_view::npos) break;
            i = sp + 1;
        }
        if (words.empty() || words[0] != tag) fail("expected '" + std::string(tag) + "'");
        words.erase(words.begin());
        return words;
    }
    std::vector<std::string_view> line(std::string_view tag, size_t count) {
        std::vector<std::string_view> w = line(tag);
        if (w.size() != count)
            fail("'" + std::string(tag) + "' has " + std::to_string(w.size()) + " fields, not " +
                 std::to_string(count));
        return w;
    }
    long long number(std::string_view w, long long lo, long long hi, const char* what) const {
        const std::string s(w);
        char* end = nullptr;
        errno = 0;
        const long long v = std::strtoll(s.c_str(), &end, 10);
        if (s.empty() || *end || errno || v < lo || v > hi)
            fail(std::string(what) + " '" + s + "' is not a number in " + std::to_string(lo) + ".." +
                 std::to_string(hi));
        return v;
    }
    // `n` bytes as they are, then the end of their line: a blob inside the text.
    std::string_view bytes(size_t n) {
        if (n >= text_.size() - at_ || text_[at_ + n] != '\n')
            fail("kernel size " + std::to_string(n) + " does not match its bytes (cut short or edited)");
        const std::string_view b = text_.substr(at_, n);
        for (char c : b) line_ += c == '\n';
        at_ += n + 1;
        ++line_;
        return b;
    }
    size_t bytes_left() const { return text_.size() - at_; }
    // A count of lines to follow: never more than the file has, so that nothing huge is reserved.
    size_t count(std::string_view tag) {
        const std::vector<std::string_view> w = line(tag, 1);
        return size_t(number(w[0], 0, (long long)lines_left(), "count"));
    }
    std::string name(std::string_view w) const {
        if (w == "%") return {};
        std::string out;
        for (size_t i = 0; i < w.size(); ++i) {
            if (w[i] != '%') {
                out += w[i];
                continue;
            }
            if (i + 2 >= w.size()) fail("a name ends in the middle of an escape");
            const std::string hex(w.substr(i + 1, 2));
            char* end = nullptr;
            const long v = std::strtol(hex.c_str(), &end, 16);
            if (hex.size() != 2 || *end) fail("a name holds a bad escape");
            out += char(v);
            i += 2;
        }
        return out;
    }

private:
    std::string_view text_;
    const std::string& source_;
    size_t at_ = 0;
    int line_ = 0;
};

Slot read_slot(Reader& r, std::string_view tag) {
    const std::vector<std::string_view> w = r.line(tag, 7);
    Slot s;
    s.name = r.name(w[0]);
    s.semantic = Semantic(r.number(w[1], 0, int(Semantic::TexCoord), "semantic"));
    s.width = uint8_t(r.number(w[2], 1, 4, "width"));
    s.packed = r.number(w[3], 0, 1, "packed") != 0;
    s.word = int32_t(r.number(w[4], 0, 254, "word"));
    s.derivative_of = int32_t(r.number(w[5], -1, 255, "derivative_of"));
    s.derivative_axis = uint8_t(r.number(w[6], 0, 1, "derivative axis"));
    return s;
}

}  // namespace

std::string write_program(const Program& p, const std::vector<std::string>& kernels) {
    std::string s = std::string(magic) + " " + std::to_string(shader_file_version) + "\n";
    s += "name " + encode(p.name) + "\n";
    s += "depth " + std::to_string(p.depth) + "\n";
    s += "tier " + std::to_string(int(p.tier)) + "\n";
    s += "loop_limit " + std::to_string(p.loop_limit) + "\n";
    s += "band_limit " + std::to_string(int(p.band_limit)) + "\n";
    s += "inputs " + std::to_string(p.inputs.size()) + "\n";
    for (const Slot& x : p.inputs) s += slot_line("input", x);
    s += "outputs " + std::to_string(p.outputs.size()) + "\n";
    for (const Slot& x : p.outputs) s += slot_line("output", x);
    s += "uniforms " + std::to_string(p.uniforms.size()) + "\n";
    for (const UniformBlock& u : p.uniforms)
        s += "uniform " + encode(u.name) + " " + std::to_string(int(u.form)) + " " + std::to_string(u.offset) + " " +
             std::to_string(u.words) + "\n";
    s += "textures " + std::to_string(p.textures.size()) + "\n";
    for (const TextureBinding& t : p.textures)
        s += "texture " + encode(t.name) + " " + std::to_string(int(t.kind)) + " " + std::to_string(t.channels) + " " +
             std::to_string(t.filter) + " " + std::to_string(t.format) + " " + std::to_string(t.mip) + " " +
             std::to_string(t.wrap[0]) + " " + std::to_string(t.wrap[1]) + " " + std::to_string(t.wrap[2]) + " " +
             std::to_string(t.offset) + "\n";
    s += "vars " + std::to_string(p.vars.size()) + "\n";
    for (const Type& t : p.vars) s += "var " + std::to_string(int(t.scalar)) + " " + std::to_string(t.width) + "\n";
    s += "insts " + std::to_string(p.insts.size()) + "\n";
    for (const Inst& i : p.insts) {
        s += "inst " + std::string(op_name(i.op)) + " " + std::to_string(int(i.type.scalar)) + " " +
             std::to_string(i.type.width) + " " + std::to_string(i.nargs) + " " + std::to_string(int(i.packed));
        for (ValueId a : i.args) s += " " + std::to_string(a == no_value ? -1 : (long long)a);
        char bits[16];
        for (float f : i.imm) std::snprintf(bits, sizeof bits, " %08x", std::bit_cast<uint32_t>(f)), s += bits;
        for (uint8_t z : i.swz) s += " " + std::to_string(z);
        s += " " + std::to_string(i.slot) + "\n";
    }
    s += "kernels " + std::to_string(kernels.size()) + "\n";
    for (const std::string& k : kernels) s += "kernel " + std::to_string(k.size()) + "\n" + k + "\n";
    s += "sha256 " + sha256_hex(s) + "\n";
    return s;
}

Program read_program(std::string_view bytes, const std::string& source, std::vector<std::string>* kernels) {
    Reader r(bytes, source);
    // The format line first, so that a newer file says so rather than failing its checksum.
    if (bytes.substr(0, magic.size() + 1) != std::string(magic) + " ")
        throw Error("'" + source + "' is not a smash shader file (it does not start with '" + std::string(magic) +
                    "')");
    const long long version = r.number(r.line(magic, 1)[0], 1, 1 << 30, "format version");
    if (version > shader_file_version)
        throw Error("shader file '" + source + "' has format version " + std::to_string(version) +
                    ", newer than this smash reads (" + std::to_string(shader_file_version) +
                    "); load it with a newer smash or save it again with this one");
    const size_t sum_at = bytes.rfind("sha256 ");
    if (sum_at == std::string_view::npos || bytes.back() != '\n' || bytes.find('\n', sum_at) != bytes.size() - 1)
        throw Error("shader file '" + source + "' has no checksum line at its end (cut short?); save it again");
    const std::string_view sum = bytes.substr(sum_at + 7, bytes.size() - sum_at - 8);
    if (sha256_hex(bytes.substr(0, sum_at)) != sum)
        throw Error("shader file '" + source +
                    "': checksum mismatch (the file is damaged or was edited); save it again");

    Program p;
    p.name = r.name(r.line("name", 1)[0]);
    p.depth = int(r.number(r.line("depth", 1)[0], 0, 255, "depth"));
    p.tier = Tier(r.number(r.line("tier", 1)[0], 0, int(Tier::Fast), "tier"));
    p.loop_limit = uint32_t(r.number(r.line("loop_limit", 1)[0], 1, UINT32_MAX, "loop limit"));
    // Formats 1 and 2 predate band limiting: their programs hold no octave ops, so the default
    // changes nothing in them.
    if (version >= 3) p.band_limit = r.number(r.line("band_limit", 1)[0], 0, 1, "band limit") != 0;
    for (size_t n = r.count("inputs"); n--;) p.inputs.push_back(read_slot(r, "input"));
    for (size_t n = r.count("outputs"); n--;) p.outputs.push_back(read_slot(r, "output"));
    for (size_t n = r.count("uniforms"); n--;) {
        const std::vector<std::string_view> w = r.line("uniform", 4);
        UniformBlock u;
        u.name = r.name(w[0]);
        u.form = MatrixForm(r.number(w[1], 0, int(MatrixForm::AdjointTranspose), "matrix form"));
        u.offset = int32_t(r.number(w[2], 0, 1 << 20, "register"));
        u.words = int32_t(r.number(w[3], 1, 16, "words"));
        p.uniforms.push_back(u);
    }
    for (size_t n = r.count("textures"); n--;) {
        const std::vector<std::string_view> w = r.line("texture", 10);
        TextureBinding t;
        t.name = r.name(w[0]);
        t.kind = TextureKind(r.number(w[1], 0, int(TextureKind::Cube), "texture kind"));
        t.channels = uint8_t(r.number(w[2], 1, 4, "channels"));
        t.filter = uint8_t(r.number(w[3], 0, 255, "filter"));
        t.format = uint8_t(r.number(w[4], 0, 255, "texel format"));
        t.mip = uint8_t(r.number(w[5], 0, 255, "MIP filter"));
        for (int k = 0; k < 3; ++k) t.wrap[k] = uint8_t(r.number(w[6 + size_t(k)], 0, 2, "wrap"));
        t.offset = int32_t(r.number(w[9], 0, 1 << 20, "register"));
        p.textures.push_back(t);
    }
    for (size_t n = r.count("vars"); n--;) {
        const std::vector<std::string_view> w = r.line("var", 2);
        p.vars.push_back(
            {Scalar(r.number(w[0], 1, 2, "variable type")), uint8_t(r.number(w[1], 1, 4, "variable width"))});
    }
    const size_t insts = r.count("insts");
    p.insts.reserve(insts);
    for (size_t v = 0; v < insts; ++v) {
        const std::vector<std::string_view> w = r.line("inst", 18);
        Inst i;
        if (!op_from_name(w[0], i.op)) r.fail("unknown op '" + std::string(w[0]) + "'");
        i.type = {Scalar(r.number(w[1], 0, 2, "type")), uint8_t(r.number(w[2], 0, 4, "type width"))};
        i.nargs = uint8_t(r.number(w[3], 0, 4, "operand count"));
        i.packed = r.number(w[4], 0, 1, "packed") != 0;
        for (int a = 0; a < 4; ++a) {
            const long long id = r.number(w[5 + size_t(a)], -1, (long long)v - 1, "operand");
            i.args[size_t(a)] = id < 0 ? no_value : ValueId(id);
            if ((a < i.nargs) != (id >= 0))
                r.fail("operand " + std::to_string(a) + " does not match the operand count");
        }
        for (int k = 0; k < 4; ++k) {
            const std::string hex(w[9 + size_t(k)]);
            char* end = nullptr;
            const unsigned long b = std::strtoul(hex.c_str(), &end, 16);
            if (hex.size() != 8 || *end) r.fail("a constant is not 8 hex digits");
            i.imm[size_t(k)] = std::bit_cast<float>(uint32_t(b));
        }
        for (int k = 0; k < 4; ++k) i.swz[size_t(k)] = uint8_t(r.number(w[13 + size_t(k)], 0, 3, "swizzle"));
        i.slot = int32_t(r.number(w[17], -1, 1 << 20, "slot"));
        p.insts.push_back(i);
    }
    if (version >= 2)
        for (size_t n = r.count("kernels"); n--;) {
            const size_t size = size_t(r.number(r.line("kernel", 1)[0], 1, (long long)r.bytes_left(), "kernel size"));
            const std::string_view k = r.bytes(size);
            if (kernels) kernels->emplace_back(k);
        }
    r.line("sha256", 1);
    if (!r.done()) r.fail("text after the checksum line");
    try {
        verify(p);
    } catch (const Error& e) {
        throw Error("shader file '" + source + "': " + e.what());
    }
    return p;
}

}  // namespace smash::ir
