#include "disk_cache.hpp"

#include <dirent.h>
#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <vector>

#include "backend.hpp"
#include "build_id.hpp"
#include "smash/atomic_file.hpp"
#include "smash/env.hpp"
#include "smash/error.hpp"
#include "smash/sha256.hpp"

namespace smash::jit {

CacheOptions cache_options_from_environment() {
    CacheOptions o;
    o.enabled = env_switch("SMASH_CACHE", true);
    if (const char* d = std::getenv("SMASH_CACHE_DIR"); d && *d) {
        o.directory = d;
    } else if (const char* x = std::getenv("XDG_CACHE_HOME"); x && *x == '/') {
        o.directory = std::string(x) + "/smash";
    } else if (const char* h = std::getenv("HOME"); h && *h) {
        o.directory = std::string(h) + "/.cache/smash";
    } else {
        o.enabled = false;  // nowhere to put it; the reason shows in cache_stats().disabled
    }
    o.max_bytes = disk::mib_from_environment("SMASH_CACHE_MAX_MB", o.max_bytes);
    return o;
}

namespace disk {

uint64_t mib_from_environment(const char* name, uint64_t fallback) {
    const char* m = std::getenv(name);
    if (!m || !*m) return fallback;
    char* end = nullptr;
    const unsigned long long mb = std::strtoull(m, &end, 10);
    return *end == 0 && mb > 0 && mb < (1ull << 40) ? mb << 20 : fallback;
}

namespace {

constexpr const char* magic = "smash-kernel-cache 2";

}  // namespace

std::string smash_build_id() {
    static const std::string id = "jit " + build_id_of_loaded(reinterpret_cast<const void*>(&smash_build_id)) +
                                  " backend " + (backend_build_id().empty() ? "missing" : backend_build_id());
    return id;
}

Key make_key(const Identity& id, std::string_view program_text) {
    Key k;
    k.identity = id;
    std::string material = "smash " + id.smash + "\nllvm " + id.llvm + "\nhost " + id.host + "\nwidth " +
                           std::to_string(id.width) + "\nprogram\n";
    material += program_text;
    k.hex = sha256_hex(material);
    return k;
}

std::string encode_entry(const Key& key, std::string_view object) {
    const Identity& id = key.identity;
    std::string out = std::string(magic) + "\nkey " + key.hex + "\nsmash " + id.smash + "\nllvm " + id.llvm +
                      "\nhost " + id.host + "\ncpu " + id.cpu_name + "\nwidth " + std::to_string(id.width) +
                      "\nobject " + std::to_string(object.size()) + " " + sha256_hex(object) + "\n\n";
    out += object;
    return out;
}

std::optional<std::string_view> decode_entry(std::string_view bytes, const Key* expected, std::string& problem,
                                             bool* foreign, Identity* found) {
    if (foreign) *foreign = false;
    const size_t head_end = bytes.find("\n\n");
    if (head_end == std::string_view::npos || head_end > 64 * 1024) {
        problem = bytes.size() < 32 ? "truncated (" + std::to_string(bytes.size()) + " bytes)" : "no entry header";
        return std::nullopt;
    }
    std::vector<std::string_view> lines;
    for (size_t at = 0; at <= head_end;) {
        const size_t nl = bytes.find('\n', at);
        lines.push_back(bytes.substr(at, nl - at));
        at = nl + 1;
    }
    const char* fields[] = {"key ", "smash ", "llvm ", "host ", "cpu ", "width ", "object "};
    if (lines.size() != 8 || lines[0] != magic) {
        problem = lines.empty() || lines[0].substr(0, 19) != "smash-kernel-cache "
                      ? "not a smash kernel cache entry"
                      : "entry format '" + std::string(lines[0]) + "', this smash reads format 2";
        return std::nullopt;
    }
    std::string value[7];
    for (int i = 0; i < 7; ++i) {
        const std::string_view line = lines[size_t(i) + 1];
        if (line.substr(0, std::strlen(fields[i])) != fields[i]) {
            problem = "malformed header line " + std::to_string(i + 2);
            return std::nullopt;
        }
        value[i] = std::string(line.substr(std::strlen(fields[i])));
    }
    Identity id{value[1], value[2], value[3], std::atoi(value[5].c_str()), value[4]};
    if (found) *found = id;
    const std::string_view object = bytes.substr(head_end + 2);
    const size_t space = value[6].find(' ');
    const std::string size_text = value[6].substr(0, space),
                      sum = space == std::string::npos ? "" : value[6].substr(space + 1);
    if (size_text != std::to_string(object.size())) {
        problem = "object of " + std::to_string(object.size()) + " bytes where the header says " + size_text +
                  (object.size() < std::strtoull(size_text.c_str(), nullptr, 10) ? " (truncated)" : "");
        return std::nullopt;
    }
    if (sha256_hex(object) != sum) {
        problem = "object checksum mismatch (corrupt or tampered)";
        return std::nullopt;
    }
    if (expected) {
        const Identity& e = expected->identity;
        auto differs = [&](const char* what, const std::string& have, const std::string& want) {
            if (have == want) return false;
            problem = std::string("foreign: ") + what + " '" + have + "', this process '" + want + "'";
            if (foreign) *foreign = true;
            return true;
        };
        if (differs("smash", id.smash, e.smash) || differs("LLVM", id.llvm, e.llvm) ||
            differs("CPU", id.host, e.host) || differs("SIMD width", std::to_string(id.width), std::to_string(e.width)))
            return std::nullopt;
        if (value[0] != expected->hex) {
            problem =
                "entry for key " + value[0].substr(0, 16) + "… under the name of " + expected->hex.substr(0, 16) + "…";
            return std::nullopt;
        }
    }
    return object;
}

Cache& Cache::get() {
    static Cache c;
    return c;
}

Cache::Cache() : options_(cache_options_from_environment()) {}

void Cache::configure(const CacheOptions& options) {
    std::lock_guard lock(mutex_);
    options_ = options;
    opened_ = false;
    disabled_.clear();
}

CacheOptions Cache::options() {
    std::lock_guard lock(mutex_);
    return options_;
}

bool Cache::enabled() {
    std::lock_guard lock(mutex_);
    open_locked();
    return disabled_.empty();
}

void Cache::open_locked() {
    if (opened_) return;
    opened_ = true;
    dir_ = options_.directory;
    approx_bytes_ = 0;
    if (!options_.enabled) {
        disabled_ = options_.directory.empty() ? "no cache directory (set SMASH_CACHE_DIR or HOME)" : "SMASH_CACHE=off";
        return;
    }
    // Create what is missing, private to this user.
    for (size_t at = 1; at != std::string::npos;) {
        at = dir_.find('/', at + 1);
        ::mkdir(dir_.substr(0, at).c_str(), 0700);
    }
    struct stat st {};
    if (::stat(dir_.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
        disabled_ = "cannot create the cache directory '" + dir_ + "'";
    } else if (st.st_uid != ::geteuid()) {
        disabled_ = "the cache directory '" + dir_ + "' belongs to another user (uid " + std::to_string(st.st_uid) +
                    "); use a directory of your own (SMASH_CACHE_DIR)";
    } else if (st.st_mode & (S_IWGRP | S_IWOTH)) {
        char mode[8];
        std::snprintf(mode, sizeof mode, "%04o", unsigned(st.st_mode & 07777));
        disabled_ = "the cache directory '" + dir_ + "' is writable by other users (mode " + mode +
                    "): they could plant native code; chmod go-w it or set SMASH_CACHE_DIR";
    }
    if (!disabled_.empty()) {
        // Once per configuration: compiling still works, only without the cache.
        std::fprintf(stderr, "smash: kernel cache off: %s\n", disabled_.c_str());
        return;
    }
    for (const CacheEntryInfo& e : scan_cache(dir_)) approx_bytes_ += e.bytes;
}

std::optional<std::string> Cache::load(const Key& key) {
    std::string path;
    {
        std::lock_guard lock(mutex_);
        open_locked();
        if (!disabled_.empty()) return std::nullopt;
        path = path_of(key.hex);
    }
    std::string bytes;
    try {
        bytes = read_file(path, "kernel cache entry", max_entry_bytes);
    } catch (const Error&) {
        return std::nullopt;  // absent (or unreadable, which is the same to us): a miss
    }
    std::string problem;
    std::optional<std::string_view> object = decode_entry(bytes, &key, problem);
    std::lock_guard lock(mutex_);
    if (!object) {
        ++counts_.refused;
        counts_.last_problem = path + ": " + problem;
        return std::nullopt;
    }
    // Least recently used goes first: a hit renews the entry's time.
    ::utimensat(AT_FDCWD, path.c_str(), nullptr, 0);
    counts_.bytes_loaded += bytes.size();
    return std::string(*object);
}

void Cache::refuse(const Key& key, const std::string& why) {
    std::lock_guard lock(mutex_);
    ++counts_.refused;
    counts_.last_problem = path_of(key.hex) + ": " + why;
}

void Cache::store(const Key& key, std::string_view object, const std::string& cpu_name) {
    std::string path;
    {
        std::lock_guard lock(mutex_);
        open_locked();
        if (!disabled_.empty()) return;
        path = path_of(key.hex);
    }
    Key named = key;
    named.identity.cpu_name = cpu_name;
    const std::string bytes = encode_entry(named, object);
    try {
        write_file_atomically(path, bytes, "kernel cache entry", 0600);
    } catch (const Error& e) {
        std::lock_guard lock(mutex_);
        ++counts_.store_failures;
        counts_.last_problem = e.what();
        return;
    }
    std::lock_guard lock(mutex_);
    ++counts_.stored;
    counts_.bytes_stored += bytes.size();
    approx_bytes_ += bytes.size();
    if (approx_bytes_ > options_.max_bytes) evict_locked();
}

// Down to 90% of the cap, oldest first, so that a cache at its cap does not rescan on every store.
void Cache::evict_locked() {
    std::vector<CacheEntryInfo> entries = scan_cache(dir_);
    std::vector<std::pair<timespec, size_t>> order;
    uint64_t total = 0;
    for (size_t i = 0; i < entries.size(); ++i) {
        struct stat st {};
        if (::stat(entries[i].file.c_str(), &st) != 0) continue;
        order.push_back({st.st_mtim, i});
        total += entries[i].bytes;
    }
    std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
        return a.first.tv_sec != b.first.tv_sec ? a.first.tv_sec < b.first.tv_sec : a.first.tv_nsec < b.first.tv_nsec;
    });
    const uint64_t goal = options_.max_bytes / 10 * 9;
    for (const auto& [time, i] : order) {
        if (total <= goal) break;
        if (::unlink(entries[i].file.c_str()) == 0) ++counts_.evicted;
        total -= entries[i].bytes;
    }
    approx_bytes_ = total;
}

void Cache::add_stats(CacheStats& s) {
    std::lock_guard lock(mutex_);
    open_locked();
    s.refused = counts_.refused;
    s.stored = counts_.stored;
    s.evicted = counts_.evicted;
    s.store_failures = counts_.store_failures;
    s.bytes_loaded = counts_.bytes_loaded;
    s.bytes_stored = counts_.bytes_stored;
    s.last_problem = counts_.last_problem;
    s.disabled = disabled_;
    s.directory = dir_;
}

}  // namespace disk

