// The kernel caches: compiled kernels kept in the process (by key) and, across processes, as
// verified relocatable objects in a cache directory. Settings, counters and maintenance.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace smash::jit {

// Where and whether compiled kernels persist. The defaults come from the environment, read once:
//   SMASH_CACHE=off (or 0, false, no)  no disk cache
//   SMASH_CACHE_DIR=DIR                the directory; else $XDG_CACHE_HOME/smash, else ~/.cache/smash
//   SMASH_CACHE_MAX_MB=N               size cap in MiB (default 256), least recently used evicted first
struct CacheOptions {
    bool enabled = true;
    std::string directory;
    uint64_t max_bytes = 256ull << 20;
};
CacheOptions cache_options_from_environment();
// The settings in force, and a change for the compiles after it (an embedding host, a test).
CacheOptions cache_options();
void set_cache_options(const CacheOptions& options);

struct CacheStats {
    size_t hits = 0;            // kernels found in this process
    size_t disk_hits = 0;       // kernels loaded from the disk cache (no LLVM optimiser or code generator)
    size_t misses = 0;          // kernels made when asked for: compiled by LLVM or prepared for the interpreter
    size_t interpreted = 0;     // of misses, the interpreted ones (Optimization::Interpret, Auto's first tier)
    size_t upgraded = 0;        // Quick kernels whose Full kernel the background compile made
    size_t refused = 0;         // disk entries refused: truncated, corrupt, tampered, foreign or misnamed
    size_t file_hits = 0;       // of disk_hits, the kernels linked from entries a shader file carried
    size_t file_refused = 0;    // such entries refused: damaged, or for another CPU, LLVM or smash build
    size_t stored = 0;          // entries written to the disk cache
    size_t evicted = 0;         // entries removed to keep the cache under its cap
    size_t store_failures = 0;  // entries that could not be written (full disk, permissions)
    uint64_t bytes_loaded = 0, bytes_stored = 0;
    double load_ms = 0;          // reading, verifying and linking disk entries
    double compile_ms = 0;       // lowering, optimising, code generation and linking (or preparing an
                                 // interpreted kernel), when asked for
    double background_ms = 0;    // the same for the background's Full kernels
    double wait_ms = 0;          // wall-clock time with at least one of the above (compile or disk load,
                                 // not background) in flight: a pair built in two threads at once
                                 // counts the time until both are ready, once
    size_t process_kernels = 0;  // kept in this process now (SMASH_KERNEL_CACHE_MB caps their bytes)
    uint64_t process_bytes = 0;
    size_t process_dropped = 0;  // left the process cache at the cap (freed once nobody holds them)
    size_t live_code = 0;        // kernels whose machine code is mapped now
    std::string last_problem;    // the last refused entry or failed store, with its path and cause
    std::string disabled;        // why the disk cache is off ("" when it is on)
    std::string directory;       // the cache directory in use
};
CacheStats cache_stats();
// One line for a summary: "kernels: 2 compiled (41.3 ms), 3 from disk (1.2 ms), 5 in process; ...".
std::string cache_summary();

// SMASH_KERNEL_CACHE_MB=N (default 64): the cap, in MiB of object code, on the kernels kept in the
// process; least recently used leave first, and their code is freed with their last holder.
void set_process_cache_cap(uint64_t bytes);

// Forgets the kernels kept in this process (kernels still held stay valid) and the shader files'
// entries not yet taken: the next compile of each program goes to the disk cache, then to LLVM.
// For tests and benchmarks.
void forget_process_kernels();

// Kernels that travel in shader files (SmShader::save): the disk cache's entry bytes, key and
// checksums included, of every Full kernel this process holds whose program is named
// `program_name` (a shader and the variants the pipeline linked from it), by key.
std::vector<std::string> kernel_entries(const std::string& program_name);
// Offers such entries to this process's later compiles: a compile whose key one of them carries
// links its object instead of asking the disk cache or LLVM, after verifying it exactly as a disk
// entry (format, key, smash build, LLVM, CPU, width, size, checksum). An entry that is damaged or
// for another machine or build is counted in file_refused and skipped. Returns how many were taken.
size_t offer_kernel_entries(const std::vector<std::string>& entries);

// Maintenance of a cache directory (the smash-cache command).
struct CacheEntryInfo {
    std::string file;  // the entry's path
    uint64_t bytes = 0;
    bool valid = false;    // verified: checksum, size, key matching its name, linkable
    bool foreign = false;  // valid, but for another CPU, LLVM or smash build
    std::string problem;   // why it is invalid or foreign ("" when usable here)
};
// The entries of a directory with their sizes (not yet verified), by name.
std::vector<CacheEntryInfo> scan_cache(const std::string& directory);
// The same, each entry read and verified: its header, size and checksum, its key against its file
// name, its object linked as a process would link it (then unmapped; nothing runs), and its build,
// LLVM, CPU and features against this process.
std::vector<CacheEntryInfo> verify_cache(const std::string& directory);
// Removes every entry (and stray temporaries) of the directory; returns how many files went.
size_t clear_cache(const std::string& directory);

}  // namespace smash::jit
