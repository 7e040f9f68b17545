#include "smash/jit/kernel.hpp"

#include <pthread.h>
#include <sched.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <optional>
#include <thread>
#include <unordered_map>
#include <vector>

#include "backend.hpp"
#include "disk_cache.hpp"
#include "host.hpp"
#include "interpret.hpp"
#include "loader.hpp"
#include "packets.hpp"
#include "smash/atomic_file.hpp"
#include "smash/env.hpp"
#include "smash/error.hpp"
#include "smash/ir/printer.hpp"

namespace smash::jit {

namespace {

// SMASH_KERNEL_CACHE_MB (default 64): the kernels kept in the process, by their objects' bytes.
uint64_t process_cap_from_environment() { return disk::mib_from_environment("SMASH_KERNEL_CACHE_MB", 64ull << 20); }

// The kernels kept in this process by key, least recently used first out once their objects pass
// the cap. A kernel someone still holds stays valid when it leaves; its code is freed with its
// last holder. Callers hold `mutex`.
struct ProcessCache {
    struct Entry {
        std::shared_ptr<const Kernel> kernel;
        uint64_t last_use = 0;
    };
    std::mutex mutex;
    std::unordered_map<std::string, Entry> kernels;
    uint64_t bytes = 0, cap = process_cap_from_environment(), clock = 0;
    size_t hits = 0, disk_hits = 0, misses = 0, interpreted = 0, upgraded = 0, dropped = 0;
    double compile_ms = 0, link_ms = 0, background_ms = 0;
    // Foreground builds in flight, since when, and the wall time with at least one (wait_ms).
    int building = 0;
    std::chrono::steady_clock::time_point building_since;
    double wait_ms = 0;

    const std::shared_ptr<const Kernel>* find(const std::string& key) {
        auto it = kernels.find(key);
        if (it == kernels.end()) return nullptr;
        it->second.last_use = ++clock;
        return &it->second.kernel;
    }
    // Keeps `k` unless the key is taken (two threads compiled one program at once: the first one in
    // wins); returns the kernel kept and whether it is `k`.
    std::pair<std::shared_ptr<const Kernel>, bool> put(const std::string& key, std::shared_ptr<const Kernel> k) {
        auto [it, fresh] = kernels.try_emplace(key);
        if (!fresh) return {it->second.kernel, false};
        bytes += k->code_bytes;
        it->second = {std::move(k), ++clock};
        std::shared_ptr<const Kernel> kept = it->second.kernel;
        trim();
        return {kept, true};
    }
    void replace(const std::string& key, const std::shared_ptr<const Kernel>& old, std::shared_ptr<const Kernel> k) {
        auto it = kernels.find(key);
        if (it == kernels.end() || (old && it->second.kernel != old)) return;
        bytes += k->code_bytes;
        bytes -= it->second.kernel->code_bytes;
        it->second.kernel = std::move(k);
        trim();
    }
    void trim() {
        while (bytes > cap && kernels.size() > 1) {
            auto oldest = kernels.begin();
            for (auto it = kernels.begin(); it != kernels.end(); ++it)
                if (it->second.last_use < oldest->second.last_use) oldest = it;
            bytes -= oldest->second.kernel->code_bytes;
            kernels.erase(oldest);
            ++dropped;
        }
    }
    void clear() {
        kernels.clear();
        bytes = 0;
    }
};

ProcessCache& process_cache() {
    static ProcessCache c;
    return c;
}

// Entries shader files carried (offer_kernel_entries), by key, until a compile takes one.
struct Offered {
    std::mutex mutex;
    std::unordered_map<std::string, std::string> entries;
    size_t hits = 0, refused = 0;

