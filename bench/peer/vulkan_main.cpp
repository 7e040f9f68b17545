// peer_vulkan: renders docs/peer-scene.md's phong and marble frames through Vulkan with a CPU
// driver (--driver swiftshader: Chromium's SwiftShader; --driver lavapipe: Mesa's lavapipe) at 1
// and 2 threads, prints ms per frame, first-frame time, shaded fragments per second and the
// difference from the double-precision reference, in peer_llvmpipe's columns.
//
// Each configuration runs in a child process (this program re-executed with --child): the loader
// reads VK_ICD_FILENAMES, lavapipe LP_NUM_THREADS and glibc GLIBC_TUNABLES once per process, and
// SwiftShader reads its thread count from SwiftShader.ini in the current directory, so the child
// runs in a fresh directory holding one. Exit status 77: the driver is not there (no ICD, no
// device), the peer is skipped; 1: another failure or a count that differs.
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "child_process.hpp"
#include "image.hpp"
#include "peer_cli.hpp"
#include "peer_scene.hpp"
#include "reference.hpp"
#include "vulkan.hpp"

using namespace smash::peer;

namespace {

constexpr Shading shadings[] = {Shading::phong, Shading::marble};
// As for llvmpipe (main.cpp): freed heap stays mapped instead of being faulted back in every frame.
constexpr const char* no_trim = "glibc.malloc.trim_threshold=4294967295";

struct Driver {
    const char* name;
    const char* icd;      // the ICD json the loader is pointed at
    const char* package;  // Debian's
    const char* threads;  // how its worker threads are named (/proc/self/task/*/comm prefix)
};
// SwiftShader (Chromium 156's build, "SwiftShader Device (Subzero)") names its marl workers
// "Thread<NN>", one per ThreadCount (2 without SwiftShader.ini on these 2-vCPU machines); lavapipe's
// rasteriser threads are llvmpipe's, "llvmpipe-N".
constexpr Driver drivers[] = {
    {"swiftshader", "/usr/lib/chromium/vk_swiftshader_icd.json", "chromium-common", "Thread<"},
    {"lavapipe", "/usr/share/vulkan/icd.d/lvp_icd.x86_64.json", "mesa-vulkan-drivers", "llvmpipe"}};

struct Options {
    const Driver* driver = nullptr;
    std::string icd, spirv;  // empty: the driver's default, self_dir()/spirv
    int frames = 30, warmup = 3, reference_threads = 0;
    std::vector<int> threads{1, 2};
    bool stock = false;
    std::string dump;
    bool child = false;
    std::string out;
};

Options parse(int argc, char** argv) {
    Options o;
    CLI::App app("The peer scene through Vulkan on SwiftShader or lavapipe (headless, RGBA32F + D32): frame times and "
                 "images, each configuration in a child process.",
                 "peer_vulkan");
    std::string driver;
    std::vector<std::string> names;
    for (const Driver& k : drivers) names.push_back(k.name);
    app.add_option("--driver", driver, "the Vulkan driver")->required()->check(CLI::IsMember(names));
    app.add_option("--icd", o.icd,
                   "the ICD json (default: SwiftShader's from chromium-common, lavapipe's from "
                   "mesa-vulkan-drivers)")
        ->type_name("JSON");
    app.add_option("--spirv", o.spirv,
                   "where peer.vert.spv, phong.frag.spv, marble.frag.spv are (default: spirv/ "
                   "beside this program)")
        ->type_name("DIR");
    add_frames(app, o.frames, 1, o.warmup, 1);
    add_threads(app, o.threads);
    add_reference_threads(app, o.reference_threads);
    app.add_flag("--stock", o.stock, "also time with glibc's default heap trimming");
    app.add_option("--dump", o.dump, "write the images as PFM files into DIR (<driver>_<scene>_<N>t.pfm)")
        ->type_name("DIR");
    app.add_flag("--child", o.child)->group("");
    app.add_option("--out", o.out)->group("");
    parse_or_exit(app, argc, argv);
    for (const Driver& k : drivers)
        if (driver == k.name) o.driver = &k;
    if (o.icd.empty()) o.icd = o.driver->icd;
    if (o.spirv.empty()) o.spirv = self_dir() + "/spirv";
    return o;
}

// Threads of this process whose name starts with `prefix` (Linux).
int threads_named(const std::string& prefix) {
    int n = 0;
    for (const auto& task : std::filesystem::directory_iterator("/proc/self/task")) {
        std::ifstream comm(task.path() / "comm");
        std::string name;
        if (std::getline(comm, name) && name.rfind(prefix, 0) == 0) ++n;
    }
    return n;
}

// The child's results file: renderer string, sub-pixel bits, worker threads, then per shading the
// timing and the image.
struct Results {
    std::string renderer;
    int32_t subpixel_bits = 0, threads = 0;
    VulkanTiming timing[2];
    Image images[2];
};

void write_results(const std::string& path, const Results& r) {
    std::ofstream f(path, std::ios::binary);
    const int32_t head[3] = {r.subpixel_bits, r.threads, int32_t(r.renderer.size())};
    f.write(reinterpret_cast<const char*>(head), sizeof head);
    f.write(r.renderer.data(), std::streamsize(r.renderer.size()));
    for (int s = 0; s < 2; ++s) {
        f.write(reinterpret_cast<const char*>(&r.timing[s]), sizeof r.timing[s]);
        const int32_t wh[2] = {r.images[s].width, r.images[s].height};
        f.write(reinterpret_cast<const char*>(wh), sizeof wh);
        f.write(reinterpret_cast<const char*>(r.images[s].rgba.data()), std::streamsize(r.images[s].rgba.size() * 4));
    }
    if (!f) throw std::runtime_error("cannot write " + path);
}

Results read_results(const std::string& path) {
    Results r;
    std::ifstream f(path, std::ios::binary);
    int32_t head[3] = {};
    f.read(reinterpret_cast<char*>(head), sizeof head);
    r.subpixel_bits = head[0], r.threads = head[1];
    r.renderer.resize(size_t(std::max(head[2], 0)));
    f.read(r.renderer.data(), std::streamsize(r.renderer.size()));
    for (int s = 0; s < 2; ++s) {
        f.read(reinterpret_cast<char*>(&r.timing[s]), sizeof r.timing[s]);
        int32_t wh[2] = {};
        f.read(reinterpret_cast<char*>(wh), sizeof wh);
        r.images[s].resize(wh[0], wh[1]);
        f.read(reinterpret_cast<char*>(r.images[s].rgba.data()), std::streamsize(r.images[s].rgba.size() * 4));
    }
    if (!f) throw std::runtime_error("cannot read " + path);
    return r;
}

int run_child(const Options& o) {
    try {
        const PeerScene scene = make_peer_scene();
        VulkanRenderer vk(scene, o.spirv);
        Results r;
        for (int s = 0; s < 2; ++s) r.timing[s] = vk.render(shadings[s], r.images[s], o.frames, o.warmup);
        r.renderer = vk.renderer();
        r.subpixel_bits = vk.subpixel_bits();
        r.threads = threads_named(o.driver->threads);
        write_results(o.out, r);
        return 0;
    } catch (const VulkanUnavailable& e) {
        std::fprintf(stderr, "peer_vulkan: %s (ICD %s): %s; skipped\n", o.driver->name, o.icd.c_str(), e.what());
        return peer_skipped;
    }
}

// Runs this program again with --child, in `folder`, in an environment set for one configuration.
// Returns the child's exit status (-1 when it could not run or did not exit).
int spawn_child(const Options& o, int threads, bool trim, const std::string& folder, const std::string& out) {
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e) {
        const std::string v = *e;
        bool ours = false;
        for (const char* k : {"LP_NUM_THREADS=", "GLIBC_TUNABLES=", "MESA_SHADER_CACHE_DISABLE=", "VK_ICD_FILENAMES=",
                              "VK_DRIVER_FILES=", "VK_INSTANCE_LAYERS="})
            ours = ours || v.rfind(k, 0) == 0;
        if (!ours) env.push_back(v);
    }
    // Loaders from 1.3.207 read VK_DRIVER_FILES, older ones VK_ICD_FILENAMES. A relative library_path
    // (SwiftShader's is "./libvk_swiftshader.so") is taken relative to the json's folder.
    const std::string icd = std::filesystem::absolute(o.icd).string();
    env.push_back("VK_ICD_FILENAMES=" + icd);
    env.push_back("VK_DRIVER_FILES=" + icd);
    env.push_back("LP_NUM_THREADS=" + std::to_string(threads));
    env.push_back("MESA_SHADER_CACHE_DISABLE=true");  // lavapipe's first frame pays its compile
    if (!trim) env.push_back(std::string("GLIBC_TUNABLES=") + no_trim);
    std::ofstream(folder + "/SwiftShader.ini") << "[Processor]\nThreadCount=" << threads << "\n";
    std::vector<std::string> args = {"peer_vulkan", "--child",
                                     "--driver",    o.driver->name,
                                     "--icd",       icd,
                                     "--spirv",     std::filesystem::absolute(o.spirv).string(),
                                     "--out",       out,
                                     "--frames",    std::to_string(o.frames),
                                     "--warmup",    std::to_string(o.warmup)};
    std::vector<char*> argv, envp;
    for (std::string& a : args) argv.push_back(a.data());
    for (std::string& e : env) envp.push_back(e.data());
    argv.push_back(nullptr);
    envp.push_back(nullptr);
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_addchdir_np(&fa, folder.c_str());
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, "/proc/self/exe", &fa, nullptr, argv.data(), envp.data());
    posix_spawn_file_actions_destroy(&fa);
    if (rc != 0) return -1;
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) return -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

