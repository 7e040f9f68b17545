// Kernels shown to GDB (SMASH_DEBUG_JIT=1, jit/debugger.cpp): the object the debugger reads names
// the kernel at its entry point with its sections at their load addresses, leaves the list with
// the code, is not made without the switch; and GDB itself breaks in a kernel by its name.
#include <gtest/gtest.h>

#include <elf.h>
#include <stdlib.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstring>
#include <string>

#include "cache_programs.hpp"
#include "debugger.hpp"
#include "smash/jit/cache.hpp"
#include "smash/jit/kernel.hpp"

namespace smash::test {
namespace {

template <class T>
T get(const std::string& b, uint64_t at) {
    T v;
    std::memcpy(&v, b.data() + at, sizeof v);
    return v;
}

// The address a debugger gives the global function `name` of a registered object: its section's
// sh_addr plus its value (0 if there is no such function).
uint64_t address_of(const std::string& object, const std::string& name) {
    const auto eh = get<Elf64_Ehdr>(object, 0);
    for (int i = 0; i < eh.e_shnum; ++i) {
        const auto st = get<Elf64_Shdr>(object, eh.e_shoff + uint64_t(i) * sizeof(Elf64_Shdr));
        if (st.sh_type != SHT_SYMTAB) continue;
        const auto strtab = get<Elf64_Shdr>(object, eh.e_shoff + uint64_t(st.sh_link) * sizeof(Elf64_Shdr));
        for (uint64_t at = st.sh_offset; at < st.sh_offset + st.sh_size; at += sizeof(Elf64_Sym)) {
            const auto s = get<Elf64_Sym>(object, at);
            if (ELF64_ST_TYPE(s.st_info) != STT_FUNC || s.st_name >= strtab.sh_size) continue;
            if (object.c_str() + strtab.sh_offset + s.st_name != name) continue;
            const auto section = get<Elf64_Shdr>(object, eh.e_shoff + uint64_t(s.st_shndx) * sizeof(Elf64_Shdr));
            return section.sh_addr + s.st_value;
        }
    }
    return 0;
}

class DebugJit : public testing::Test {
protected:
    void SetUp() override {
        saved_ = jit::cache_options();
        jit::CacheOptions off;
        off.enabled = false;
        jit::set_cache_options(off);  // compiled here, so that this process links every kernel
        jit::forget_process_kernels();
    }
    void TearDown() override {
        ::unsetenv("SMASH_DEBUG_JIT");
        jit::forget_process_kernels();
        jit::set_cache_options(saved_);
    }
    jit::CacheOptions saved_;
};

TEST_F(DebugJit, RegistersEachKernelByNameAtItsEntryAndForgetsItWithTheCode) {
    ::setenv("SMASH_DEBUG_JIT", "1", 1);
    const size_t before = jit::debugger_objects().size();
    std::shared_ptr<const jit::Kernel> k = jit::compile(cache_program(3.25f));
    const std::vector<std::string> objects = jit::debugger_objects();
    ASSERT_EQ(objects.size(), before + 1);
    const std::string name = "cached.vs.w" + std::to_string(k->width) + ".accurate";
    EXPECT_EQ(address_of(objects.front(), name), reinterpret_cast<uint64_t>(k->fn)) << name;
    EXPECT_EQ(address_of(objects.front(), "smash_kernel"), 0u) << "the entry point is renamed, not duplicated";
    jit::forget_process_kernels();
    k.reset();  // the last holder: the code goes, and its entry with it
    EXPECT_EQ(jit::debugger_objects().size(), before);
}

TEST_F(DebugJit, NothingIsRegisteredWithoutTheSwitch) {
    ::setenv("SMASH_DEBUG_JIT", "0", 1);
    const size_t before = jit::debugger_objects().size();
    const auto k = jit::compile(cache_program(4.5f));
    EXPECT_EQ(jit::debugger_objects().size(), before);
}

// GDB breaks at the kernel's first instruction by its name and unwinds from it into main.
TEST_F(DebugJit, GdbBreaksInAKernelByItsName) {
    if (std::system("command -v gdb > /dev/null 2>&1") != 0) GTEST_SKIP() << "gdb is not installed";
    const std::string name = "cached.vs.w" + std::to_string(jit::host_width()) + ".accurate";
    const std::string cmd =
        "SMASH_CACHE=off SMASH_DEBUG_JIT=1 timeout 120 gdb -nx -batch -ex 'set breakpoint pending on' "
        "-ex \"break '" +
        name + "'\" -ex run -ex bt -ex 'info symbol $pc' --args " SMASH_CACHE_CHILD " 0 1 2>&1";
    FILE* p = ::popen(cmd.c_str(), "r");
    ASSERT_NE(p, nullptr);
    std::string out;
    char buf[4096];
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
    ::pclose(p);
    EXPECT_NE(out.find("Breakpoint 1, 0x"), std::string::npos) << out;
    // "#1 0x... in main ()", or "#2  main (argc=...)" where main's caller frame is inlined code.
    EXPECT_NE(out.find(" main ("), std::string::npos) << "unwound from the kernel into main\n" << out;
    EXPECT_NE(out.find(" in section .ltext of <in-memory@"), std::string::npos) << out;
}

}  // namespace
}  // namespace smash::test