    // The verified object of the entry offered for `key`, if any (taken: a kernel is linked once).
    std::optional<std::string> take(const disk::Key& key) {
        std::lock_guard lock(mutex);
        auto it = entries.find(key.hex);
        if (it == entries.end()) return std::nullopt;
        const std::string bytes = std::move(it->second);
        entries.erase(it);
        std::string problem;
        const std::optional<std::string_view> object = disk::decode_entry(bytes, &key, problem);
        if (!object) {
            ++refused;
            return std::nullopt;
        }
        return std::string(*object);
    }
};

Offered& offered() {
    static Offered o;
    return o;
}

// The printed program without its name line: two shaders that differ only in name share a kernel.
// The header that remains carries the tier and the loop limit.
std::string program_text(const ir::Program& p) {
    std::string text = ir::print(p);
    text.erase(0, text.find(" depth "));
    return text;
}

// Everything but the program that the kernel's machine code depends on; no LLVM needed to make it.
disk::Identity identity(int width) {
    return {std::string(SMASH_VERSION) + " " + disk::smash_build_id(), SMASH_LLVM_VERSION, host_cpu_info().signature,
            width, ""};
}

// The debug knobs that show or check a compile: with one set, every kernel is compiled.
bool inspecting_compiles() {
    for (const char* knob : {"SMASH_DUMP_LLVM", "SMASH_DUMP_ASM", "SMASH_VERIFY_LLVM"})
        if (env_switch(knob, false)) return true;
    const char* args = std::getenv("SMASH_LLVM_ARGS");
    return args && *args;
}

// Why an intact entry's kernel cannot run in this process ("" when it can): another smash build,
// LLVM or CPU.
std::string foreign_reason(const disk::Identity& found) {
    const disk::Identity here = identity(found.width);
    if (found.smash != here.smash) return "another smash build (" + found.smash + ")";
    if (found.llvm != here.llvm) return "another LLVM (" + found.llvm + ")";
    if (found.host != here.host) return "another CPU (" + found.cpu_name + ")";
    return "";
}

double ms_since(std::chrono::steady_clock::time_point t) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

}  // namespace

std::string host_cpu() { return backend().cpu(); }

bool width_supported(int width) {
    const HostCpu& h = host_cpu_info();
    switch (width) {
    case 16: return h.avx512f;
    case 8: return h.avx2_fma;
    case 4: return h.sse41;
    default: return false;
    }
}

int host_width() {
    for (int w : {16, 8, 4})
        if (width_supported(w)) return w;
    throw Error("JIT: this CPU has no SSE4.1; smash needs at least SSE4.1");
}

const char* to_string(Optimization o) {
    switch (o) {
    case Optimization::Auto: return "auto";
    case Optimization::Quick: return "quick";
    case Optimization::Full: return "full";
    case Optimization::Interpret: return "interpret";
    }
    return "?";
}

Optimization effective_optimization(Optimization requested) {
    static const std::optional<Optimization> forced = []() -> std::optional<Optimization> {
        const char* v = std::getenv("SMASH_JIT_OPT");
        if (!v || !*v) return std::nullopt;
        const std::string s = v;
        if (s == "quick") return Optimization::Quick;
        if (s == "full") return Optimization::Full;
        if (s == "auto") return Optimization::Auto;
        if (s == "interpret") return Optimization::Interpret;
        std::fprintf(stderr, "smash: SMASH_JIT_OPT='%s' is not quick, full, auto or interpret; ignored\n", v);
        return std::nullopt;
    }();
    return forced.value_or(requested);
}

std::shared_ptr<const Kernel> Kernel::successor() const {
    std::lock_guard lock(successor_mutex_);
    return successor_;
}

void Kernel::set_successor(std::shared_ptr<const Kernel> next) const {
    std::lock_guard lock(successor_mutex_);
    successor_ = std::move(next);
}

namespace {

// How far a compile goes: every way to a kernel (all), only those without LLVM (lookup: the
// caches and the interpreter, nullptr where LLVM would have to compile), or the rest after a
// lookup of the same program (make: the disk entry is not read twice, so a refused one counts once).
enum class Step { all, lookup, make };

// A kernel: the disk cache's verified object when there is one (and `use_disk`), else the
// interpreter's (level Interpret, where it runs the program), else LLVM's at `level` (Quick where
// the interpreter was asked for, or Full; nullptr instead at Step::lookup); Full objects are stored
// for later processes.
std::shared_ptr<Kernel> build(const ir::Program& p, int width, const disk::Key& key, Optimization level, bool use_disk,
                              Step step = Step::all) {
    const char* symbol = "smash_kernel";
    // The kernel's name for profilers and debuggers: shader, stage, width, precision tier and
    // optimisation, as phong0.vs.w16.accurate or pnm1.fs.w8.fast.quick.
    const std::string stage = p.depth == 0 ? "vs" : p.depth == 1 ? "fs" : "d" + std::to_string(p.depth);
    auto name_at = [&](Optimization o) {
        return p.name + "." + stage + ".w" + std::to_string(width) + "." + ir::to_string(p.tier) +
               (o == Optimization::Quick ? ".quick" : "");
    };
    const auto start = std::chrono::steady_clock::now();
    auto kernel = std::make_shared<Kernel>();
    kernel->width = width;
    kernel->program = p;
    kernel->key = key.hex;
    disk::Cache& store = disk::Cache::get();
    const bool reuse = use_disk && step != Step::make && !inspecting_compiles();
    std::optional<std::string> object = reuse ? offered().take(key) : std::nullopt;
    const bool from_file = object.has_value();
    if (!object && reuse) object = store.load(key);
    std::optional<LoadedCode> linked;
    if (object) try {
            linked = load_object(*object, name_at(Optimization::Full), symbol);
        } catch (const Error& e) {
            // Verified, yet not linkable here: refused like any bad entry, and compiled anew.
            if (from_file) {
                std::lock_guard lock(offered().mutex);
                ++offered().refused;
            } else {
                store.refuse(key, e.what());
            }
            object.reset();
        }
    if (object && from_file) {
        std::lock_guard lock(offered().mutex);
        ++offered().hits;
    }
    kernel->from_disk = object.has_value();
    if (!object && level == Optimization::Interpret) {
        std::string why;
        kernel->interpreted = prepare_interpreted(p, width, &why);
        if (kernel->interpreted) {
            kernel->optimization = Optimization::Interpret;
            kernel->compile_ms = ms_since(start);
            return kernel;
        }
        level = Optimization::Quick;
    }
    if (!object && step == Step::lookup) return nullptr;
    kernel->optimization = object ? Optimization::Full : level;
    if (!object) {
        Backend& llvm = backend();
        const std::string name = name_at(level);
        object = llvm.compile(p, width, symbol, name, level == Optimization::Quick);
        linked = load_object(*object, name, symbol);
        if (level == Optimization::Full) store.store(key, *object, llvm.cpu());
    }
    kernel->fn = reinterpret_cast<KernelFn>(linked->entry);
    kernel->code = std::move(linked->code);
    kernel->code_bytes = object->size();
    if (kernel->optimization == Optimization::Full) kernel->object = std::move(*object);
    kernel->compile_ms = ms_since(start);
    return kernel;
}

// The Full compiles that Optimization::Auto leaves for later, one at a time in a thread of their
// own. Constructed after the caches (on the first Auto compile) and so destroyed before them.
//
// At exit the queued compiles still run: their kernels go to the disk cache, so that the next
// process starts warm (a one-frame render would otherwise never fill it). They must finish before
// any static object is destroyed, LLVM's included: statics that LLVM makes on first use during a
// background compile were made after this object, so they go first, while later compiles still use
// them (a crash in LLVM's register allocator at exit, about one run in 40 under load). A
// thread-local object's destructor on the thread that calls exit runs before every static
// destructor ([basic.start.term]): `ExitDrain` below, armed on the main thread, finishes the
// compiles there; the destructor here is the fallback for an exit from another thread.
class Background {
public:
    static Background& get() {
        static Background b;
        instance_.store(&b, std::memory_order_release);
        return b;
    }
    // The background compiles finished at exit, or nullptr where none was ever queued.
    static Background* existing() { return instance_.load(std::memory_order_acquire); }
    void enqueue(std::shared_ptr<const Kernel> quick, disk::Key key) {
        std::lock_guard lock(mutex_);
        if (!thread_.joinable()) thread_ = std::thread([this] { work(); });
        jobs_.push_back({std::move(quick), std::move(key)});
        wake_.notify_all();
    }
    void wait_idle() {
        std::unique_lock lock(mutex_);
        idle_.wait(lock, [&] { return jobs_.empty() && !busy_; });
    }
    // Runs the queued compiles to their end and stops the thread (at exit; idempotent).
    void finish() {
        std::thread thread;
        {
            std::lock_guard lock(mutex_);
            stop_ = true;
            wake_.notify_all();
            thread = std::move(thread_);
        }
        if (!thread.joinable()) return;
        // Exit waits for them now: at idle priority, busy cores would starve them for seconds.
        sched_param normal{};
        pthread_setschedparam(thread.native_handle(), SCHED_OTHER, &normal);
        thread.join();
    }
    ~Background() { finish(); }

private:
    struct Job {
        std::shared_ptr<const Kernel> quick;
        disk::Key key;
    };
    void work() {
        // Only idle cores: on a machine whose cores all draw, the optimised kernels would take
        // a core from the very frames they are meant to speed up (measured by bench/startup on
        // 2 vCPUs: Auto's second frame 29.7 ms against Quick-only's 17.5).
        sched_param idle{};
        pthread_setschedparam(pthread_self(), SCHED_IDLE, &idle);
        std::unique_lock lock(mutex_);
        for (;;) {
            wake_.wait(lock, [&] { return stop_ || !jobs_.empty(); });
            if (jobs_.empty()) return;  // stopping, with nothing left to do
            Job job = std::move(jobs_.front());
            jobs_.pop_front();
            busy_ = true;
            lock.unlock();
            try {
                // Another process may have stored it meanwhile: then it is loaded, not compiled.
                std::shared_ptr<Kernel> full =
                    build(job.quick->program, job.quick->width, job.key, Optimization::Full, true);
                ProcessCache& c = process_cache();
                {
                    std::lock_guard cache_lock(c.mutex);
                    ++c.upgraded;
                    c.background_ms += full->compile_ms;
                    c.replace(job.key.hex, job.quick, full);
                }
                job.quick->set_successor(std::move(full));
            } catch (const std::exception&) {
                // The Quick kernel stays in use: it gives the same results.
            }
            lock.lock();
            busy_ = false;
            idle_.notify_all();
        }
    }
    std::mutex mutex_;
    std::condition_variable wake_, idle_;
    std::deque<Job> jobs_;
    bool busy_ = false, stop_ = false;
    std::thread thread_;
    static inline std::atomic<Background*> instance_{nullptr};
};

// Finishes the background compiles when the main thread ends the process (returning from main or
// calling exit), before static objects are destroyed. Other threads end without waiting.
struct ExitDrain {
    bool armed = false;
    ~ExitDrain() {
        if (Background* b = Background::existing(); b && ::gettid() == ::getpid()) b->finish();
    }
};
thread_local ExitDrain exit_drain;
// Armed as the library loads, on the thread that loads it: the main thread for a program linked
// with smash, which is the one that usually ends the process.
[[maybe_unused]] const bool exit_drain_armed = (exit_drain.armed = true);

}  // namespace

void wait_for_background_compiles() { Background::get().wait_idle(); }

namespace {

// A build the caller waits for, counted in CacheStats::wait_ms: overlapping ones count once, so a
// pair built in two threads counts the time until both are ready.
class Waiting {
public:
    explicit Waiting(ProcessCache& c) : c_(c) {
        std::lock_guard lock(c_.mutex);
        if (c_.building++ == 0) c_.building_since = std::chrono::steady_clock::now();
    }
    ~Waiting() {
        std::lock_guard lock(c_.mutex);
        if (--c_.building == 0) c_.wait_ms += ms_since(c_.building_since);
    }
    Waiting(const Waiting&) = delete;
    Waiting& operator=(const Waiting&) = delete;

private:
    ProcessCache& c_;
};

// build(), counted in wait_ms.
std::shared_ptr<Kernel> build_waited(ProcessCache& c, const ir::Program& p, int width, const disk::Key& key,
                                     Optimization level, bool use_disk = true, Step step = Step::all) {
    const Waiting waiting(c);
    return build(p, width, key, level, use_disk, step);
}

// A kernel made when asked for, in the counters (misses: LLVM's compiles and the interpreter's).
void count_made(ProcessCache& c, const Kernel& k) {
    ++c.misses, c.compile_ms += k.compile_ms;
    if (k.optimization == Optimization::Interpret) ++c.interpreted;
}

// Optimization::Interpret asked for: an interpreted kernel, kept in the process under a key of
// its own (a Full kernel of the program does not stand in for it), Quick where there is none.
std::shared_ptr<const Kernel> interpret(ProcessCache& c, const ir::Program& p, int width, const disk::Key& key,
                                        Step step) {
    const std::string id = key.hex + ".interpret";
    {
        std::lock_guard lock(c.mutex);
        if (const std::shared_ptr<const Kernel>* found = c.find(id)) {
            ++c.hits;
            return *found;
        }
    }
    std::shared_ptr<const Kernel> kernel = build_waited(c, p, width, key, Optimization::Interpret, false, step);
    if (!kernel) return nullptr;
    std::lock_guard lock(c.mutex);
    count_made(c, *kernel);
    return c.put(id, kernel).first;
}

std::shared_ptr<const Kernel> compile_step(const ir::Program& optimized, const Options& options, Step step) {
    const int width = options.width ? options.width : host_width();
    if (!width_supported(width))
        throw Error("JIT: shader '" + optimized.name + "': SIMD width " + std::to_string(width) +
                    " is not supported on this CPU (" + host_cpu_info().brand +
                    "); use 0 (host), or one of 4, 8, 16 the CPU runs");
    const Optimization requested = effective_optimization(options.optimization);
    const disk::Key key = disk::make_key(identity(width), program_text(optimized));
    ProcessCache& c = process_cache();
    if (requested == Optimization::Interpret) return interpret(c, optimized, width, key, step);
    std::shared_ptr<const Kernel> quick;  // found, but Full was asked for and is not ready
    {
        std::lock_guard lock(c.mutex);
        if (const std::shared_ptr<const Kernel>* found = c.find(key.hex)) {
            if (requested != Optimization::Full || (*found)->optimization == Optimization::Full) {
                ++c.hits;
                return *found;
            }
            quick = *found;
        }
    }
    if (quick) {
        if (std::shared_ptr<const Kernel> next = quick->successor()) return next;
        if (step == Step::lookup) return nullptr;
        std::shared_ptr<const Kernel> full = build_waited(c, optimized, width, key, Optimization::Full);
        quick->set_successor(full);
        std::lock_guard lock(c.mutex);
        count_made(c, *full);
        c.replace(key.hex, nullptr, full);
        return full;
    }
    const Optimization level = requested == Optimization::Auto ? Optimization::Interpret : requested;
    std::shared_ptr<const Kernel> kernel = build_waited(c, optimized, width, key, level, true, step);
    if (!kernel) return nullptr;
    std::lock_guard lock(c.mutex);
    if (kernel->from_disk) ++c.disk_hits, c.link_ms += kernel->compile_ms;
    else count_made(c, *kernel);
    auto [kept, fresh] = c.put(key.hex, kernel);
    if (fresh && requested == Optimization::Auto && kernel->optimization != Optimization::Full)
        Background::get().enqueue(kernel, key);
    return kept;
}

}  // namespace

std::shared_ptr<const Kernel> compile(const ir::Program& optimized, const Options& options) {
    return compile_step(optimized, options, Step::all);
}

// The kernels found or made without LLVM first, one after another (a disk hit takes ~0.3 ms, a
// thread's start ~0.5 ms); then those LLVM compiles, in parallel threads.
std::vector<std::shared_ptr<const Kernel>> compile_all(const std::vector<const ir::Program*>& programs,
                                                       const Options& options) {
    std::vector<std::shared_ptr<const Kernel>> out(programs.size());
    std::vector<size_t> left;
    for (size_t i = 0; i < programs.size(); ++i)
        if (!(out[i] = compile_step(*programs[i], options, Step::lookup))) left.push_back(i);
    std::vector<std::future<std::shared_ptr<const Kernel>>> rest;
    for (size_t k = 1; k < left.size(); ++k)
        rest.push_back(std::async(std::launch::async,
                                  [&, i = left[k]] { return compile_step(*programs[i], options, Step::make); }));
    if (!left.empty()) out[left[0]] = compile_step(*programs[left[0]], options, Step::make);
    for (size_t k = 1; k < left.size(); ++k)
        out[left[k]] = rest[k - 1].get();  // rethrows a failed compile's smash::Error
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
        s.interpreted = c.interpreted;
        s.compile_ms = c.compile_ms;
        s.wait_ms = c.wait_ms;
        s.load_ms = c.link_ms;
        s.upgraded = c.upgraded;
        s.process_kernels = c.kernels.size();
        s.process_bytes = c.bytes;
        s.process_dropped = c.dropped;
        s.live_code = live_code();
        s.background_ms = c.background_ms;
    }
    {
        Offered& o = offered();
        std::lock_guard lock(o.mutex);
        s.file_hits = o.hits;
        s.file_refused = o.refused;
    }
    disk::Cache::get().add_stats(s);
    return s;
}