std::vector<CacheEntryInfo> scan_cache(const std::string& directory) {
    std::vector<CacheEntryInfo> out;
    DIR* d = ::opendir(directory.c_str());
    if (!d) return out;
    while (const dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        if (name.size() != 64 + 4 || name.compare(64, 4, ".smk") != 0) continue;
        CacheEntryInfo info;
        info.file = directory + "/" + name;
        struct stat st {};
        if (::stat(info.file.c_str(), &st) != 0 || !S_ISREG(st.st_mode)) continue;
        info.bytes = static_cast<uint64_t>(st.st_size);
        out.push_back(std::move(info));
    }
    ::closedir(d);
    std::sort(out.begin(), out.end(), [](const CacheEntryInfo& a, const CacheEntryInfo& b) { return a.file < b.file; });
    return out;
}

size_t clear_cache(const std::string& directory) {
    size_t removed = 0;
    DIR* d = ::opendir(directory.c_str());
    if (!d) return 0;
    std::vector<std::string> names;
    while (const dirent* e = ::readdir(d)) {
        const std::string name = e->d_name;
        const bool entry = name.size() == 68 && name.compare(64, 4, ".smk") == 0;
        const bool temp =
            name.rfind(".smash-", 0) == 0 && name.size() > 4 && name.compare(name.size() - 4, 4, ".tmp") == 0;
        if (entry || temp) names.push_back(name);
    }
    ::closedir(d);
    for (const std::string& n : names) removed += ::unlink((directory + "/" + n).c_str()) == 0;
    return removed;
}

}  // namespace smash::jit
