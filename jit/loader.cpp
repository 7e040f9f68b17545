#include "loader.hpp"

#include <elf.h>
#include <sys/mman.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <mutex>
#include <string>
#include <unordered_map>
#include <vector>

#include "debugger.hpp"
#include "smash/env.hpp"
#include "smash/error.hpp"
#include "smash/ir/op.hpp"

// The SLEEF entry points kernels call (the lib column of ir/op.hpp's op table), resolved to this
// process's libsleef: Sleef_<fn>f<W>_<ulp><isa> for each ISA build. Only the variants for ISAs
// the host has are ever called; all are listed so that one table serves every width. 4 lanes call
// avx2128 (FMA) where the CPU has FMA, sse4 where not (math.cpp).
#define SMASH_SLEEF_BUILDS(X, fn, ulp) \
    X(fn##f16_##ulp##avx512f) X(fn##f8_##ulp##avx2) X(fn##f4_##ulp##avx2128) X(fn##f4_##ulp##sse4)

// sleef.h declares each ISA's functions only when this file is compiled for that ISA; the kernels
// call them, this file only takes their addresses, so plain declarations serve.
extern "C" {
#define SMASH_DECLARE(name) void Sleef_##name();
#define SMASH_SLEEF_ENTRY(fn, ulp) SMASH_SLEEF_BUILDS(SMASH_DECLARE, fn, ulp)
SMASH_IR_SLEEF_ENTRIES
#undef SMASH_SLEEF_ENTRY
#undef SMASH_DECLARE
}

namespace smash::jit {

namespace {

constexpr uint64_t max_mapping = 256u << 20;  // far above any kernel
constexpr uint64_t page = 4096;

std::atomic<size_t> g_live{0};

// What a kernel may call outside itself.
const std::unordered_map<std::string, void*>& runtime_symbols() {
    static const std::unordered_map<std::string, void*> table = [] {
        std::unordered_map<std::string, void*> t;
#define SMASH_MAP(name) t["Sleef_" #name] = reinterpret_cast<void*>(&Sleef_##name);
#define SMASH_SLEEF_ENTRY(fn, ulp) SMASH_SLEEF_BUILDS(SMASH_MAP, fn, ulp)
        SMASH_IR_SLEEF_ENTRIES
#undef SMASH_SLEEF_ENTRY
#undef SMASH_MAP
        t["memcpy"] = reinterpret_cast<void*>(&std::memcpy);
        t["memset"] = reinterpret_cast<void*>(&std::memset);
        t["memmove"] = reinterpret_cast<void*>(&std::memmove);
        return t;
    }();
    return table;
}

uint64_t align_up(uint64_t v, uint64_t a) { return (v + a - 1) / a * a; }

// The object's bytes with bounds-checked reads; every failure names the kernel.
class Object {
public:
    Object(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}
    [[noreturn]] void bad(const std::string& what) const { throw Error("JIT: kernel object '" + name_ + "': " + what); }
    template <class T>
    T read(uint64_t offset, const char* what) const {
        if (offset > bytes_.size() || bytes_.size() - offset < sizeof(T))
            bad(std::string(what) + " at byte " + std::to_string(offset) + " lies past the end (" +
                std::to_string(bytes_.size()) + " bytes)");
        T value;
        std::memcpy(&value, bytes_.data() + offset, sizeof(T));
        return value;
    }
    void check_range(uint64_t offset, uint64_t size, const std::string& what) const {
        if (offset > bytes_.size() || bytes_.size() - offset < size)
            bad(what + " (" + std::to_string(size) + " bytes at " + std::to_string(offset) + ") lies past the end (" +
                std::to_string(bytes_.size()) + " bytes)");
    }
    const char* data() const { return bytes_.data(); }

private:
    std::string_view bytes_;
    const std::string& name_;
};

struct Mapping {
    char* base = nullptr;
    size_t size = 0;
};

// One region per protection, each starting on a page.
enum Region { Text, Rodata, Data, Regions };

Region region_of(const Elf64_Shdr& s) {
    return (s.sh_flags & SHF_EXECINSTR) ? Text : (s.sh_flags & SHF_WRITE) ? Data : Rodata;
}

struct Layout {
    std::vector<int64_t> offset;  // each section's offset in the mapping, -1 if not loaded
    uint64_t region_start[Regions] = {}, region_size[Regions] = {};
    uint64_t stubs = 0, got = 0;  // offsets of the stub table (in Text) and the GOT (in Rodata)
    uint64_t total = 0;
};

std::mutex g_perf_mutex;

// The kernel's entry point is called by the kernel's name, the functions beside it "name:function".
void write_perf_map(const std::string& name, const std::string& entry,
                    const std::vector<std::pair<std::string, std::pair<uint64_t, uint64_t>>>& fns) {
    std::lock_guard lock(g_perf_mutex);
    static std::FILE* file = std::fopen(("/tmp/perf-" + std::to_string(getpid()) + ".map").c_str(), "a");
    if (!file) return;
    for (const auto& [fn, range] : fns)
        std::fprintf(file, "%llx %llx %s%s%s\n", static_cast<unsigned long long>(range.first),
                     static_cast<unsigned long long>(range.second), name.c_str(), fn == entry ? "" : ":",
                     fn == entry ? "" : fn.c_str());
    std::fflush(file);
}

}  // namespace

size_t live_code() { return g_live.load(); }

LoadedCode load_object(std::string_view bytes, const std::string& name, const std::string& symbol) {
    const Object obj(bytes, name);
    const auto eh = obj.read<Elf64_Ehdr>(0, "the ELF header");
    if (std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0) obj.bad("not an ELF object");
    if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB || eh.e_machine != EM_X86_64)
        obj.bad("not a 64-bit little-endian x86-64 object");
    if (eh.e_type != ET_REL) obj.bad("not a relocatable object (ELF type " + std::to_string(eh.e_type) + ")");
    if (eh.e_shentsize != sizeof(Elf64_Shdr) || eh.e_shnum == 0 || eh.e_shnum >= SHN_LORESERVE)
        obj.bad("unexpected section header table (" + std::to_string(eh.e_shnum) + " entries of " +
                std::to_string(eh.e_shentsize) + " bytes)");
    const size_t shnum = eh.e_shnum;
    obj.check_range(eh.e_shoff, uint64_t(shnum) * sizeof(Elf64_Shdr), "the section header table");
    std::vector<Elf64_Shdr> sh(shnum);
    std::memcpy(sh.data(), obj.data() + eh.e_shoff, shnum * sizeof(Elf64_Shdr));

    // Sections: where each allocated one goes.
    Layout layout;
    layout.offset.assign(shnum, -1);
    int symtab = -1;
    for (size_t i = 0; i < shnum; ++i) {
        const Elf64_Shdr& s = sh[i];
        if (s.sh_type == SHT_SYMTAB) {
            if (symtab >= 0) obj.bad("more than one symbol table");
            symtab = static_cast<int>(i);
        }
        if (s.sh_type == SHT_REL) obj.bad("REL relocations (x86-64 objects use RELA)");
        if (s.sh_type != SHT_NOBITS && s.sh_type != SHT_NULL)
            obj.check_range(s.sh_offset, s.sh_size, "section " + std::to_string(i));
        if (!(s.sh_flags & SHF_ALLOC) || s.sh_size == 0) continue;
        if (s.sh_flags & SHF_TLS) obj.bad("thread-local storage in section " + std::to_string(i));
        const uint64_t align = s.sh_addralign ? s.sh_addralign : 1;
        if ((align & (align - 1)) || align > page)
            obj.bad("section " + std::to_string(i) + " alignment " + std::to_string(align));
        if (s.sh_size > max_mapping)
            obj.bad("section " + std::to_string(i) + " of " + std::to_string(s.sh_size) + " bytes");
        const Region r = region_of(s);
        layout.region_size[r] = align_up(layout.region_size[r], align);
        layout.offset[i] = static_cast<int64_t>(layout.region_size[r]);
        layout.region_size[r] += s.sh_size;
        if (layout.region_size[r] > max_mapping)
            obj.bad("more than " + std::to_string(max_mapping >> 20) + " MiB of sections");
    }
    if (symtab < 0) obj.bad("no symbol table");
    const Elf64_Shdr& st = sh[static_cast<size_t>(symtab)];
    if (st.sh_entsize != sizeof(Elf64_Sym) || st.sh_size % sizeof(Elf64_Sym) || st.sh_link >= shnum ||
        sh[st.sh_link].sh_type != SHT_STRTAB)
        obj.bad("malformed symbol table");
    const size_t nsyms = st.sh_size / sizeof(Elf64_Sym);
    const Elf64_Shdr& strtab = sh[st.sh_link];
    std::vector<Elf64_Sym> syms(nsyms);
    if (nsyms) std::memcpy(syms.data(), obj.data() + st.sh_offset, st.sh_size);
    auto sym_name = [&](const Elf64_Sym& s) -> std::string {
        if (s.st_name >= strtab.sh_size) obj.bad("a symbol name outside the string table");
        const char* p = obj.data() + strtab.sh_offset + s.st_name;
        const size_t n = strnlen(p, strtab.sh_size - s.st_name);
        if (n == strtab.sh_size - s.st_name) obj.bad("an unterminated symbol name");
        return std::string(p, n);
    };

    // Which symbols need a GOT slot (GOTPCREL relocations) or a call stub (PC-relative calls and
    // references to functions outside the object, which are further than 2 GiB away).
    struct Rel {
        size_t section;  // the section it patches
        Elf64_Rela rela;
    };
    std::vector<Rel> rels;
    std::vector<int64_t> got_slot(nsyms, -1), stub_slot(nsyms, -1);
    uint64_t got_count = 0, stub_count = 0;
    for (size_t i = 0; i < shnum; ++i) {
        const Elf64_Shdr& s = sh[i];
        if (s.sh_type != SHT_RELA) continue;
        if (s.sh_info >= shnum || s.sh_link != static_cast<uint32_t>(symtab) || s.sh_entsize != sizeof(Elf64_Rela) ||
            s.sh_size % sizeof(Elf64_Rela))
            obj.bad("malformed relocation section " + std::to_string(i));
        if (layout.offset[s.sh_info] < 0) continue;  // patches a section that is not loaded
        for (uint64_t at = 0; at < s.sh_size; at += sizeof(Elf64_Rela)) {
            Elf64_Rela r;
            std::memcpy(&r, obj.data() + s.sh_offset + at, sizeof r);
            const size_t sym = ELF64_R_SYM(r.r_info);
            if (sym >= nsyms)
                obj.bad("a relocation names symbol " + std::to_string(sym) + " of " + std::to_string(nsyms));
            const uint32_t type = ELF64_R_TYPE(r.r_info);
            if ((type == R_X86_64_GOTPCREL || type == R_X86_64_GOTPCRELX || type == R_X86_64_REX_GOTPCRELX) &&
                got_slot[sym] < 0)
                got_slot[sym] = static_cast<int64_t>(got_count++);
            if ((type == R_X86_64_PLT32 || type == R_X86_64_PC32) && syms[sym].st_shndx == SHN_UNDEF &&
                stub_slot[sym] < 0)
                stub_slot[sym] = static_cast<int64_t>(stub_count++);
            rels.push_back({s.sh_info, r});
        }
    }
    // A stub is "jmp *0(%rip)" and the target's address: 14 bytes, 16 apart.
    layout.stubs = align_up(layout.region_size[Text], 16);
    layout.region_size[Text] = layout.stubs + 16 * stub_count;
    layout.got = align_up(layout.region_size[Rodata], 8);
    layout.region_size[Rodata] = layout.got + 8 * got_count;
    for (int r = 0; r < Regions; ++r) {
        layout.region_start[r] = layout.total;
        layout.total += align_up(layout.region_size[r], page);
    }
    if (layout.region_size[Text] == 0) obj.bad("no code");
    if (layout.total > max_mapping) obj.bad("more than " + std::to_string(max_mapping >> 20) + " MiB to map");

    void* mem = ::mmap(nullptr, layout.total, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
    if (mem == MAP_FAILED) obj.bad("cannot map " + std::to_string(layout.total) + " bytes: " + std::strerror(errno));
    Mapping map{static_cast<char*>(mem), layout.total};
    std::unique_ptr<Mapping, void (*)(Mapping*)> guard(&map, [](Mapping* m) { ::munmap(m->base, m->size); });

    auto section_address = [&](size_t i) -> uint64_t {
        return reinterpret_cast<uint64_t>(map.base) + layout.region_start[region_of(sh[i])] +
               static_cast<uint64_t>(layout.offset[i]);
    };
    // Symbol k's call stub and GOT slot, where it has them.
    auto stub_address = [&](size_t k) {
        return reinterpret_cast<uint64_t>(map.base) + layout.region_start[Text] + layout.stubs +
               16 * static_cast<uint64_t>(stub_slot[k]);
    };
    auto got_address = [&](size_t k) {
        return reinterpret_cast<uint64_t>(map.base) + layout.region_start[Rodata] + layout.got +
               8 * static_cast<uint64_t>(got_slot[k]);
    };
    for (size_t i = 0; i < shnum; ++i)
        if (layout.offset[i] >= 0 && sh[i].sh_type != SHT_NOBITS)
            std::memcpy(reinterpret_cast<void*>(section_address(i)), obj.data() + sh[i].sh_offset, sh[i].sh_size);

    // Symbol addresses (0: not resolvable; a relocation against one is an error).
    const std::unordered_map<std::string, void*>& runtime = runtime_symbols();
    std::vector<uint64_t> address(nsyms, 0);
    std::vector<bool> resolved(nsyms, false);
    std::vector<std::string> missing(nsyms);
    uint64_t entry = 0;
    std::vector<std::pair<std::string, std::pair<uint64_t, uint64_t>>> functions;
    const bool perf = env_switch("SMASH_PERF_MAP", false);
    for (size_t k = 1; k < nsyms; ++k) {
        const Elf64_Sym& s = syms[k];
        if (s.st_shndx == SHN_UNDEF) {
            const std::string n = sym_name(s);
            if (n.empty()) continue;
            auto it = runtime.find(n);
            if (it == runtime.end()) {
                missing[k] = n;  // an error only if a relocation uses it (C objects name _GLOBAL_OFFSET_TABLE_)
                continue;
            }
            address[k] = reinterpret_cast<uint64_t>(it->second);
        } else if (s.st_shndx == SHN_ABS) {
            address[k] = s.st_value;
        } else if (s.st_shndx >= shnum) {
            obj.bad("symbol " + std::to_string(k) + " in section " + std::to_string(s.st_shndx));
        } else if (layout.offset[s.st_shndx] >= 0) {
            if (s.st_value > sh[s.st_shndx].sh_size) obj.bad("symbol " + std::to_string(k) + " lies past its section");
            address[k] = section_address(s.st_shndx) + s.st_value;
            if (ELF64_ST_TYPE(s.st_info) == STT_FUNC && (sh[s.st_shndx].sh_flags & SHF_EXECINSTR)) {
                const bool global = ELF64_ST_BIND(s.st_info) == STB_GLOBAL;
                if (global || perf) {
                    const std::string n = sym_name(s);
                    if (global && n == symbol) entry = address[k];
                    if (perf) functions.push_back({n, {address[k], s.st_size}});
                }
            }
        } else {
            continue;  // a symbol of a section that is not loaded (notes)
        }
        resolved[k] = true;
    }
    if (!entry) obj.bad("no function '" + symbol + "'");
    for (size_t k = 0; k < nsyms; ++k) {
        if (got_slot[k] >= 0) {
            const uint64_t value = address[k];
            std::memcpy(reinterpret_cast<void*>(got_address(k)), &value, 8);
        }
        if (stub_slot[k] >= 0) {
            unsigned char stub[16] = {0xff, 0x25, 0, 0, 0, 0};  // jmp *0(%rip)
            std::memcpy(stub + 6, &address[k], 8);
            std::memcpy(reinterpret_cast<void*>(stub_address(k)), stub, 16);
        }
    }

    for (const Rel& rel : rels) {
        const Elf64_Rela& r = rel.rela;
        const size_t sym = ELF64_R_SYM(r.r_info);
        const uint32_t type = ELF64_R_TYPE(r.r_info);
        if (type == R_X86_64_NONE) continue;
        if (sym != 0 && !resolved[sym])
            obj.bad(missing[sym].empty()
                        ? "a relocation against symbol " + std::to_string(sym) + ", which is not loaded"
                        : "it calls '" + missing[sym] + "', which smash does not provide to kernels");
        const size_t width = type == R_X86_64_64 || type == R_X86_64_PC64 ? 8 : 4;
        if (r.r_offset > sh[rel.section].sh_size || sh[rel.section].sh_size - r.r_offset < width)
            obj.bad("a relocation at " + std::to_string(r.r_offset) + " past its section's end");
        const uint64_t place = section_address(rel.section) + r.r_offset;
        const int64_t a = r.r_addend;
        const uint64_t s = address[sym];
        auto pc32 = [&](uint64_t target) {
            const int64_t v = static_cast<int64_t>(target + static_cast<uint64_t>(a) - place);
            if (v < INT32_MIN || v > INT32_MAX) obj.bad("a PC-relative relocation out of range");
            const int32_t v32 = static_cast<int32_t>(v);
            std::memcpy(reinterpret_cast<void*>(place), &v32, 4);
        };
        switch (type) {
        case R_X86_64_64: {
            const uint64_t v = s + static_cast<uint64_t>(a);
            std::memcpy(reinterpret_cast<void*>(place), &v, 8);
            break;
        }
        case R_X86_64_PC64: {
            const uint64_t v = s + static_cast<uint64_t>(a) - place;
            std::memcpy(reinterpret_cast<void*>(place), &v, 8);
            break;
        }
        case R_X86_64_PC32:
        case R_X86_64_PLT32: pc32(stub_slot[sym] >= 0 ? stub_address(sym) : s); break;
        case R_X86_64_GOTPCREL:
        case R_X86_64_GOTPCRELX:
        case R_X86_64_REX_GOTPCRELX: pc32(got_address(sym)); break;
        case R_X86_64_32:
        case R_X86_64_32S: {
            const uint64_t v = s + static_cast<uint64_t>(a);
            const bool fits = type == R_X86_64_32
                                  ? v <= UINT32_MAX
                                  : static_cast<int64_t>(v) >= INT32_MIN && static_cast<int64_t>(v) <= INT32_MAX;
            if (!fits)
                obj.bad("a 32-bit absolute relocation (code for the low 2 GiB); compile it position-independent");
            const uint32_t v32 = static_cast<uint32_t>(v);
            std::memcpy(reinterpret_cast<void*>(place), &v32, 4);
            break;
        }
        default: obj.bad("relocation type " + std::to_string(type) + ", which this loader does not apply");
        }
    }

    if (layout.region_size[Text] && ::mprotect(map.base + layout.region_start[Text],
                                               align_up(layout.region_size[Text], page), PROT_READ | PROT_EXEC) != 0)
        obj.bad(std::string("cannot make the code executable: ") + std::strerror(errno));
    if (layout.region_size[Rodata] &&
        ::mprotect(map.base + layout.region_start[Rodata], align_up(layout.region_size[Rodata], page), PROT_READ) != 0)
        obj.bad(std::string("cannot make the constants read-only: ") + std::strerror(errno));
    if (perf) write_perf_map(name, symbol, functions);
    std::shared_ptr<void> debugger;
    if (env_switch("SMASH_DEBUG_JIT", false)) {
        std::vector<uint64_t> addresses(shnum, 0);
        for (size_t i = 0; i < shnum; ++i)
            if (layout.offset[i] >= 0) addresses[i] = section_address(i);
        debugger = register_with_debugger(bytes, addresses, symbol, name);
    }

    guard.release();
    ++g_live;
    LoadedCode out;
    out.entry = reinterpret_cast<void*>(entry);
    out.mapped_bytes = map.size;
    out.code = std::shared_ptr<void>(map.base, [size = map.size, debugger = std::move(debugger)](void* base) mutable {
        debugger.reset();  // the debugger forgets the code before it goes
        ::munmap(base, size);
        --g_live;
    });
    return out;
}

}  // namespace smash::jit