std::string cache_summary() {
    const CacheStats s = cache_stats();
    char line[512];
    std::snprintf(line, sizeof line,
                  "kernels: %zu compiled (%.1f ms; %zu of them interpreted), %zu from disk (%.2f ms), %zu reused in "
                  "process, %zu optimised in the background (%.1f ms)",
                  s.misses, s.compile_ms, s.interpreted, s.disk_hits, s.load_ms, s.hits, s.upgraded, s.background_ms);
    std::string out = line;
    if (!s.disabled.empty()) return out + "; disk cache off (" + s.disabled + ")";
    out += "; disk cache " + s.directory + ": " + std::to_string(s.stored) + " stored";
    if (s.refused) out += ", " + std::to_string(s.refused) + " refused";
    if (s.evicted) out += ", " + std::to_string(s.evicted) + " evicted";
    if (s.store_failures) out += ", " + std::to_string(s.store_failures) + " not stored";
    return out;
}

void set_process_cache_cap(uint64_t bytes) {
    ProcessCache& c = process_cache();
    std::lock_guard lock(c.mutex);
    c.cap = bytes;
    c.trim();
}

void forget_process_kernels() {
    {
        ProcessCache& c = process_cache();
        std::lock_guard lock(c.mutex);
        c.clear();
    }
    Offered& o = offered();
    std::lock_guard lock(o.mutex);
    o.entries.clear();
}

