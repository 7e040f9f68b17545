// Internal: the disk cache of compiled kernels, one verified entry file per kernel. No LLVM here:
// an entry's payload is the bytes of a relocatable object that loader.cpp links.
#pragma once

#include <cstddef>
#include <cstdint>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>

#include "smash/jit/cache.hpp"

namespace smash::jit::disk {

inline constexpr size_t max_entry_bytes = 64u << 20;  // far above any kernel's object

// A size knob in MiB (SMASH_CACHE_MAX_MB, SMASH_KERNEL_CACHE_MB): `fallback` when unset or not a
// positive number.
uint64_t mib_from_environment(const char* name, uint64_t fallback);

// What a kernel's machine code depends on besides its program: smash's build (the GNU build ids of
// libsmash_jit and of the LLVM backend that lowers programs, so a rebuilt smash never loads an
// older smash's kernels), the LLVM version, the CPU (host.hpp's CPUID signature), the SIMD width.
// `cpu_name` (LLVM's name for the CPU) is written into entries for people and is not compared.
struct Identity {
    std::string smash, llvm, host;
    int width = 0;
    std::string cpu_name;
};

struct Key {
    std::string hex;  // SHA-256 of the identity and the program text, lower-case hex
    Identity identity;
};
// `program_text`: the optimised program as printed, without its name (shaders that differ only in
// name share an entry); its header carries the precision tier and loop limit.
Key make_key(const Identity& identity, std::string_view program_text);

// The build ids of libsmash_jit and of the backend plugin's file (see Identity).
std::string smash_build_id();

// An entry's bytes: a text header, then the object.
//   smash-kernel-cache 2
//   key <hex>
//   smash <version and build ids>
//   llvm <version>
//   host <CPUID signature>
//   cpu <LLVM's name of the CPU>
//   width <lanes>
//   object <bytes> <SHA-256 of the object, hex>
//   <empty line>
//   <object bytes>
std::string encode_entry(const Key& key, std::string_view object);
// The entry's object if it verifies against `expected` (its key, identity, size and checksum),
// else nothing and `problem` says why; `foreign` is set when it is intact but for another build.
std::optional<std::string_view> decode_entry(std::string_view bytes, const Key* expected, std::string& problem,
                                             bool* foreign = nullptr, Identity* found = nullptr);

class Cache {
public:
    static Cache& get();

    // A verified object for `key`, or nothing (absent or refused: then counted and logged in stats).
    std::optional<std::string> load(const Key& key);
    // Stores `object` under `key`; `cpu_name` goes into the entry for people reading it.
    void store(const Key& key, std::string_view object, const std::string& cpu_name);
    // Counts an entry that load() returned but that could not be used (`why`), as refused.
    void refuse(const Key& key, const std::string& why);

    void configure(const CacheOptions& options);
    CacheOptions options();
    // Counters are kept here and in kernel.cpp; stats() fills the disk half.
    void add_stats(CacheStats& s);
    bool enabled();

private:
    Cache();
    void open_locked();  // resolves and checks the directory on first use
    void evict_locked();
    std::string path_of(const std::string& hex) const { return dir_ + "/" + hex + ".smk"; }

    std::mutex mutex_;
    CacheOptions options_;
    bool opened_ = false;
    std::string dir_, disabled_;
    uint64_t approx_bytes_ = 0;
    CacheStats counts_;
};

}  // namespace smash::jit::disk
