// peer_llvmpipe: renders docs/peer-scene.md's phong and marble frames with Mesa's llvmpipe at 1 and 2
// threads, prints ms per frame, first-frame time, shaded fragments per second and the difference
// from the double-precision reference, and checks the scene's fragment and pixel counts.
//
// Each llvmpipe configuration runs in a child process (this program re-executed with --child):
// llvmpipe reads LP_NUM_THREADS once per process, and glibc reads GLIBC_TUNABLES at start-up.
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "image.hpp"
#include "llvmpipe.hpp"
#include "peer_cli.hpp"
#include "peer_scene.hpp"
#include "reference.hpp"

extern char** environ;

using namespace smash::peer;

namespace {

constexpr Shading shadings[] = {Shading::phong, Shading::marble};
// glibc's malloc returns llvmpipe's ~30 MB of per-draw memory to the kernel at the end of every
// frame and faults it in again on the next; page faults are slow on these machines (docs/peer-scene.md),
// which doubles llvmpipe's frame time. With this threshold freed memory stays mapped.
constexpr const char* no_trim = "glibc.malloc.trim_threshold=4294967295";

struct Options {
    int frames = 30, warmup = 3, reference_threads = 0;
    std::vector<int> threads{1, 2};
    bool stock = false;  // also run llvmpipe with glibc's default malloc trimming
    std::string dump;    // directory for PFM images, empty: none
    int samples = 1;     // > 1: a multisampled FBO, resolved each frame
    // --child: one llvmpipe configuration, results to `out`.
    bool child = false;
    std::string out;
};

Options parse(int argc, char** argv) {
    Options o;
    CLI::App app("llvmpipe (Mesa, through OSMesa) on the peer scene: frame times and images, each configuration in a "
                 "child process.",
                 "peer_llvmpipe");
    add_frames(app, o.frames, 1, o.warmup, 1);
    add_threads(app, o.threads);
    add_reference_threads(app, o.reference_threads);
    app.add_flag("--stock", o.stock, "also time llvmpipe with glibc's default heap trimming");
    app.add_option("--dump", o.dump, "write reference and llvmpipe images as PFM files into DIR")->type_name("DIR");
    app.add_option("--samples", o.samples, "4: multisampled (MSAA) frames, resolved by glBlitFramebuffer in each frame")
        ->check(CLI::IsMember({1, 4, 8}));
    // One configuration in a child process, its results to --out (what the parent runs).
    app.add_flag("--child", o.child)->group("");
    app.add_option("--out", o.out)->group("");
    parse_or_exit(app, argc, argv);
    return o;
}

// The child's results file: renderer string, then per shading the timing and the image.
void write_results(const std::string& path, const std::string& renderer, int32_t lp_threads,
                   const LlvmpipeTiming* timing, const Image* images) {
    std::ofstream f(path, std::ios::binary);
    f.write(reinterpret_cast<const char*>(&lp_threads), sizeof lp_threads);
    const uint32_t n = uint32_t(renderer.size());
    f.write(reinterpret_cast<const char*>(&n), sizeof n);
    f.write(renderer.data(), n);
    for (int s = 0; s < 2; ++s) {
        f.write(reinterpret_cast<const char*>(&timing[s]), sizeof timing[s]);
        const int32_t wh[2] = {images[s].width, images[s].height};
        f.write(reinterpret_cast<const char*>(wh), sizeof wh);
        f.write(reinterpret_cast<const char*>(images[s].rgba.data()), std::streamsize(images[s].rgba.size() * 4));
    }
    if (!f) throw std::runtime_error("cannot write " + path);
}

void read_results(const std::string& path, std::string& renderer, int32_t& lp_threads, LlvmpipeTiming* timing,
                  Image* images) {
    std::ifstream f(path, std::ios::binary);
    f.read(reinterpret_cast<char*>(&lp_threads), sizeof lp_threads);
    uint32_t n = 0;
    f.read(reinterpret_cast<char*>(&n), sizeof n);
    renderer.resize(n);
    f.read(renderer.data(), n);
    for (int s = 0; s < 2; ++s) {
        f.read(reinterpret_cast<char*>(&timing[s]), sizeof timing[s]);
        int32_t wh[2] = {};
        f.read(reinterpret_cast<char*>(wh), sizeof wh);
        images[s].resize(wh[0], wh[1]);
        f.read(reinterpret_cast<char*>(images[s].rgba.data()), std::streamsize(images[s].rgba.size() * 4));
    }
    if (!f) throw std::runtime_error("cannot read " + path);
}

int run_child(const Options& o) {
    const PeerScene scene = make_peer_scene();
    LlvmpipeRenderer gl(scene, o.samples);
    LlvmpipeTiming timing[2];
    Image images[2];
    for (int s = 0; s < 2; ++s) timing[s] = gl.render(shadings[s], images[s], o.frames, o.warmup);
    write_results(o.out, gl.renderer(), gl.rasteriser_threads(), timing, images);
    return 0;
}

// Runs this program again with --child in an environment set for one llvmpipe configuration.
bool spawn_child(const Options& o, int threads, bool trim, const std::string& out) {
    std::vector<std::string> env;
    for (char** e = environ; *e; ++e) {
        const std::string v = *e;
        if (v.rfind("LP_NUM_THREADS=", 0) && v.rfind("GLIBC_TUNABLES=", 0) && v.rfind("MESA_SHADER_CACHE_DISABLE=", 0))
            env.push_back(v);
    }
    env.push_back("LP_NUM_THREADS=" + std::to_string(threads));
    // Without the disk cache the first frame pays for llvmpipe's LLVM compile on every run.
    env.push_back("MESA_SHADER_CACHE_DISABLE=true");
    if (!trim) env.push_back(std::string("GLIBC_TUNABLES=") + no_trim);
    std::vector<std::string> args = {"peer_llvmpipe", "--child",
                                     "--out",         out,
                                     "--frames",      std::to_string(o.frames),
                                     "--warmup",      std::to_string(o.warmup),
                                     "--samples",     std::to_string(o.samples)};
    std::vector<char*> argv, envp;
    for (std::string& a : args) argv.push_back(a.data());
    for (std::string& e : env) envp.push_back(e.data());
    argv.push_back(nullptr);
    envp.push_back(nullptr);
    pid_t pid = 0;
    if (posix_spawn(&pid, "/proc/self/exe", nullptr, nullptr, argv.data(), envp.data()) != 0) return false;
    int status = 0;
    if (waitpid(pid, &status, 0) != pid) return false;
    return WIFEXITED(status) && WEXITSTATUS(status) == 0;
}

const char* check(int64_t got, int64_t expected) { return got == expected ? "ok" : "DIFFERS"; }

double seconds_since(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

int run(const Options& o) {
    const PeerScene scene = make_peer_scene();
    std::printf("peer scene (docs/peer-scene.md): %dx%d, %d vertices, %d triangles\n", scene.width, scene.height,
                scene.vertex_count(), scene.triangle_count());

    auto t0 = std::chrono::steady_clock::now();
    const ReferenceRenderer reference(scene, o.reference_threads);
    Image reference_images[2];
    for (int s = 0; s < 2; ++s) reference.render(shadings[s], reference_images[s]);
    const ReferenceCounts& rc = reference.counts();
    std::printf("reference (double precision, coverage of vertices snapped to 8 sub-pixel bits, analytic LOD): %.1f s; "
                "covered pixels %lld (PEER_SCENE "
                "%lld: %s), depth-test passes %lld (PEER_SCENE %lld: %s)\n",
                seconds_since(t0), (long long)rc.covered_pixels, (long long)PeerScene::expected_covered_pixels,
                check(rc.covered_pixels, PeerScene::expected_covered_pixels), (long long)rc.depth_passes,
                (long long)PeerScene::expected_depth_passes, check(rc.depth_passes, PeerScene::expected_depth_passes));
    if (!o.dump.empty())
        for (int s = 0; s < 2; ++s)
            write_pfm(reference_images[s], o.dump + "/reference_" + shading_name(shadings[s]) + ".pfm");

    std::printf("llvmpipe runs: GLIBC_TUNABLES=%s (freed heap stays mapped: glibc's trimming would fault ~30 MB back "
                "in every frame, ~2x slower here)%s, MESA_SHADER_CACHE_DISABLE=true, LP_NUM_THREADS=<threads>, "
                "one process per configuration; %d warm-up + %d timed frames, each glClear + glDrawElements + "
                "glFinish\n",
                no_trim, o.stock ? "; 'stock' rows use glibc's default" : "", o.warmup, o.frames);

    char path_template[] = "/tmp/peer_llvmpipe_XXXXXX";
    const int fd = mkstemp(path_template);
    if (fd < 0) throw std::runtime_error("cannot create a temporary file");
    close(fd);
    const std::string path = path_template;

    bool all_ok = true, printed_header = false;
    for (bool trim : o.stock ? std::vector<bool>{false, true} : std::vector<bool>{false})
        for (int threads : o.threads) {
            std::fflush(stdout);  // before the child's messages, if any
            if (!spawn_child(o, threads, trim, path)) {
                std::printf("llvmpipe with %d thread(s): the child process failed\n", threads);
                all_ok = false;
                continue;
            }
            std::string renderer;
            int32_t lp_threads = 0;
            LlvmpipeTiming timing[2];
            Image images[2];
            read_results(path, renderer, lp_threads, timing, images);
            if (lp_threads != threads) {
                std::printf("LP_NUM_THREADS=%d gave %d llvmpipe rasteriser threads\n", threads, lp_threads);
                all_ok = false;
            }
            if (!printed_header) {
                std::printf("llvmpipe: %s\n\n", renderer.c_str());
                std::printf("%-7s %7s %-7s %9s %8s %10s %9s %9s %15s %9s %8s %9s %9s %8s\n", "scene", "threads",
                            "malloc", "ms/frame", "min ms", "first ms", "link ms", "Mfrag/s", "samples passed",
                            "covered", "PSNR dB", "RMSE", "max abs", "cov diff");
                printed_header = true;
            }
            for (int s = 0; s < 2; ++s) {
                const LlvmpipeTiming& t = timing[s];
                const ImageDiff d = compare(images[s], reference_images[s]);
                const int64_t covered = images[s].covered_count();
                std::printf("%-7s %7d %-7s %9.2f %8.2f %10.1f %9.1f %9.1f %8lld %-6s %9lld %8.1f %9.2e %9.2e %8lld\n",
                            shading_name(shadings[s]), threads, trim ? "stock" : "notrim", t.median_ms, t.min_ms,
                            t.first_frame_ms, t.compile_ms, t.samples_passed / t.median_ms * 1e-3,
                            (long long)t.samples_passed,
                            o.samples > 1 ? "(MSAA)" : check(t.samples_passed, PeerScene::expected_depth_passes),
                            (long long)covered, d.psnr_db, d.rmse, d.max_abs,
                            (long long)(d.only_in_test + d.only_in_reference));
                // (Multisampled: samples passed counts samples, and edge pixels' alpha is partial.)
                all_ok = all_ok && (o.samples > 1 || (t.samples_passed == PeerScene::expected_depth_passes &&
                                                      covered == PeerScene::expected_covered_pixels));
                if (!o.dump.empty())
                    write_pfm(images[s], o.dump + "/llvmpipe_" + shading_name(shadings[s]) + "_" +
                                             std::to_string(threads) + "t" +
                                             (o.samples > 1 ? "_" + std::to_string(o.samples) + "x" : "") + ".pfm");
            }
        }
    std::remove(path.c_str());
    std::printf(
        "\nms/frame: median of the timed frames; first ms: the first frame after linking (llvmpipe JIT-compiles "
        "its shaders there); Mfrag/s: samples passed / median frame time; PSNR (peak = the reference's largest "
        "value), RMSE and max abs over the RGB of pixels both cover; cov diff: pixels covered by one image only\n");
    std::printf("for scale (docs/peer-scene.md): llvmpipe 51 / 28-37 ms (phong, 1 / 2 threads) and 109 / 58-68 ms "
                "(marble); vs a double reference with exact LOD, phong 77.7 dB with RMSE 9.2e-5, marble RMSE 2.9e-4\n");
    if (!all_ok)
        std::printf("FAILED: a child process failed, or llvmpipe's thread count or its counts differ from "
                    "docs/peer-scene.md's (533,904 samples passed, 355,936 covered pixels)\n");
    return all_ok ? 0 : 1;
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const Options o = parse(argc, argv);
        return o.child ? run_child(o) : run(o);
    } catch (const std::exception& e) {
        std::fprintf(stderr, "peer_llvmpipe: %s\n", e.what());
        return 1;
    }
}
