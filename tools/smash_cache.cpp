// smash-cache [--dir DIR] [--remove] stats|verify|clear|path: looks after smash's kernel cache directory (the
// relocatable objects of compiled kernels that later processes load instead of compiling).
#include <cstdio>
#include <cstring>
#include <string>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <smash/jit/cache.hpp>
#include <smash/version.hpp>

#include "cli.hpp"

int main(int argc, char** argv) {
    smash::jit::CacheOptions options = smash::jit::cache_options_from_environment();
    bool remove = false;
    CLI::App app("Looks after smash's kernel cache (compiled kernels kept as verified objects on disk).",
                 "smash-cache");
    app.add_option_function<std::string>(
           "--dir",
           [&](const std::string& d) {
               if (d.empty()) throw CLI::ValidationError("--dir", "needs a directory");
               options.directory = d;
           },
           "the cache directory (default: SMASH_CACHE_DIR, else $XDG_CACHE_HOME/smash, else ~/.cache/smash)")
        ->type_name("DIR");
    app.add_flag("--remove", remove, "verify: delete the damaged entries");
    app.set_version_flag("--version", smash::version(), "print the version and exit");
    app.fallthrough();  // subcommands made from here on take --dir and --remove after them too
    app.add_subcommand("stats", "entries, bytes and the size cap of the directory");
    app.add_subcommand("verify",
                       "reads and checks every entry (header, size, checksum, key against its name, its object linked "
                       "as a process would, nothing run) and lists the damaged ones and those for another CPU, LLVM or "
                       "smash build; exit status 1 if any is damaged");
    app.add_subcommand("clear", "removes every entry");
    app.add_subcommand("path", "prints the directory");
    app.footer("SMASH_CACHE=off turns the cache off for smash programs; SMASH_CACHE_MAX_MB sets the cap (default 256). "
               "Exit codes: 0 done, 1 a damaged entry (verify), 2 bad command line.");
    smash::tools::format_help(app, 16);
    if (const std::optional<int> rc = smash::tools::parse(app, argc, argv)) return *rc;
    if (app.get_subcommands().size() != 1) {
        std::fprintf(stderr,
                     "smash-cache: give a command: stats, verify, clear or path\nRun with --help for the options.\n");
        return 2;
    }
    const std::string command = app.get_subcommands().front()->get_name();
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
