// startup: process start to first pixel of PEER_SCENE's phong and marble frames, smash (empty
// kernel cache in the Auto, Full and Quick tiers, warm cache, shader files) against llvmpipe (cold,
// warm disk cache), each run a fresh child process; plus compile ms per shader and tier. Prints
// figures only: a benchmark never fails on time. See README.md.
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <smash/smash.hpp>

#include "options.hpp"
#include "run_child.hpp"
#include "summary.hpp"

using namespace smash;
using namespace smash::startup;
namespace fs = std::filesystem;

namespace {

// Everything a child could inherit that changes what it measures; each configuration sets its own.
const char* const controlled_env[] = {"SMASH_CACHE",
                                      "SMASH_CACHE_DIR",
                                      "SMASH_JIT_OPT",
                                      "SMASH_CACHE_MAX_MB",
                                      "MESA_SHADER_CACHE_DISABLE",
                                      "MESA_SHADER_CACHE_DIR",
                                      "MESA_GLSL_CACHE_DISABLE",
                                      "MESA_GLSL_CACHE_DIR",
                                      "LP_NUM_THREADS",
                                      "GLIBC_TUNABLES"};

std::string machine() {
    std::string model = "?";
    if (std::unique_ptr<FILE, int (*)(FILE*)> p(popen("lscpu 2>/dev/null", "r"), &pclose); p) {
        char line[512];
        while (std::fgets(line, sizeof line, p.get()))
            if (std::string l = line; l.rfind("Model name:", 0) == 0) {
                model = l.substr(l.find_first_not_of(" \t", 11));
                model.erase(model.find_last_not_of("\n ") + 1);
            }
    }
    return model + ", " + std::to_string(sysconf(_SC_NPROCESSORS_ONLN)) + " CPUs, SIMD width " +
           std::to_string(jit::host_width()) + " lanes (jit::host_width), " + jit::host_cpu();
}

std::string date() {
    char buf[64];
    const std::time_t t = std::time(nullptr);
    std::strftime(buf, sizeof buf, "%Y-%m-%d %H:%M:%S UTC", std::gmtime(&t));
    return buf;
}

// What the first write to fresh memory costs here (page faults; on some VMs several ms per MB), in
// 4 KiB pages and in transparent huge pages: it explains much of every first frame.
std::string first_touch() {
    std::string out;
    const size_t n = 64u << 20;
    for (bool huge : {false, true}) {
        void* p = mmap(nullptr, n, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
        if (p == MAP_FAILED) return "?";
        madvise(p, n, huge ? MADV_HUGEPAGE : MADV_NOHUGEPAGE);
        const int64_t t0 = now_ns();
        std::memset(p, 1, n);
        const double ms = ms_between(t0, now_ns());
        munmap(p, n);
        char buf[96];
        std::snprintf(buf, sizeof buf, "%s%.2f ms per MiB (%s)", huge ? ", " : "", ms / 64,
                      huge ? "THP madvised" : "4 KiB pages");
        out += buf;
    }
    return out;
}

size_t files_in(const fs::path& dir) {
    size_t n = 0;
    for (const auto& e : fs::recursive_directory_iterator(dir)) n += e.is_regular_file();
    return n;
}

}  // namespace

int main(int argc, char** argv) {
    const Options o = parse_options(argc, argv);
    for (const char* k : controlled_env) unsetenv(k);
    const std::string bin = peer::self_dir();
    char root_template[] = "/tmp/smash-startup-XXXXXX";
    if (!mkdtemp(root_template)) {
        std::perror("startup: mkdtemp");
        return 1;
    }
    const fs::path root = root_template, smash_warm_dir = root / "smash-warm", mesa_warm_dir = root / "mesa-warm",
                   files_dir = root / "shader-files";
    for (const fs::path& d : {smash_warm_dir, mesa_warm_dir, files_dir}) fs::create_directories(d);
    const std::string lp_threads = std::to_string(o.threads);
    // llvmpipe's children get bench/peer's configuration: glibc keeps freed memory (bench/peer/README.md).
    const Env lp_env{{"LP_NUM_THREADS", lp_threads}, {"GLIBC_TUNABLES", "glibc.malloc.trim_threshold=4294967295"}};
    auto with = [](Env e, Env more) { return e.insert(e.end(), more.begin(), more.end()), e; };
    std::vector<Config> configs = {
        {"smash, empty cache, Auto (default)", "startup_child_smash", {}, {}, true, true},
        {"smash, empty cache, Full (old)", "startup_child_smash", {{"SMASH_JIT_OPT", "full"}}, {}, true, true},
        // Quick without Auto's background compile: what that thread costs the first frame.
        {"smash, empty cache, Quick only", "startup_child_smash", {{"SMASH_JIT_OPT", "quick"}}, {}, true, true},
        // The interpreter alone: Auto's first tier without the background compile.
        {"smash, empty cache, Interpret only", "startup_child_smash", {{"SMASH_JIT_OPT", "interpret"}}, {}, true, true},
        {"smash, warm cache", "startup_child_smash", {{"SMASH_CACHE_DIR", smash_warm_dir}}, {}, false, true},
        // Shaders read from files (SmShader::load) instead of captured, the cache as above: the
        // warm one is the directory the captured shaders filled.
        {"smash, shader files, empty cache", "startup_child_smash", {}, {"--shader-files", files_dir}, true, true},
        {"smash, shader files, warm cache",
         "startup_child_smash",
         {{"SMASH_CACHE_DIR", smash_warm_dir}},
         {"--shader-files", files_dir},
         false,
         true},
        {"llvmpipe, cold (cache disabled)",
         "startup_child_llvmpipe",
         with(lp_env, {{"MESA_SHADER_CACHE_DISABLE", "true"}}),
         {},
         false,
         false},
        {"llvmpipe, warm disk cache",
         "startup_child_llvmpipe",
         with(lp_env, {{"MESA_SHADER_CACHE_DIR", mesa_warm_dir}}),
         {},
         false,
         false},
    };
    SMASH_ASSERT(configs.size() == config_count, "configs out of step with ConfigId");
    auto frame_args = [&](const Config& c, peer::Shading s) {
        std::vector<std::string> a{
            bin + "/" + c.child, peer::shading_name(s),    "--width",   std::to_string(o.width),
            "--height",          std::to_string(o.height), "--threads", std::to_string(o.threads)};
        a.insert(a.end(), c.args.begin(), c.args.end());
        return a;
    };
    auto must = [&](ChildResult r) {
        if (!r.ok) {
            std::fprintf(stderr, "startup: %s\n", r.why.c_str());
            fs::remove_all(root);
            std::exit(1);
        }
        return r;
    };

    std::printf("startup: process start to first pixel of the PEER_SCENE frames\n");
    std::printf("date     %s\nmachine  %s\n", date().c_str(), machine().c_str());
    std::printf("memory   first touch %s\n", first_touch().c_str());
    std::printf("frame    %dx%d, %d thread%s (smash's threads, llvmpipe's LP_NUM_THREADS); %d round%s, each runs "
                "every configuration once, in turn\n",
                o.width, o.height, o.threads, o.threads > 1 ? "s" : "", o.rounds, o.rounds > 1 ? "s" : "");
    // The warm caches: one run fills each (smash's waits for Auto's Full kernels to be stored);
    // one more writes the shader files.
    for (peer::Shading s : o.scenes) {
        std::vector<std::string> a = frame_args(configs[warm], s);
        a.push_back("--wait-background");
        must(run_child(a, configs[warm].env));
        must(run_child(frame_args(configs[lp_warm], s), configs[lp_warm].env));
        a = frame_args(configs[empty_auto], s);
        a.insert(a.end(), {"--save-shaders", files_dir});
        must(run_child(a, {{"SMASH_CACHE", "off"}}));
    }
    std::printf(
        "warm     %zu smash cache entries, %zu Mesa shader cache files, %zu shader files, one run per scene\n\n",
        files_in(smash_warm_dir), files_in(mesa_warm_dir), files_in(files_dir));

    // A round: every job once, the start rotated each round so that no job always follows another.
    Results results;
    std::vector<std::function<void()>> jobs;
    int fresh = 0;
    for (peer::Shading s : o.scenes)
        for (const Config& c : configs)
            jobs.push_back([&, s] {
                Env env = c.env;
                const fs::path dir = root / ("empty-" + std::to_string(fresh++));
                if (c.fresh_cache) {
                    fs::create_directories(dir);
                    env.push_back({"SMASH_CACHE_DIR", dir});
                }
                const ChildResult& r = results.frames[{s, c.name}].emplace_back(must(run_child(frame_args(c, s), env)));
                // The frame must be the scene's, or its time means nothing (bench/peer/README.md's count).
                if (o.width == 1920 && o.height == 1080 && r.get("covered") != peer::PeerScene::expected_covered_pixels)
                    std::fprintf(stderr, "startup: %s, %s covered %.0f pixels, not %lld\n", c.name.c_str(),
                                 peer::shading_name(s), r.get("covered"),
                                 (long long)peer::PeerScene::expected_covered_pixels);
                fs::remove_all(dir);
            });
    jobs.push_back([&] { results.spawn.push_back(must(run_child({bin + "/startup_null"}, {}))); });
    jobs.push_back([&] { results.spawn_llvm.push_back(must(run_child({bin + "/startup_null_llvm"}, {}))); });
    jobs.push_back([&] {
        results.compiles.push_back(
            must(run_child({bin + "/startup_child_smash", "--compile"}, {{"SMASH_CACHE", "off"}})));
    });
    for (int r = 0; r < o.rounds; ++r)
        for (size_t j = 0; j < jobs.size(); ++j) jobs[(j + size_t(r)) % jobs.size()]();
    fs::remove_all(root);

    print_summary(o, configs, results);
    return 0;
}