std::vector<std::string> kernel_entries(const std::string& program_name) {
    std::vector<std::pair<std::string, std::shared_ptr<const Kernel>>> found;
    {
        ProcessCache& c = process_cache();
        std::lock_guard lock(c.mutex);
        for (const auto& [key, entry] : c.kernels) {
            std::shared_ptr<const Kernel> k = entry.kernel;
            if (k->optimization != Optimization::Full) k = k->successor();
            if (k && !k->object.empty() && k->program.name == program_name) found.emplace_back(key, k);
        }
    }
    std::sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    std::vector<std::string> out;
    for (const auto& [key, k] : found) {
        disk::Identity id = identity(k->width);
        id.cpu_name = host_cpu_info().brand;
        out.push_back(disk::encode_entry({key, id}, k->object));
    }
    return out;
}

size_t offer_kernel_entries(const std::vector<std::string>& entries) {
    size_t taken = 0;
    Offered& o = offered();
    for (const std::string& bytes : entries) {
        std::string problem;
        disk::Identity found;
        const bool intact = disk::decode_entry(bytes, nullptr, problem, nullptr, &found).has_value();
        const size_t at = bytes.find("\nkey ");
        const bool usable =
            intact && at != std::string::npos && foreign_reason(found).empty() && width_supported(found.width);
        std::lock_guard lock(o.mutex);
        if (!usable) {
            ++o.refused;
            continue;
        }
        o.entries.insert_or_assign(bytes.substr(at + 5, 64), bytes);  // the latest offer of a key counts
        ++taken;
    }
    return taken;
}

