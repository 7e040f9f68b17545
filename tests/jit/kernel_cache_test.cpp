// The persistent kernel cache (jit/disk_cache.cpp): hits skip LLVM, every kind of damaged or
// foreign entry is refused and replaced, processes share a directory, the cap evicts the least
// recently used entries, and an unsafe directory is refused.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cache_programs.hpp"
#include "smash/atomic_file.hpp"
#include "smash/jit/cache.hpp"
#include "smash/jit/kernel.hpp"
#include "smash/sha256.hpp"

namespace smash::test {
namespace {

namespace fs = std::filesystem;

// A fresh cache directory for one test, restored to the previous settings afterwards.
class KernelCache : public testing::Test {
protected:
    void SetUp() override {
        saved_ = jit::cache_options();
        char pattern[] = "/tmp/smash-cache-test-XXXXXX";
        ASSERT_NE(mkdtemp(pattern), nullptr);
        dir_ = pattern;
        use(dir_);
    }
    void TearDown() override {
        jit::set_cache_options(saved_);
        jit::forget_process_kernels();
        std::error_code ec;
        fs::permissions(dir_, fs::perms::owner_all, ec);
        fs::remove_all(dir_, ec);
    }
    void use(const std::string& dir, uint64_t max_bytes = 256ull << 20) {
        jit::CacheOptions o;
        o.directory = dir;
        o.max_bytes = max_bytes;
        jit::set_cache_options(o);
        jit::forget_process_kernels();
    }
    std::vector<std::string> entries() const {
        std::vector<std::string> out;
        for (const jit::CacheEntryInfo& e : jit::scan_cache(dir_)) out.push_back(e.file);
        return out;
    }
    // Runs a kernel for cache_program(k) on a few lanes and compares with the formula in double.
    static void expect_correct(const jit::Kernel& kernel, float k) {
        float x[5] = {0.5f, -1.25f, 3.0f, 0.0f, 100.0f}, y[5] = {4.0f, -9.0f, 0.25f, 2.0f, 1e-30f}, o[5] = {};
        const float* in[2] = {x, y};
        float* out[1] = {o};
        kernel.run_soa(in, out, nullptr, 5);
        for (int l = 0; l < 5; ++l) {
            const double want = std::sin(double(x[l]) * k) + std::sqrt(std::fabs(double(y[l]))) * k;
            EXPECT_NEAR(o[l], want, 1e-5 * (1 + std::fabs(want))) << "lane " << l;
        }
    }
    std::string dir_;
    jit::CacheOptions saved_;
};

TEST_F(KernelCache, HitSkipsLLVMAndRunsTheSameCode) {
    const ir::Program p = cache_program(1.5f);
    const jit::CacheStats s0 = jit::cache_stats();
    const auto compiled = jit::compile(p);
    const jit::CacheStats s1 = jit::cache_stats();
    EXPECT_EQ(s1.misses - s0.misses, 1u);
    EXPECT_EQ(s1.stored - s0.stored, 1u);
    EXPECT_FALSE(compiled->from_disk);
    ASSERT_EQ(entries().size(), 1u);

    jit::forget_process_kernels();
    const auto loaded = jit::compile(p);
    const jit::CacheStats s2 = jit::cache_stats();
    EXPECT_EQ(s2.misses, s1.misses) << "a disk hit must not run LLVM";
    EXPECT_EQ(s2.disk_hits - s1.disk_hits, 1u);
    EXPECT_TRUE(loaded->from_disk);
    EXPECT_NE(loaded->fn, compiled->fn);
    expect_correct(*loaded, 1.5f);
    // Bit for bit the same results as the kernel LLVM compiled.
    std::vector<float> x(1000), y(1000), a(1000), b(1000);
    for (int i = 0; i < 1000; ++i) x[i] = std::ldexp(float(i) - 500.5f, i % 40 - 20), y[i] = float(i) * 0.37f - 100;
    const float* in[2] = {x.data(), y.data()};
    float* oa[1] = {a.data()};
    float* ob[1] = {b.data()};
    compiled->run_soa(in, oa, nullptr, 1000);
    loaded->run_soa(in, ob, nullptr, 1000);
    for (int i = 0; i < 1000; ++i) EXPECT_EQ(std::bit_cast<uint32_t>(a[i]), std::bit_cast<uint32_t>(b[i])) << i;
}

// wait_ms is the wall time with a build in flight: it covers every build it waited for, the
// sequential ones one after the other, the parallel ones at least as long as the longest, and a
// kernel found in the process adds nothing.
TEST_F(KernelCache, WaitTimeCountsOverlappingBuildsOnce) {
    const double w0 = jit::cache_stats().wait_ms;
    const auto a = jit::compile(cache_program(31.0f)), b = jit::compile(cache_program(32.0f));
    const double w1 = jit::cache_stats().wait_ms;
    EXPECT_GE(w1 - w0, a->compile_ms + b->compile_ms);
    jit::compile(cache_program(31.0f));  // found in the process
    EXPECT_EQ(jit::cache_stats().wait_ms, w1);

    const ir::Program p = cache_program(33.0f), q = cache_program(34.0f);
    const auto pair = jit::compile_all({&p, &q});
    const double w2 = jit::cache_stats().wait_ms;
    EXPECT_GE(w2 - w1, std::max(pair[0]->compile_ms, pair[1]->compile_ms));
    EXPECT_FALSE(pair[0]->from_disk);
    EXPECT_FALSE(pair[1]->from_disk);
}

TEST_F(KernelCache, ShadersDifferingOnlyInNameShareAnEntry) {
    jit::compile(cache_program(2.0f, "first"));
    jit::forget_process_kernels();
    const auto second = jit::compile(cache_program(2.0f, "second"));
    EXPECT_TRUE(second->from_disk);
    EXPECT_EQ(entries().size(), 1u);
    // Another tier or width is another kernel.
    jit::compile(cache_program(2.0f, "first", ir::Tier::Fast));
    EXPECT_EQ(entries().size(), 2u);
    if (jit::width_supported(4) && jit::host_width() != 4) {
        jit::Options o;
        o.width = 4;
        jit::compile(cache_program(2.0f), o);
        EXPECT_EQ(entries().size(), 3u);
    }
}

// Each way an entry can go wrong: refused (counted), recompiled (a correct kernel), and replaced
// by a good entry.
TEST_F(KernelCache, DamagedAndForeignEntriesAreRefusedAndReplaced) {
    const std::vector<std::pair<const char*, std::function<void(std::string&, const std::string&)>>> damage = {
        {"flip a byte of the object", [](std::string& b, const std::string&) { b[b.size() - 100] ^= 0x10; }},
        {"flip a byte of the key", [](std::string& b, const std::string&) { b[b.find("\nkey ") + 7] ^= 1; }},
        {"cut the file", [](std::string& b, const std::string&) { b.resize(b.size() / 2); }},
        {"cut to nothing", [](std::string& b, const std::string&) { b.clear(); }},
        {"append bytes", [](std::string& b, const std::string&) { b += "extra"; }},
        {"change the CPU field",
         [](std::string& b, const std::string&) {
             const size_t at = b.find("\nhost ") + 6;
             b.insert(at, "Other");
         }},
        {"change the LLVM field",
         [](std::string& b, const std::string&) {
             const size_t at = b.find("\nllvm ") + 6;
             b[at] = b[at] == '9' ? '8' : '9';
         }},
        {"a newer format", [](std::string& b, const std::string&) { b[b.find('\n') - 1] = '3'; }},
        {"an older format", [](std::string& b, const std::string&) { b[b.find('\n') - 1] = '1'; }},
        {"another entry's contents", [](std::string& b, const std::string& other) { b = other; }},
    };
    // A second entry to swap in.
    jit::compile(cache_program(7.0f));
    ASSERT_EQ(entries().size(), 1u);
    const std::string other = read_file(entries()[0], "entry", 1u << 26);

    for (const auto& [what, hurt] : damage) {
        SCOPED_TRACE(what);
        const float k = 3.0f;
        use(dir_);
        fs::remove_all(dir_);
        fs::create_directory(dir_);
        jit::compile(cache_program(k));
        ASSERT_EQ(entries().size(), 1u);
        const std::string path = entries()[0];
        std::string bytes = read_file(path, "entry", 1u << 26);
        const std::string good = bytes;
        hurt(bytes, other);
        ASSERT_NE(bytes, good);
        write_file_atomically(path, bytes, "entry");

        jit::forget_process_kernels();
        const jit::CacheStats before = jit::cache_stats();
        const auto kernel = jit::compile(cache_program(k));
        const jit::CacheStats after = jit::cache_stats();
        EXPECT_EQ(after.refused - before.refused, 1u) << after.last_problem;
        EXPECT_EQ(after.misses - before.misses, 1u);
        EXPECT_EQ(after.disk_hits, before.disk_hits);
        EXPECT_FALSE(kernel->from_disk);
        expect_correct(*kernel, k);
        // Replaced by a good entry, which the next process loads.
        const std::vector<jit::CacheEntryInfo> scan = jit::verify_cache(dir_);
        ASSERT_EQ(scan.size(), 1u);
        EXPECT_TRUE(scan[0].valid && !scan[0].foreign) << scan[0].problem;
        jit::forget_process_kernels();
        EXPECT_TRUE(jit::compile(cache_program(k))->from_disk);
    }
}

TEST_F(KernelCache, VerifyNamesWhatIsWrong) {
    jit::compile(cache_program(1.0f));
    jit::compile(cache_program(2.0f));
    std::vector<std::string> files = entries();
    ASSERT_EQ(files.size(), 2u);
    // Swap the two entries' contents: each is intact but under the other's name.
    const std::string a = read_file(files[0], "entry", 1u << 26), b = read_file(files[1], "entry", 1u << 26);
    write_file_atomically(files[0], b, "entry");
    write_file_atomically(files[1], a, "entry");
    for (const jit::CacheEntryInfo& e : jit::verify_cache(dir_)) {
        EXPECT_FALSE(e.valid);
        EXPECT_NE(e.problem.find("file name"), std::string::npos) << e.problem;
    }
    write_file_atomically(files[0], a, "entry");
    std::string cpu = b;
    cpu.insert(cpu.find("\nhost ") + 6, "Other");
    write_file_atomically(files[1], cpu, "entry");
    const std::vector<jit::CacheEntryInfo> scan = jit::verify_cache(dir_);
    EXPECT_TRUE(scan[0].valid && !scan[0].foreign) << scan[0].problem;
    EXPECT_TRUE(scan[1].valid && scan[1].foreign);
    EXPECT_NE(scan[1].problem.find("another CPU"), std::string::npos) << scan[1].problem;
    // An object that is not ELF, under a checksum that matches it: intact, but not linkable.
    std::string bad = a;
    const size_t object = bad.find("\n\n") + 2;
    bad[object + 3] = 'G';  // \x7fELF -> \x7fELG
    const size_t sum = bad.find(' ', bad.find("\nobject ") + 8) + 1;
    bad.replace(sum, 64, sha256_hex(std::string_view(bad).substr(object)));
    write_file_atomically(files[0], bad, "entry");
    const std::vector<jit::CacheEntryInfo> relinked = jit::verify_cache(dir_);
    EXPECT_FALSE(relinked[0].valid);
    EXPECT_NE(relinked[0].problem.find("cannot be linked"), std::string::npos) << relinked[0].problem;
    EXPECT_EQ(jit::clear_cache(dir_), 2u);
    EXPECT_TRUE(entries().empty());
}

TEST_F(KernelCache, CapEvictsTheLeastRecentlyUsed) {
    jit::compile(cache_program(0.5f));
    const uint64_t entry = jit::scan_cache(dir_).at(0).bytes;
    // Room for about four entries; the first one is used again before the others come.
    use(dir_, entry * 4 + entry / 2);
    const std::string first = entries().at(0);
    for (int i = 1; i <= 8; ++i) {
        jit::compile(cache_program(0.5f + float(i)));
        jit::forget_process_kernels();
        EXPECT_TRUE(jit::compile(cache_program(0.5f))->from_disk) << "the entry in use was evicted at " << i;
    }
    uint64_t total = 0;
    for (const jit::CacheEntryInfo& e : jit::scan_cache(dir_)) total += e.bytes;
    EXPECT_LE(total, entry * 4 + entry / 2);
    EXPECT_GE(jit::cache_stats().evicted, 4u);
    const std::vector<std::string> left = entries();
    EXPECT_NE(std::find(left.begin(), left.end(), first), left.end());
    // The newest entry is kept too.
    jit::forget_process_kernels();
    EXPECT_TRUE(jit::compile(cache_program(8.5f))->from_disk);
}

TEST_F(KernelCache, DirectoryWritableByOthersIsRefused) {
    ASSERT_EQ(::chmod(dir_.c_str(), 0777), 0);
    use(dir_);
    const auto kernel = jit::compile(cache_program(4.0f));
    expect_correct(*kernel, 4.0f);
    const jit::CacheStats s = jit::cache_stats();
    EXPECT_NE(s.disabled.find("writable by other users"), std::string::npos) << s.disabled;
    EXPECT_NE(s.disabled.find(dir_), std::string::npos);
    EXPECT_TRUE(entries().empty()) << "nothing may be written to an unsafe directory";
    EXPECT_NE(jit::cache_summary().find("disk cache off"), std::string::npos);
    ASSERT_EQ(::chmod(dir_.c_str(), 0700), 0);
    use(dir_);
    jit::compile(cache_program(4.0f));
    EXPECT_EQ(entries().size(), 1u);
}

TEST_F(KernelCache, OffStoresNothing) {
    jit::CacheOptions o;
    o.enabled = false;
    o.directory = dir_;
    jit::set_cache_options(o);
    jit::compile(cache_program(5.0f));
    EXPECT_TRUE(entries().empty());
    EXPECT_FALSE(jit::cache_stats().disabled.empty());
}

TEST(KernelCacheOptions, FromTheEnvironment) {
    auto with = [](std::vector<std::pair<const char*, const char*>> env) {
        const char* names[] = {"SMASH_CACHE", "SMASH_CACHE_DIR", "XDG_CACHE_HOME", "HOME", "SMASH_CACHE_MAX_MB"};
        std::vector<std::pair<std::string, std::optional<std::string>>> saved;
        for (const char* n : names) {
            const char* v = std::getenv(n);
            saved.push_back({n, v ? std::optional<std::string>(v) : std::nullopt});
            unsetenv(n);
        }
        for (auto& [n, v] : env) setenv(n, v, 1);
        const jit::CacheOptions o = jit::cache_options_from_environment();
        for (auto& [n, v] : saved)
            if (v) setenv(n.c_str(), v->c_str(), 1);
            else unsetenv(n.c_str());
        return o;
    };
    EXPECT_EQ(with({{"HOME", "/home/u"}}).directory, "/home/u/.cache/smash");
    EXPECT_EQ(with({{"HOME", "/home/u"}, {"XDG_CACHE_HOME", "/x"}}).directory, "/x/smash");
    EXPECT_EQ(with({{"HOME", "/home/u"}, {"XDG_CACHE_HOME", "/x"}, {"SMASH_CACHE_DIR", "/d"}}).directory, "/d");
    EXPECT_TRUE(with({{"HOME", "/h"}}).enabled);
    for (const char* off : {"off", "0", "false", "no"})
        EXPECT_FALSE(with({{"HOME", "/h"}, {"SMASH_CACHE", off}}).enabled);
    EXPECT_TRUE(with({{"HOME", "/h"}, {"SMASH_CACHE", "on"}}).enabled);
    EXPECT_EQ(with({{"HOME", "/h"}}).max_bytes, 256ull << 20);
    EXPECT_EQ(with({{"HOME", "/h"}, {"SMASH_CACHE_MAX_MB", "16"}}).max_bytes, 16ull << 20);
    EXPECT_FALSE(with({}).enabled) << "no HOME and no directory: nowhere to cache";
}

// Cold processes of their own: two fill one directory at once, then a third finds every kernel.
TEST_F(KernelCache, ProcessesShareOneDirectory) {
    auto run = [&](int first, int count) {
        const std::string cmd = "SMASH_CACHE_DIR='" + dir_ + "' " SMASH_CACHE_CHILD " " + std::to_string(first) + " " +
                                std::to_string(count);
        FILE* pipe = ::popen(cmd.c_str(), "r");
        return pipe;
    };
    // misses, disk hits, refused, stored, bad lanes, and (out[5]) whether libLLVM was mapped.
    auto finish = [](FILE* pipe, size_t out[6]) {
        double load_ms = 0, compile_ms = 0;
        const int got = std::fscanf(pipe, "%zu %zu %zu %zu %zu %lf %lf %zu", &out[0], &out[1], &out[2], &out[3],
                                    &out[4], &load_ms, &compile_ms, &out[5]);
        const int status = ::pclose(pipe);
        EXPECT_EQ(got, 8);
        EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0);
    };
    size_t a[6] = {}, b[6] = {}, c[6] = {};
    FILE* pa = run(0, 12);
    FILE* pb = run(0, 12);  // the same kernels, at the same time
    ASSERT_TRUE(pa && pb);
    finish(pa, a);
    finish(pb, b);
    EXPECT_EQ(a[2] + b[2], 0u) << "a half-written entry was seen";
    EXPECT_EQ(a[0] + a[1], 12u);
    EXPECT_EQ(b[0] + b[1], 12u);
    const std::vector<jit::CacheEntryInfo> scan = jit::verify_cache(dir_);
    EXPECT_EQ(scan.size(), 12u);
    for (const jit::CacheEntryInfo& e : scan) EXPECT_TRUE(e.valid && !e.foreign) << e.file << ": " << e.problem;
    for (const auto& f : fs::directory_iterator(dir_))
        EXPECT_EQ(f.path().extension(), ".smk") << "left behind: " << f.path();
    FILE* pc = run(0, 12);
    ASSERT_TRUE(pc);
    finish(pc, c);
    EXPECT_EQ(c[0], 0u) << "a warm cache compiles nothing";
    EXPECT_EQ(c[1], 12u);
    // LLVM is loaded by exactly the processes that compiled.
    EXPECT_EQ(a[5], a[0] > 0 ? 1u : 0u);
    EXPECT_EQ(b[5], b[0] > 0 ? 1u : 0u);
    EXPECT_EQ(c[5], 0u) << "a process whose kernels all come from the disk cache must not load LLVM";
}

// A process that compiled Quick kernels under Auto and exits before their Full builds ran still
// leaves the Full kernels in the cache: the next process loads them.
TEST_F(KernelCache, AutoLeavesFullKernelsForTheNextProcess) {
    auto run = [&](const char* opt, size_t out[5]) {
        const std::string cmd =
            "SMASH_JIT_OPT=" + std::string(opt) + " SMASH_CACHE_DIR='" + dir_ + "' " SMASH_CACHE_CHILD " 40 3";
        FILE* pipe = ::popen(cmd.c_str(), "r");
        ASSERT_NE(pipe, nullptr);
        EXPECT_EQ(std::fscanf(pipe, "%zu %zu %zu %zu %zu", &out[0], &out[1], &out[2], &out[3], &out[4]), 5);
        EXPECT_EQ(::pclose(pipe), 0);
    };
    size_t first[5] = {}, second[5] = {};
    run("auto", first);
    EXPECT_EQ(first[0], 3u) << "three Quick compiles";
    EXPECT_EQ(jit::verify_cache(dir_).size(), 3u) << "the Full kernels were stored as the process ended";
    run("auto", second);
    EXPECT_EQ(second[0], 0u);
    EXPECT_EQ(second[1], 3u);
}

// The process ends (main returns) while background builds are queued behind one that already ran,
// so that the static objects LLVM makes on first use exist: the queued builds finish, and are
// stored, before any static object is destroyed. (Builds that ran into destroyed LLVM state
// crashed BrdfScene's process at exit about once in 40 runs under load; these small programs have
// not shown that crash, so this checks the exit path's outcome rather than reproducing it.)
TEST_F(KernelCache, ExitWithQueuedFullBuildsIsClean) {
    for (int round = 0; round < 3; ++round) {
        fs::remove_all(dir_);
        const std::string cmd = "SMASH_JIT_OPT=auto SMASH_CACHE_DIR='" + dir_ + "' " SMASH_CACHE_CHILD " " +
                                std::to_string(60 + 8 * round) + " 8 1";
        FILE* pipe = ::popen(cmd.c_str(), "r");
        ASSERT_NE(pipe, nullptr);
        size_t out[5] = {};
        EXPECT_EQ(std::fscanf(pipe, "%zu %zu %zu %zu %zu", &out[0], &out[1], &out[2], &out[3], &out[4]), 5);
        const int status = ::pclose(pipe);
        ASSERT_TRUE(WIFEXITED(status)) << "round " << round << ": killed by signal " << WTERMSIG(status);
        EXPECT_EQ(WEXITSTATUS(status), 0);
        EXPECT_EQ(out[4], 0u) << "wrong lanes";
        EXPECT_EQ(jit::verify_cache(dir_).size(), 8u) << "every queued Full kernel is stored as the process ends";
    }
}

// The process cache holds a bounded number of bytes; kernels that leave it and that nobody holds
// have their code freed, and one still held keeps working.
TEST_F(KernelCache, ProcessCacheIsBoundedAndFreesCode) {
    jit::CacheOptions off;
    off.enabled = false;
    jit::set_cache_options(off);
    const auto held = jit::compile(cache_program(100.0f));
    const uint64_t one = held->code_bytes;
    ASSERT_GT(one, 0u);
    jit::set_process_cache_cap(one * 5);
    const size_t live_before = jit::cache_stats().live_code;
    for (int i = 0; i < 40; ++i) jit::compile(cache_program(200.0f + float(i)));
    const jit::CacheStats s = jit::cache_stats();
    EXPECT_LE(s.process_bytes, one * 5 + one);  // kernels of one shape differ by a few bytes
    EXPECT_LE(s.process_kernels, 6u);
    EXPECT_GE(s.process_dropped, 34u);
    EXPECT_LE(s.live_code, live_before + 6) << "dropped kernels nobody holds must free their code";
    expect_correct(*held, 100.0f);
    jit::set_process_cache_cap(64ull << 20);
}

// The smash-cache command on a directory with one good and one damaged entry.
TEST_F(KernelCache, ToolVerifiesAndClears) {
    auto tool = [&](const std::string& args, std::string& out) {
        FILE* pipe = ::popen((std::string(SMASH_CACHE_TOOL) + " --dir '" + dir_ + "' " + args + " 2>&1").c_str(), "r");
        out.clear();
        char buf[512];
        while (pipe && std::fgets(buf, sizeof buf, pipe)) out += buf;
        const int status = pipe ? ::pclose(pipe) : -1;
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    };
    jit::compile(cache_program(1.0f));
    jit::compile(cache_program(2.0f));
    std::string out;
    EXPECT_EQ(tool("verify", out), 0) << out;
    EXPECT_NE(out.find("2 usable, 0 for another build or CPU, 0 damaged"), std::string::npos) << out;
    EXPECT_EQ(tool("stats", out), 0);
    EXPECT_NE(out.find("2 entries"), std::string::npos) << out;
    const std::string victim = entries()[1];
    std::string bytes = read_file(victim, "entry", 1u << 26);
    bytes[bytes.size() / 2] ^= 0x55;
    write_file_atomically(victim, bytes, "entry");
    EXPECT_EQ(tool("verify", out), 1) << out;
    EXPECT_NE(out.find(victim + ": damaged: object checksum mismatch"), std::string::npos) << out;
    EXPECT_EQ(tool("--remove verify", out), 1) << out;
    EXPECT_NE(out.find("(removed)"), std::string::npos) << out;
    EXPECT_EQ(entries().size(), 1u);
    EXPECT_EQ(tool("clear", out), 0);
    EXPECT_TRUE(entries().empty());
    EXPECT_EQ(tool("frobnicate", out), 2);
}

}  // namespace
}  // namespace smash::test
