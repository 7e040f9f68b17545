#include "smash/jit/kernel.hpp"

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <future>
#include <mutex>
#include <optional>
#include <unordered_map>
#include <vector>

#include "disk_cache.hpp"
#include "engine.hpp"
#include "lower.hpp"
#include "smash/atomic_file.hpp"
#include "smash/error.hpp"
#include "smash/ir/printer.hpp"

namespace smash::jit {

namespace {

struct ProcessCache {
    std::mutex mutex;
    std::unordered_map<std::string, std::shared_ptr<const Kernel>> kernels;
    size_t hits = 0, disk_hits = 0, misses = 0;
    double compile_ms = 0, link_ms = 0;
};

ProcessCache& process_cache() {
    static ProcessCache c;
    return c;
}

// The printed program without its name line: two shaders that differ only in name share a kernel.
// The header that remains carries the tier and the loop limit.
std::string program_text(const ir::Program& p) {
    std::string text = ir::print(p);
    text.erase(0, text.find(" depth "));
    return text;
}

disk::Identity identity(int width) {
    Engine& e = Engine::get();
    return {std::string(SMASH_VERSION) + " " + disk::smash_build_id(), e.llvm_version(), e.cpu(), e.features(), width};
}

// The debug knobs that show or check a compile: with one set, every kernel is compiled.
bool inspecting_compiles() {
    for (const char* knob : {"SMASH_DUMP_LLVM", "SMASH_DUMP_ASM", "SMASH_VERIFY_LLVM", "SMASH_LLVM_ARGS"})
        if (std::getenv(knob)) return true;
    return false;
}

double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

std::string host_cpu() { return Engine::get().cpu(); }

bool width_supported(int width) {
    Engine& e = Engine::get();
    switch (width) {
    case 16: return e.has_feature("avx512f");
    case 8: return e.has_feature("avx2") && e.has_feature("fma");
    case 4: return e.has_feature("sse4.1");
    default: return false;
    }
}

int host_width() {
    for (int w : {16, 8, 4})
        if (width_supported(w)) return w;
    throw Error("JIT: this CPU has no SSE4.1; smash needs at least SSE4.1");
}

std::shared_ptr<const Kernel> compile(const ir::Program& optimized, const Options& options) {
    const int width = options.width ? options.width : host_width();
    if (!width_supported(width))
        throw Error("JIT: shader '" + optimized.name + "': SIMD width " + std::to_string(width) +
                    " is not supported on this CPU (" + host_cpu() + "); use 0 (host), or one of 4, 8, 16 the CPU runs");
    Engine& engine = Engine::get();
    const disk::Key key = disk::make_key(identity(width), program_text(optimized));
    ProcessCache& c = process_cache();
    {
        std::lock_guard lock(c.mutex);
        if (auto it = c.kernels.find(key.hex); it != c.kernels.end()) {
            ++c.hits;
            return it->second;
        }
    }
    // The kernel's name for profilers: shader, width and tier.
    const std::string name = optimized.name + ".w" + std::to_string(width) + "." + ir::to_string(optimized.tier);
    const char* symbol = "smash_kernel";
    const auto start = std::chrono::steady_clock::now();
    auto kernel = std::make_shared<Kernel>();
    kernel->width = width;
    kernel->program = optimized;
    kernel->key = key.hex;
    disk::Cache& store = disk::Cache::get();
    std::optional<std::string> object = inspecting_compiles() ? std::nullopt : store.load(key);
    kernel->from_disk = object.has_value();
    if (!object) {
        LoweredModule lowered = lower_program(optimized, width, symbol, engine.cpu(), engine.features());
        object = engine.compile_object(*lowered.module, name);
        store.store(key, *object);
    }
    kernel->fn = reinterpret_cast<KernelFn>(engine.link(*object, name, symbol));
    kernel->compile_ms = ms_since(start);
    std::lock_guard lock(c.mutex);
    if (kernel->from_disk) ++c.disk_hits, c.link_ms += kernel->compile_ms;
    else ++c.misses, c.compile_ms += kernel->compile_ms;
    // Two threads may have compiled the same program at once; the first one in wins.
    auto [it, fresh] = c.kernels.emplace(key.hex, std::move(kernel));
    return it->second;
}

std::vector<std::shared_ptr<const Kernel>> compile_all(const std::vector<const ir::Program*>& programs,
                                                       const Options& options) {
    std::vector<std::future<std::shared_ptr<const Kernel>>> rest;
    for (size_t i = 1; i < programs.size(); ++i)
        rest.push_back(std::async(std::launch::async, [&, i] { return compile(*programs[i], options); }));
    std::vector<std::shared_ptr<const Kernel>> out;
    if (!programs.empty()) out.push_back(compile(*programs[0], options));
    for (auto& f : rest) out.push_back(f.get());  // rethrows a failed compile's smash::Error
    return out;
}

CacheOptions cache_options() { return disk::Cache::get().options(); }
void set_cache_options(const CacheOptions& options) { disk::Cache::get().configure(options); }

CacheStats cache_stats() {
    CacheStats s;
    {
        ProcessCache& c = process_cache();
        std::lock_guard lock(c.mutex);
        s.hits = c.hits;
        s.disk_hits = c.disk_hits;
        s.misses = c.misses;
        s.compile_ms = c.compile_ms;
        s.load_ms = c.link_ms;
    }
    disk::Cache::get().add_stats(s);
    return s;
}

std::string cache_summary() {
    const CacheStats s = cache_stats();
    char line[512];
    std::snprintf(line, sizeof line, "kernels: %zu compiled (%.1f ms), %zu from disk (%.2f ms), %zu reused in process",
                  s.misses, s.compile_ms, s.disk_hits, s.load_ms, s.hits);
    std::string out = line;
    if (!s.disabled.empty()) return out + "; disk cache off (" + s.disabled + ")";
    out += "; disk cache " + s.directory + ": " + std::to_string(s.stored) + " stored";
    if (s.refused) out += ", " + std::to_string(s.refused) + " refused";
    if (s.evicted) out += ", " + std::to_string(s.evicted) + " evicted";
    if (s.store_failures) out += ", " + std::to_string(s.store_failures) + " not stored";
    return out;
}

void forget_process_kernels() {
    ProcessCache& c = process_cache();
    std::lock_guard lock(c.mutex);
    c.kernels.clear();
}

std::vector<CacheEntryInfo> verify_cache(const std::string& directory) {
    std::vector<CacheEntryInfo> entries = scan_cache(directory);
    for (CacheEntryInfo& e : entries) {
        std::string bytes;
        try {
            bytes = read_file(e.file, "kernel cache entry", 64u << 20);
        } catch (const Error& err) {
            e.problem = err.what();
            continue;
        }
        disk::Identity found;
        std::string problem;
        bool foreign = false;
        if (!disk::decode_entry(bytes, nullptr, problem, &foreign, &found)) {
            e.problem = problem;
            continue;
        }
        const size_t slash = e.file.rfind('/');
        const std::string stem = e.file.substr(slash + 1, 64);
        if (bytes.find("\nkey " + stem + "\n") == std::string::npos) {
            e.problem = "its key is not its file name (renamed or swapped)";
            continue;
        }
        e.valid = true;
        const disk::Identity here = identity(found.width);
        if (found.smash != here.smash) e.problem = "another smash build (" + found.smash + ")";
        else if (found.llvm != here.llvm) e.problem = "another LLVM (" + found.llvm + ")";
        else if (found.cpu != here.cpu || found.features != here.features) e.problem = "another CPU (" + found.cpu + ")";
        e.foreign = !e.problem.empty();
    }
    return entries;
}

uint64_t Kernel::run_packets(const uint32_t* in, size_t in_stride, uint32_t* out, size_t out_stride,
                         const float* uniforms, size_t n) const {
    // Blocks of 256 packets: the SoA scratch (<= 255 words x 256 lanes x 2) stays in L2.
    constexpr size_t block = 256;
    const int in_words = program.input_words(), out_words = program.output_words();
    thread_local std::vector<float> scratch;
    scratch.resize(static_cast<size_t>(in_words + out_words) * block);
    std::vector<const float*> in_ptrs(in_words);
    std::vector<float*> out_ptrs(out_words);
    for (int k = 0; k < in_words; ++k) in_ptrs[k] = scratch.data() + k * block;
    for (int k = 0; k < out_words; ++k) out_ptrs[k] = scratch.data() + (in_words + k) * block;
    auto* soa_in = reinterpret_cast<uint32_t*>(scratch.data());
    auto* soa_out = reinterpret_cast<uint32_t*>(scratch.data() + static_cast<size_t>(in_words) * block);
    uint64_t hits = 0;
    for (size_t first = 0; first < n; first += block) {
        const size_t count = std::min(block, n - first);
        for (size_t l = 0; l < count; ++l) {
            const uint32_t* packet = in + (first + l) * in_stride;
            for (int k = 0; k < in_words; ++k) soa_in[k * block + l] = packet[k];
        }
        hits += fn(in_ptrs.data(), out_ptrs.data(), uniforms, count, nullptr);
        for (size_t l = 0; l < count; ++l) {
            uint32_t* packet = out + (first + l) * out_stride;
            for (int k = 0; k < out_words; ++k) packet[k] = soa_out[k * block + l];
        }
    }
    return hits;
}

}  // namespace smash::jit
