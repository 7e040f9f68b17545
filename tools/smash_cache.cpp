// smash-cache [--dir DIR] stats|verify|clear|path: looks after smash's kernel cache directory (the
// relocatable objects of compiled kernels that later processes load instead of compiling).
#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>

#include <smash/jit/cache.hpp>
#include <smash/version.hpp>

namespace {

void usage(FILE* f) {
    std::fprintf(f,
                 "usage: smash-cache [--dir DIR] [--remove] stats|verify|clear|path\n"
                 "       smash-cache --version | --help\n"
                 "Looks after smash's kernel cache (compiled kernels kept as verified objects on disk).\n"
                 "  stats    entries, bytes and the size cap of the directory\n"
                 "  verify   reads and checks every entry (header, size, checksum, key against its name, its\n"
                 "           object linked as a process would, nothing run) and\n"
                 "           lists the damaged ones and those for another CPU, LLVM or smash build;\n"
                 "           --remove deletes the damaged ones; exit status 1 if any is damaged\n"
                 "  clear    removes every entry\n"
                 "  path     prints the directory\n"
                 "The directory: --dir, else SMASH_CACHE_DIR, else $XDG_CACHE_HOME/smash, else ~/.cache/smash.\n"
                 "SMASH_CACHE=off turns the cache off for smash programs; SMASH_CACHE_MAX_MB sets the cap (default 256).\n");
}

}  // namespace

int main(int argc, char** argv) {
    smash::jit::CacheOptions options = smash::jit::cache_options_from_environment();
    std::string command;
    bool remove = false;
    for (int i = 1; i < argc; ++i) {
        const std::string arg = argv[i];
        if (arg == "--help" || arg == "-h") {
            usage(stdout);
            return 0;
        } else if (arg == "--version") {
            std::printf("smash-cache %s\n", smash::version());
            return 0;
        } else if (arg == "--dir") {
            if (i + 1 >= argc || !*argv[i + 1]) {
                std::fprintf(stderr, "smash-cache: --dir needs a directory\n");
                return 2;
            }
            options.directory = argv[++i];
        } else if (arg == "--remove") {
            remove = true;
        } else if (command.empty() && (arg == "stats" || arg == "verify" || arg == "clear" || arg == "path")) {
            command = arg;
        } else {
            std::fprintf(stderr, "smash-cache: unknown argument '%s'\n", arg.c_str());
            usage(stderr);
            return 2;
        }
    }
    if (command.empty()) {
        usage(stderr);
        return 2;
    }
    if (options.directory.empty()) {
        std::fprintf(stderr, "smash-cache: no cache directory: set SMASH_CACHE_DIR or HOME, or give --dir\n");
        return 2;
    }
    const std::string& dir = options.directory;
    if (command == "path") {
        std::printf("%s\n", dir.c_str());
        return 0;
    }
    if (access(dir.c_str(), F_OK) != 0) {
        std::printf("%s: no cache yet (0 entries)\n", dir.c_str());
        return 0;
    }
    if (command == "clear") {
        std::printf("%s: removed %zu file(s)\n", dir.c_str(), smash::jit::clear_cache(dir));
        return 0;
    }
    if (command == "stats") {
        uint64_t bytes = 0;
        const auto entries = smash::jit::scan_cache(dir);
        for (const auto& e : entries) bytes += e.bytes;
        std::printf("%s: %zu entries, %.2f MiB of %.0f MiB%s\n", dir.c_str(), entries.size(), double(bytes) / (1 << 20),
                    double(options.max_bytes) / (1 << 20), options.enabled ? "" : " (SMASH_CACHE=off)");
        return 0;
    }
    size_t good = 0, foreign = 0, damaged = 0, removed = 0;
    for (const auto& e : smash::jit::verify_cache(dir)) {
        if (e.valid && !e.foreign) {
            ++good;
            continue;
        }
        if (e.valid) ++foreign;
        else ++damaged;
        const bool gone = !e.valid && remove && unlink(e.file.c_str()) == 0;
        removed += gone;
        std::printf("%s: %s: %s%s\n", e.file.c_str(), e.valid ? "foreign" : "damaged", e.problem.c_str(),
                    gone ? " (removed)" : "");
    }
    std::printf("%s: %zu usable, %zu for another build or CPU, %zu damaged%s\n", dir.c_str(), good, foreign, damaged,
                removed ? (" (" + std::to_string(removed) + " removed)").c_str() : "");
    return damaged ? 1 : 0;
}
