// smash's linker for kernel objects (jit/loader.cpp): a kernel it links runs like the one the JIT
// returned, and an object that is cut, damaged or asks for what smash does not provide is refused
// with a smash::Error naming the cause, never a crash.
#include <gtest/gtest.h>

#include <elf.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <functional>
#include <sstream>
#include <string>
#include <vector>

#include "cache_programs.hpp"
#include "loader.hpp"
#include "smash/atomic_file.hpp"
#include "smash/error.hpp"
#include "smash/jit/cache.hpp"
#include "smash/jit/kernel.hpp"

namespace smash::test {
namespace {

namespace fs = std::filesystem;

// A kernel compiled once (through a cache directory of its own), with the object it was linked from.
class Loader : public testing::Test {
public:
    template <class T>
    static T get(const std::string& b, size_t at) {
        T v;
        std::memcpy(&v, b.data() + at, sizeof v);
        return v;
    }

protected:
    static void SetUpTestSuite() {
        const jit::CacheOptions saved = jit::cache_options();
        char pattern[] = "/tmp/smash-loader-test-XXXXXX";
        ASSERT_NE(mkdtemp(pattern), nullptr);
        jit::CacheOptions o;
        o.directory = pattern;
        jit::set_cache_options(o);
        jit::forget_process_kernels();
        jit::Options full;
        full.optimization = jit::Optimization::Full;
        kernel_ = new std::shared_ptr<const jit::Kernel>(jit::compile(cache_program(2.5f), full));
        const std::vector<jit::CacheEntryInfo> entries = jit::scan_cache(pattern);
        ASSERT_EQ(entries.size(), 1u);
        const std::string entry = read_file(entries[0].file, "entry", 1u << 26);
        object_ = new std::string(entry.substr(entry.find("\n\n") + 2));
        jit::set_cache_options(saved);
        fs::remove_all(pattern);
    }
    static void TearDownTestSuite() {
        delete kernel_;
        delete object_;
    }
    static bool refused(const std::string& bytes, const std::string& symbol = "smash_kernel",
                        std::string* why = nullptr) {
        try {
            jit::load_object(bytes, "test", symbol);
            return false;
        } catch (const Error& e) {
            if (why) *why = e.what();
            return true;
        }
    }
    template <class T>
    static void put(std::string& b, size_t at, T v) {
        std::memcpy(b.data() + at, &v, sizeof v);
    }
    static Elf64_Shdr section(const std::string& b, size_t i) {
        const auto eh = get<Elf64_Ehdr>(b, 0);
        return get<Elf64_Shdr>(b, eh.e_shoff + i * sizeof(Elf64_Shdr));
    }
    static size_t sections(const std::string& b) { return get<Elf64_Ehdr>(b, 0).e_shnum; }
    // The byte ranges that describe the object rather than hold code or constants: the ELF header,
    // the section headers, the symbol table and the relocations.
    static std::vector<std::pair<size_t, size_t>> structure(const std::string& b) {
        const auto eh = get<Elf64_Ehdr>(b, 0);
        std::vector<std::pair<size_t, size_t>> out{{0, sizeof(Elf64_Ehdr)},
                                                   {eh.e_shoff, eh.e_shnum * sizeof(Elf64_Shdr)}};
        for (size_t i = 0; i < sections(b); ++i) {
            const Elf64_Shdr s = section(b, i);
            if (s.sh_type == SHT_SYMTAB || s.sh_type == SHT_RELA) out.push_back({s.sh_offset, s.sh_size});
        }
        return out;
    }
    static std::shared_ptr<const jit::Kernel>* kernel_;
    static std::string* object_;
};

std::shared_ptr<const jit::Kernel>* Loader::kernel_ = nullptr;
std::string* Loader::object_ = nullptr;

TEST_F(Loader, LinksAKernelThatRunsLikeTheCompiledOne) {
    const size_t live = jit::live_code();
    {
        const jit::LoadedCode code = jit::load_object(*object_, "test", "smash_kernel");
        EXPECT_EQ(jit::live_code(), live + 1);
        EXPECT_NE(code.entry, reinterpret_cast<void*>((*kernel_)->fn));
        const auto fn = reinterpret_cast<jit::KernelFn>(code.entry);
        std::vector<float> x(997), y(997), a(997), b(997);
        for (int i = 0; i < 997; ++i) x[i] = std::ldexp(float(i) - 498.5f, i % 60 - 30), y[i] = float(i) * 0.37f - 100;
        const float* in[2] = {x.data(), y.data()};
        float* oa[1] = {a.data()};
        float* ob[1] = {b.data()};
        (*kernel_)->run_soa(in, oa, nullptr, x.size());
        fn(in, ob, nullptr, x.size(), nullptr, nullptr);
        for (int i = 0; i < 997; ++i) ASSERT_EQ(std::bit_cast<uint32_t>(a[i]), std::bit_cast<uint32_t>(b[i])) << i;
    }
    EXPECT_EQ(jit::live_code(), live) << "the mapping goes with its last holder";
}

// SMASH_PERF_MAP=1: each function of a linked kernel is appended to /tmp/perf-<pid>.map as
// "start size name", its entry under the kernel's name, so that perf names the kernel's samples.
TEST_F(Loader, PerfMapNamesTheEntryAtItsAddress) {
    const char* was = std::getenv("SMASH_PERF_MAP");
    const std::string saved = was ? was : "";
    setenv("SMASH_PERF_MAP", "1", 1);
    const jit::LoadedCode code = jit::load_object(*object_, "perf_map_probe", "smash_kernel");
    if (was) setenv("SMASH_PERF_MAP", saved.c_str(), 1);
    else unsetenv("SMASH_PERF_MAP");
    const std::string path = "/tmp/perf-" + std::to_string(getpid()) + ".map";
    const std::string map = read_file(path, "perf map", 1u << 26);
    if (!was) fs::remove(path);  // this process's map, unless whoever set the switch reads it
    char prefix[64];
    std::snprintf(prefix, sizeof prefix, "%llx ",
                  static_cast<unsigned long long>(reinterpret_cast<uintptr_t>(code.entry)));
    // The last line at the entry's address (an earlier kernel of this process may have lain there).
    std::istringstream lines(map);
    std::string l, entry;
    while (std::getline(lines, l))
        if (l.rfind(prefix, 0) == 0) entry = l;
    ASSERT_FALSE(entry.empty()) << map;
    unsigned long long start = 0, size = 0;
    char name[64] = {};
    ASSERT_EQ(std::sscanf(entry.c_str(), "%llx %llx %63s", &start, &size, name), 3) << entry;
    EXPECT_EQ(std::string(name), "perf_map_probe");
    EXPECT_GT(size, 0u);
}

TEST_F(Loader, EveryTruncationIsRefused) {
    // The section header table is at the end of LLVM's objects: every cut loses part of it.
    for (size_t n = 0; n < object_->size(); n += n < 256 || n + 256 > object_->size() ? 1 : 61)
        ASSERT_TRUE(refused(object_->substr(0, n))) << "cut to " << n << " of " << object_->size() << " bytes";
}

TEST_F(Loader, NamesWhatIsWrong) {
    struct Case {
        const char* what;
        std::function<void(std::string&)> hurt;
        const char* message;
    };
    const std::string& o = *object_;
    auto find_section = [&](uint32_t type) {
        for (size_t i = 0; i < sections(o); ++i)
            if (section(o, i).sh_type == type) return i;
        return size_t(0);
    };
    const size_t rela = find_section(SHT_RELA), symtab = find_section(SHT_SYMTAB);
    ASSERT_NE(rela, 0u);
    ASSERT_NE(symtab, 0u);
    const size_t first_rela = section(o, rela).sh_offset;
    const std::vector<Case> cases = {
        {"not ELF", [](std::string& b) { b[1] = 'X'; }, "not an ELF object"},
        {"32-bit", [](std::string& b) { b[EI_CLASS] = ELFCLASS32; }, "x86-64"},
        {"AArch64", [](std::string& b) { put<uint16_t>(b, offsetof(Elf64_Ehdr, e_machine), EM_AARCH64); }, "x86-64"},
        {"a shared library", [](std::string& b) { put<uint16_t>(b, offsetof(Elf64_Ehdr, e_type), ET_DYN); },
         "not a relocatable"},
        {"section headers past the end",
         [](std::string& b) { put<uint64_t>(b, offsetof(Elf64_Ehdr, e_shoff), b.size() - 8); }, "past the end"},
        {"a relocation naming a symbol past the table",
         [&](std::string& b) {
             auto r = get<Elf64_Rela>(b, first_rela);
             r.r_info = ELF64_R_INFO(100000, ELF64_R_TYPE(r.r_info));
             put(b, first_rela, r);
         },
         "names symbol 100000"},
        {"an unknown relocation type",
         [&](std::string& b) {
             auto r = get<Elf64_Rela>(b, first_rela);
             r.r_info = ELF64_R_INFO(ELF64_R_SYM(r.r_info), 99);
             put(b, first_rela, r);
         },
         "relocation type 99"},
        {"a relocation past its section",
         [&](std::string& b) {
             auto r = get<Elf64_Rela>(b, first_rela);
             r.r_offset = 1u << 30;
             put(b, first_rela, r);
         },
         "past its section"},
        {"a call to a function smash does not provide",
         [&](std::string& b) {
             const size_t names = section(b, section(b, symtab).sh_link).sh_offset;
             const size_t at = b.find("Sleef_", names);
             ASSERT_NE(at, std::string::npos);
             b.replace(at, 6, "Evil__");
         },
         "which smash does not provide"},
        {"an unaligned section",
         [&](std::string& b) {
             for (size_t i = 0; i < sections(b); ++i) {
                 Elf64_Shdr s = section(b, i);
                 if (!(s.sh_flags & SHF_EXECINSTR) || s.sh_size == 0) continue;
                 s.sh_addralign = 24;
                 put(b, get<Elf64_Ehdr>(b, 0).e_shoff + i * sizeof(Elf64_Shdr), s);
             }
         },
         "alignment 24"},
    };
    for (const Case& c : cases) {
        SCOPED_TRACE(c.what);
        std::string bytes = o;
        c.hurt(bytes);
        std::string why;
        ASSERT_TRUE(refused(bytes, "smash_kernel", &why));
        EXPECT_NE(why.find(c.message), std::string::npos) << why;
        EXPECT_NE(why.find("'test'"), std::string::npos) << "names the kernel: " << why;
    }
    std::string why;
    EXPECT_TRUE(refused(o, "another_symbol", &why));
    EXPECT_NE(why.find("no function 'another_symbol'"), std::string::npos) << why;
}

// The relocation kinds of position-independent, small-code-model objects (which LLVM's kernels,
// built for the large code model, do not use): a C object's PC-relative table reads, its call to
// memcpy through the PLT (a call stub: libc lies further than 2 GiB away) and its GOT read of
// memset's address.
TEST(LoaderRelocations, PcRelativePltAndGot) {
    const std::string object = read_file(SMASH_LOADER_OBJECT, "the C test object", 1u << 20);
    bool pc32 = false, plt32 = false, got = false;
    const auto eh = Loader::get<Elf64_Ehdr>(object, 0);
    for (size_t i = 0; i < eh.e_shnum; ++i) {
        const auto sh = Loader::get<Elf64_Shdr>(object, eh.e_shoff + i * sizeof(Elf64_Shdr));
        if (sh.sh_type != SHT_RELA) continue;
        for (size_t at = 0; at < sh.sh_size; at += sizeof(Elf64_Rela)) {
            const uint32_t type = ELF64_R_TYPE(Loader::get<Elf64_Rela>(object, sh.sh_offset + at).r_info);
            pc32 |= type == R_X86_64_PC32, plt32 |= type == R_X86_64_PLT32;
            got |= type == R_X86_64_GOTPCREL || type == R_X86_64_GOTPCRELX || type == R_X86_64_REX_GOTPCRELX;
        }
    }
    ASSERT_TRUE(pc32 && plt32 && got) << "the C compiler made other relocations: PC32 " << pc32 << ", PLT32 " << plt32
                                      << ", GOT " << got;
    const jit::LoadedCode copy = jit::load_object(object, "c", "loader_test_copy");
    const jit::LoadedCode address = jit::load_object(object, "c", "loader_test_memset_address");
    const auto copy_fn = reinterpret_cast<float (*)(float*, size_t, int)>(copy.entry);
    const auto address_fn = reinterpret_cast<void* (*)()>(address.entry);
    const float table[8] = {1.5f, -2.25f, 3.0f, 1e-30f, 65504.0f, -0.0f, 7.75f, 0.125f};
    for (int i = 0; i < 8; ++i) {
        float dst[8] = {};
        EXPECT_EQ(std::bit_cast<uint32_t>(copy_fn(dst, size_t(i) + 1, i)), std::bit_cast<uint32_t>(table[i]));
        for (int k = 0; k < 8; ++k) EXPECT_EQ(dst[k], k <= i ? table[k] : 0.0f) << i << " " << k;
    }
    EXPECT_EQ(address_fn(), reinterpret_cast<void*>(&memset));
}

// Every byte of the headers, the symbol table and the relocations, set to four other values: each
// object is refused with a smash::Error or links (and is unmapped unrun); nothing else happens.
TEST_F(Loader, DamagedStructureNeverCrashes) {
    const size_t live = jit::live_code();
    size_t tried = 0, refusals = 0;
    for (const auto& [start, size] : structure(*object_))
        for (size_t at = start; at < start + size; ++at)
            for (const int change : {0x01, 0x80, 0x00, 0xff}) {
                std::string bytes = *object_;
                const char was = bytes[at];
                bytes[at] =
                    change == 0x00 || change == 0xff ? static_cast<char>(change) : static_cast<char>(was ^ change);
                if (bytes[at] == was) continue;
                ++tried;
                refusals += refused(bytes);
            }
    EXPECT_EQ(jit::live_code(), live);
    EXPECT_GT(tried, 2000u);
    // Most bytes matter (a size, an index, a type); some are padding or addends that still link.
    EXPECT_GT(refusals, tried / 10) << refusals << " of " << tried;
    std::printf("%zu damaged objects: %zu refused, %zu linked\n", tried, refusals, tried - refusals);
}

}  // namespace
}  // namespace smash::test