const char* check(int64_t got, int64_t expected) { return got == expected ? "ok" : "DIFFERS"; }

int run(const Options& o) {
    const std::string name = o.driver->name;
    if (access(o.icd.c_str(), R_OK) != 0) {
        std::printf("peer_vulkan: %s: no ICD json at %s (Debian: %s); skipped\n", name.c_str(), o.icd.c_str(),
                    o.driver->package);
        return peer_skipped;
    }
    const PeerScene scene = make_peer_scene();
    std::printf("peer scene (docs/peer-scene.md): %dx%d, %d vertices, %d triangles\n", scene.width, scene.height,
                scene.vertex_count(), scene.triangle_count());
    const ReferenceRenderer reference(scene, o.reference_threads);
    Image reference_images[2];
    for (int s = 0; s < 2; ++s) reference.render(shadings[s], reference_images[s]);
    std::printf("%s runs: ICD %s, GLIBC_TUNABLES=%s%s, threads: %s; one process per configuration; %d warm-up + "
                "%d timed frames, each vkQueueSubmit (render pass clear + vkCmdDrawIndexed) + vkWaitForFences\n",
                name.c_str(), o.icd.c_str(), no_trim, o.stock ? " ('stock' rows: glibc's default)" : "",
                name == "lavapipe" ? "LP_NUM_THREADS=<threads>, MESA_SHADER_CACHE_DISABLE=true"
                                   : "SwiftShader.ini [Processor] ThreadCount=<threads> in the child's folder",
                o.warmup, o.frames);

    char folder_template[] = "/tmp/peer_vulkan_XXXXXX";
    if (!mkdtemp(folder_template)) throw std::runtime_error("cannot create a temporary folder");
    const std::string folder = folder_template, path = folder + "/results";
    bool all_ok = true, printed_header = false;
    int code = 0;
    for (bool trim : o.stock ? std::vector<bool>{false, true} : std::vector<bool>{false}) {
        for (int threads : o.threads) {
            std::fflush(stdout);
            const int rc = spawn_child(o, threads, trim, folder, path);
            if (rc == peer_skipped) {
                code = peer_skipped;
                break;
            }
            if (rc != 0) {
                std::printf("%s with %d thread(s): the child process failed (exit status %d)\n", name.c_str(), threads,
                            rc);
                all_ok = false;
                continue;
            }
            const Results r = read_results(path);
            if (r.threads != threads) {
                std::printf("%s: %d thread(s) asked, %d '%s' worker threads seen\n", name.c_str(), threads, r.threads,
                            o.driver->threads);
                all_ok = false;
            }
            if (!printed_header) {
                std::printf("%s: %s\n\n", name.c_str(), r.renderer.c_str());
                std::printf("%-7s %7s %-7s %9s %8s %10s %9s %9s %15s %9s %8s %9s %9s %8s\n", "scene", "threads",
                            "malloc", "ms/frame", "min ms", "first ms", "pipe ms", "Mfrag/s", "samples passed",
                            "covered", "PSNR dB", "RMSE", "max abs", "cov diff");
                printed_header = true;
            }
            // The scene's counts hold for the 8 sub-pixel bits of docs/precision.md's rule; a driver
            // with fewer snaps the vertices elsewhere and covers other silhouette pixels.
            const bool exact = r.subpixel_bits >= 8;
            for (int s = 0; s < 2; ++s) {
                const VulkanTiming& t = r.timing[s];
                const ImageDiff d = compare(r.images[s], reference_images[s]);
                const int64_t covered = r.images[s].covered_count();
                const bool counted = t.samples_passed >= 0;
                std::printf("%-7s %7d %-7s %9.2f %8.2f %10.1f %9.1f %9.1f %8lld %-6s %9lld %8.1f %9.2e %9.2e %8lld\n",
                            shading_name(shadings[s]), threads, trim ? "stock" : "notrim", t.median_ms, t.min_ms,
                            t.first_frame_ms, t.compile_ms, counted ? t.samples_passed / t.median_ms * 1e-3 : 0.0,
                            (long long)t.samples_passed,
                            counted ? (exact ? check(t.samples_passed, PeerScene::expected_depth_passes) : "") : "none",
                            (long long)covered, d.psnr_db, d.rmse, d.max_abs,
                            (long long)(d.only_in_test + d.only_in_reference));
                if (exact)
                    all_ok = all_ok && covered == PeerScene::expected_covered_pixels &&
                             (!counted || t.samples_passed == PeerScene::expected_depth_passes);
                if (!o.dump.empty())
                    write_pfm(r.images[s], o.dump + "/" + name + "_" + shading_name(shadings[s]) + "_" +
                                               std::to_string(threads) + "t.pfm");
            }
        }
        if (code == peer_skipped) break;
    }
    std::filesystem::remove_all(folder);
    if (code == peer_skipped) return code;
    std::printf(
        "\nms/frame: median of the timed frames; first ms: the first frame with the pipeline; pipe ms: SPIR-V read + "
        "vkCreateShaderModule + vkCreateGraphicsPipelines; Mfrag/s: samples passed (a precise occlusion query; "
        "-1: the device has none) / median; PSNR (peak = the reference's largest value), RMSE and max abs over the "
        "RGB of pixels both cover; cov diff: pixels covered by one image only. The scene's counts (533,904 samples "
        "passed, 355,936 covered pixels) are checked where the device has >= 8 sub-pixel bits\n");
    if (!all_ok) std::printf("FAILED: a child process failed, or the thread count or a count differs\n");
    return all_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    const Options o = parse(argc, argv);
    try {
        return o.child ? run_child(o) : run(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "peer_vulkan: %s: %s\n", o.driver->name, e.what());
        return 1;
    }
}
