#include "build_id.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <fcntl.h>
#include <link.h>
#include <unistd.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include "smash/atomic_file.hpp"
#include "smash/error.hpp"
#include "smash/sha256.hpp"

namespace smash::jit {

namespace {

std::string hex(const unsigned char* p, size_t n) {
    static const char* digits = "0123456789abcdef";
    std::string s(2 * n, '0');
    for (size_t i = 0; i < n; ++i) s[2 * i] = digits[p[i] >> 4], s[2 * i + 1] = digits[p[i] & 15];
    return s;
}

// The GNU build id in a block of ELF notes, as hex ("" if none).
std::string build_id_in_notes(const char* p, size_t size) {
    const char* end = p + size;
    while (end - p >= static_cast<ptrdiff_t>(sizeof(ElfW(Nhdr)))) {
        ElfW(Nhdr) note;
        std::memcpy(&note, p, sizeof note);
        const char* name = p + sizeof note;
        const size_t name_size = (note.n_namesz + 3) & ~size_t(3), desc_size = (note.n_descsz + 3) & ~size_t(3);
        if (static_cast<size_t>(end - name) < name_size || static_cast<size_t>(end - name) - name_size < note.n_descsz)
            break;
        const char* desc = name + name_size;
        if (note.n_type == NT_GNU_BUILD_ID && note.n_namesz == 4 && std::memcmp(name, "GNU", 4) == 0)
            return hex(reinterpret_cast<const unsigned char*>(desc), note.n_descsz);
        if (static_cast<size_t>(end - desc) < desc_size) break;
        p = desc + desc_size;
    }
    return "";
}

struct Search {
    uintptr_t address;
    std::string id;
};

int find_loaded(dl_phdr_info* info, size_t, void* data) {
    auto* search = static_cast<Search*>(data);
    bool inside = false;
    for (int i = 0; i < info->dlpi_phnum && !inside; ++i) {
        const ElfW(Phdr)& ph = info->dlpi_phdr[i];
        const uintptr_t start = info->dlpi_addr + ph.p_vaddr;
        inside = ph.p_type == PT_LOAD && search->address >= start && search->address < start + ph.p_memsz;
    }
    if (!inside) return 0;
    for (int i = 0; i < info->dlpi_phnum && search->id.empty(); ++i) {
        const ElfW(Phdr)& ph = info->dlpi_phdr[i];
        if (ph.p_type == PT_NOTE)
            search->id = build_id_in_notes(reinterpret_cast<const char*>(info->dlpi_addr + ph.p_vaddr), ph.p_memsz);
    }
    return 1;
}

std::string file_hash(const std::string& path) {
    try {
        return "sha256 " + sha256_hex(read_file(path, "a smash library", 1u << 30));
    } catch (const Error&) {
        return "";
    }
}

}  // namespace

std::string build_id_of_loaded(const void* address) {
    Search search{reinterpret_cast<uintptr_t>(address), {}};
    dl_iterate_phdr(find_loaded, &search);
    if (!search.id.empty()) return "build-id " + search.id;
    // Linked without a build id: the file's own hash serves the same purpose.
    Dl_info info{};
    if (dladdr(address, &info) && info.dli_fname) return file_hash(info.dli_fname);
    return "unknown";
}

std::string build_id_of_file(const std::string& path) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) return "";
    auto read_at = [fd](void* to, size_t n, uint64_t at) {
        return ::pread(fd, to, n, static_cast<off_t>(at)) == ssize_t(n);
    };
    std::string id;
    ElfW(Ehdr) eh;
    if (read_at(&eh, sizeof eh, 0) && std::memcmp(eh.e_ident, ELFMAG, SELFMAG) == 0 &&
        eh.e_phentsize == sizeof(ElfW(Phdr)) && eh.e_phnum < 256) {
        std::vector<ElfW(Phdr)> ph(eh.e_phnum);
        if (read_at(ph.data(), ph.size() * sizeof(ElfW(Phdr)), eh.e_phoff))
            for (const ElfW(Phdr) & p : ph) {
                if (p.p_type != PT_NOTE || p.p_filesz > 65536) continue;
                std::vector<char> notes(p.p_filesz);
                if (read_at(notes.data(), notes.size(), p.p_offset)) id = build_id_in_notes(notes.data(), notes.size());
                if (!id.empty()) break;
            }
    }
    ::close(fd);
    return id.empty() ? file_hash(path) : "build-id " + id;
}

}  // namespace smash::jit