std::vector<CacheEntryInfo> verify_cache(const std::string& directory) {
    std::vector<CacheEntryInfo> entries = scan_cache(directory);
    for (CacheEntryInfo& e : entries) {
        std::string bytes;
        try {
            bytes = read_file(e.file, "kernel cache entry", disk::max_entry_bytes);
        } catch (const Error& err) {
            e.problem = err.what();
            continue;
        }
        disk::Identity found;
        std::string problem;
        bool foreign = false;
        const std::optional<std::string_view> object = disk::decode_entry(bytes, nullptr, problem, &foreign, &found);
        if (!object) {
            e.problem = problem;
            continue;
        }
        const size_t slash = e.file.rfind('/');
        const std::string stem = e.file.substr(slash + 1, 64);
        if (bytes.find("\nkey " + stem + "\n") == std::string::npos) {
            e.problem = "its key is not its file name (renamed or swapped)";
            continue;
        }
        // Linked as a process would link it (and unmapped again; nothing runs): every header,
        // section, symbol and relocation of the object checked.
        try {
            load_object(*object, e.file, "smash_kernel");
        } catch (const Error& err) {
            e.problem = std::string("its object cannot be linked: ") + err.what();
            continue;
        }
        e.valid = true;
        e.problem = foreign_reason(found);
        e.foreign = !e.problem.empty();
    }
    return entries;
}

