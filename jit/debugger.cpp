#include "debugger.hpp"

#include <elf.h>

#include <cstring>
#include <mutex>

// GDB's JIT interface, as gdb/jit.h declares it: GDB finds these two names in every loaded object,
// breaks in the function and reads the list whenever it is called.
extern "C" {
struct jit_code_entry {
    jit_code_entry* next_entry;
    jit_code_entry* prev_entry;
    const char* symfile_addr;
    uint64_t symfile_size;
};
struct jit_descriptor {
    uint32_t version;
    uint32_t action_flag;  // 0 no action, 1 register relevant_entry, 2 unregister it
    jit_code_entry* relevant_entry;
    jit_code_entry* first_entry;
};
__attribute__((visibility("default"))) jit_descriptor __jit_debug_descriptor = {1, 0, nullptr, nullptr};
__attribute__((visibility("default"), noinline, used)) void __jit_debug_register_code() {
    __asm__ volatile("" ::: "memory");
}
}

namespace smash::jit {

namespace {

std::mutex g_mutex;  // the descriptor's list

struct Entry {
    std::string symfile;
    jit_code_entry code{};
};

template <class T>
T read_at(const std::string& b, uint64_t at) {
    T v;
    std::memcpy(&v, b.data() + at, sizeof v);
    return v;
}
template <class T>
void write_at(std::string& b, uint64_t at, const T& v) {
    std::memcpy(b.data() + at, &v, sizeof v);
}

// The object as the debugger must see it: each loaded section at its address (sh_addr, which a
// debugger adds to a relocatable object's symbol values) and `symbol` called `name`, its new name
// in a string table appended at the end of the file.
std::string symfile_of(std::string_view object, const std::vector<uint64_t>& addresses, const std::string& symbol,
                       const std::string& name) {
    std::string b(object);
    const auto eh = read_at<Elf64_Ehdr>(b, 0);
    std::vector<Elf64_Shdr> sh(eh.e_shnum);
    std::memcpy(sh.data(), b.data() + eh.e_shoff, sh.size() * sizeof(Elf64_Shdr));
    for (size_t i = 0; i < sh.size() && i < addresses.size(); ++i) sh[i].sh_addr = addresses[i];
    for (Elf64_Shdr& st : sh) {
        if (st.sh_type != SHT_SYMTAB) continue;
        Elf64_Shdr& strtab = sh[st.sh_link];
        const uint64_t old_size = strtab.sh_size;
        for (uint64_t at = st.sh_offset; at + sizeof(Elf64_Sym) <= st.sh_offset + st.sh_size; at += sizeof(Elf64_Sym)) {
            auto s = read_at<Elf64_Sym>(b, at);
            if (ELF64_ST_BIND(s.st_info) != STB_GLOBAL || s.st_name >= old_size) continue;
            if (std::strncmp(b.data() + strtab.sh_offset + s.st_name, symbol.c_str(), old_size - s.st_name) != 0)
                continue;
            const std::string table = b.substr(strtab.sh_offset, old_size) + name + '\0';
            strtab.sh_offset = b.size();
            strtab.sh_size = table.size();
            b += table;
            s.st_name = uint32_t(old_size);
            write_at(b, at, s);
            break;
        }
    }
    std::memcpy(b.data() + eh.e_shoff, sh.data(), sh.size() * sizeof(Elf64_Shdr));
    return b;
}

}  // namespace

std::shared_ptr<void> register_with_debugger(std::string_view object, const std::vector<uint64_t>& addresses,
                                             const std::string& symbol, const std::string& name) {
    auto entry = std::make_shared<Entry>();
    entry->symfile = symfile_of(object, addresses, symbol, name);
    entry->code.symfile_addr = entry->symfile.data();
    entry->code.symfile_size = entry->symfile.size();
    {
        std::lock_guard lock(g_mutex);
        jit_code_entry* e = &entry->code;
        e->next_entry = __jit_debug_descriptor.first_entry;
        if (e->next_entry) e->next_entry->prev_entry = e;
        __jit_debug_descriptor.first_entry = e;
        __jit_debug_descriptor.relevant_entry = e;
        __jit_debug_descriptor.action_flag = 1;
        __jit_debug_register_code();
        __jit_debug_descriptor.action_flag = 0;
    }
    return std::shared_ptr<void>(nullptr, [entry](void*) {
        std::lock_guard lock(g_mutex);
        jit_code_entry* e = &entry->code;
        if (e->prev_entry) e->prev_entry->next_entry = e->next_entry;
        else __jit_debug_descriptor.first_entry = e->next_entry;
        if (e->next_entry) e->next_entry->prev_entry = e->prev_entry;
        __jit_debug_descriptor.relevant_entry = e;
        __jit_debug_descriptor.action_flag = 2;
        __jit_debug_register_code();
        __jit_debug_descriptor.action_flag = 0;
    });
}

std::vector<std::string> debugger_objects() {
    std::lock_guard lock(g_mutex);
    std::vector<std::string> out;
    for (const jit_code_entry* e = __jit_debug_descriptor.first_entry; e; e = e->next_entry)
        out.emplace_back(e->symfile_addr, e->symfile_size);
    return out;
}

}  // namespace smash::jit