uint64_t Kernel::run_packets(const uint32_t* in, size_t in_stride, uint32_t* out, size_t out_stride,
                             const float* uniforms, size_t n) const {
    // Blocks of 256 packets, transposed to SoA rows in this thread's scratch and back: 23 words
    // (the Phong vertex shader's) take 24 KiB, in L1. Rows lie 256 + 16 words apart, so that rows
    // four apart do not meet at one 4 KiB offset (loads then wait on unrelated stores).
    constexpr size_t block = 256, row_stride = block + 16;
    const int in_words = program.input_words(), out_words = program.output_words();
    struct Scratch {
        std::vector<uint32_t> words;
        std::vector<const float*> in;
        std::vector<float*> out;
    };
    thread_local Scratch scratch;
    scratch.words.resize(static_cast<size_t>(in_words + out_words) * row_stride + 16);
    scratch.in.resize(in_words);
    scratch.out.resize(out_words);
    // Rows on 64-byte lines: the kernel's row loads and the tiles' stores split none.
    uint32_t* rows = scratch.words.data() + (16 - reinterpret_cast<uintptr_t>(scratch.words.data()) / 4 % 16) % 16;
    uint32_t* soa_in = rows;
    uint32_t* soa_out = rows + static_cast<size_t>(in_words) * row_stride;
    for (int k = 0; k < in_words; ++k) scratch.in[k] = reinterpret_cast<const float*>(soa_in + k * row_stride);
    for (int k = 0; k < out_words; ++k) scratch.out[k] = reinterpret_cast<float*>(soa_out + k * row_stride);
    // The tiles are host code: the widest the CPU runs, whatever the kernel's width (a 4-lane
    // kernel on an AVX-512 CPU copies by AVX-512 tiles).
    const PacketTiles tiles = host_cpu_info().avx512f && host_cpu_info().avx2_fma ? PacketTiles::Avx512x16
                              : host_cpu_info().avx2_fma                          ? PacketTiles::Avx2x8
                                                                                  : PacketTiles::Sse4x4;
    uint64_t hits = 0;
    for (size_t first = 0; first < n; first += block) {
        const size_t count = std::min(block, n - first);
        packets_to_rows(tiles, in + first * in_stride, in_stride, in_words, count, soa_in, row_stride);
        hits += run_soa(scratch.in.data(), scratch.out.data(), uniforms, count);
        rows_to_packets(tiles, soa_out, row_stride, out_words, count, out + first * out_stride, out_stride);
    }
    return hits;
}

}  // namespace smash::jit
