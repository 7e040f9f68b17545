// band_limit: what band-limited turbulence (docs/precision.md, "Band-limited noise") costs and
// gains on the peer scene's marble frame (docs/peer-scene.md): frame time with and without it
// (SmShader::set_band_limit), alternated in one run at each thread count, and the RMSE of each
// frame against a supersampled double-precision reference (the peer reference rendered at S x S
// times the resolution and box-filtered), over the frame and over interior pixels (every sample
// covered: the shading alone, no silhouette). Prints a table and writes a CSV in
// time_vs_error.csv's columns plus band_limit, resolution, reference samples and the RMSEs.
#include <sys/stat.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <smash/jit/cache.hpp>

#include "image.hpp"
#include "peer_cli.hpp"
#include "peer_scene.hpp"
#include "reference.hpp"
#include "smash_peer.hpp"

using namespace smash::peer;

namespace {

struct Options {
    int width = 480, height = 270, samples = 16, frames = 10, warmup = 2, rounds = 3;
    std::vector<int> threads{1, 2};
    std::string csv = "out/band_limit.csv";
};

Options parse(int argc, char** argv) {
    Options o;
    CLI::App app("Band-limited turbulence on and off: the peer scene's marble against an S x S supersampled "
                 "double-precision reference of its shading, and the frame times, alternated.",
                 "band_limit");
    app.add_option_function<std::string>(
           "--size",
           [&](const std::string& v) {
               const size_t x = v.find('x');
               char* end = nullptr;
               const long w = x == std::string::npos ? 0 : std::strtol(v.c_str(), &end, 10);
               const long h =
                   x == std::string::npos || end != v.c_str() + x ? 0 : std::strtol(v.c_str() + x + 1, &end, 10);
               if (w < 1 || h < 1 || w > 16384 || h > 16384 || *end)
                   throw CLI::ValidationError("--size", "'" + v + "' is not WxH, each 1 to 16384");
               o.width = int(w), o.height = int(h);
           },
           "the frame (default 480x270; the reference renders S*W x S*H)")
        ->type_name("WxH");
    app.add_option("--samples", o.samples, "reference samples per pixel and axis (default 16: 16x16)")
        ->check(CLI::Range(1, 64).description(""))
        ->type_name("S");
    smash::peer::add_frames(app, o.frames, 1, o.warmup, 0);
    app.add_option("--rounds", o.rounds,
                   "on and off alternate N times per thread count; a time is its best round "
                   "median (default 3)")
        ->check(CLI::Range(1, 1000).description(""))
        ->type_name("N");
    smash::peer::add_threads(app, o.threads);
    app.add_option("--csv", o.csv, "where the CSV goes")->type_name("PATH");
    smash::peer::parse_or_exit(app, argc, argv);
    return o;
}

// The reference at S x S samples a pixel, box-filtered: RGB averaged over the samples (uncovered
// ones black, as the frame's background), alpha the covered fraction.
Image box_filtered(const Image& fine, int s, int width, int height) {
    Image out;
    out.resize(width, height);
    for (int y = 0; y < height; ++y)
        for (int x = 0; x < width; ++x) {
            double sum[4] = {0, 0, 0, 0};
            for (int j = 0; j < s; ++j)
                for (int i = 0; i < s; ++i) {
                    const float* p = fine.pixel(x * s + i, y * s + j);
                    const bool covered = p[3] > 0.5f;
                    for (int c = 0; c < 3; ++c) sum[c] += covered ? p[c] : 0.0;
                    sum[3] += covered;
                }
            float* q = out.pixel(x, y);
            for (int c = 0; c < 4; ++c) q[c] = float(sum[c] / (s * s));
        }
    return out;
}

struct Errors {
    double frame = 0, interior = 0;
    long interior_pixels = 0;
};

// RMSE over RGB: every pixel (smash's uncovered pixels count as black), and pixels whose every
// reference sample is covered.
Errors errors(const Image& test, const Image& ideal) {
    double all = 0, inside = 0;
    long n_inside = 0;
    const size_t n = size_t(test.width) * test.height;
    for (size_t i = 0; i < n; ++i) {
        const bool covered = test.rgba[4 * i + 3] > 0.5f;
        double e = 0;
        for (int c = 0; c < 3; ++c) {
            const double d = (covered ? test.rgba[4 * i + c] : 0.0) - ideal.rgba[4 * i + c];
            e += d * d;
        }
        all += e;
        if (ideal.rgba[4 * i + 3] == 1.0f && covered) inside += e, ++n_inside;
    }
    return {std::sqrt(all / (3.0 * double(n))), n_inside ? std::sqrt(inside / (3.0 * double(n_inside))) : 0.0,
            n_inside};
}

int64_t counter(const std::string& stats, const std::string& name) {
    const size_t at = stats.find(name + " ");
    return at == std::string::npos ? -1 : std::stoll(stats.substr(at + name.size() + 1));
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const Options o = parse(argc, argv);
        smash::jit::set_cache_options({false, "", 0});  // compiles from scratch, not the disk cache
        const PeerScene scene = make_peer_scene(o.width, o.height);
        std::printf("marble frame %dx%d; reference %dx%d samples a pixel, box-filtered\n", o.width, o.height, o.samples,
                    o.samples);
        std::fflush(stdout);
        const auto t0 = std::chrono::steady_clock::now();
        const PeerScene fine_scene = make_peer_scene(o.width * o.samples, o.height * o.samples);
        Image fine;
        ReferenceRenderer(fine_scene, 0).render(Shading::marble, fine);
        const Image ideal = box_filtered(fine, o.samples, o.width, o.height);
        fine = Image();
        Image one_sample;
        ReferenceRenderer(scene, 0).render(Shading::marble, one_sample);
        std::printf("reference: %.1f s\n",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        const Errors ref_err = errors(one_sample, ideal);
        std::printf("the 1-sample double reference against it: RMSE frame %.4e, interior %.4e (%ld interior pixels)\n",
                    ref_err.frame, ref_err.interior, ref_err.interior_pixels);
        std::fflush(stdout);

        SmashRenderer smash(scene);
        struct Point {
            int threads;
            bool band_limit;
            double ms = 1e300;
            Errors e;
            int64_t skipped = 0, shaded = 0;
        };
        std::vector<Point> points;
        for (int threads : o.threads)
            for (bool on : {true, false}) {
                Point p{};
                p.threads = threads, p.band_limit = on;
                points.push_back(p);
            }
        for (int round = 0; round < o.rounds; ++round)
            for (Point& p : points) {
                auto shaders = smash.capture(Shading::marble);
                shaders.second.set_band_limit(p.band_limit);
                Image img;
                const SmashTiming t = smash.render(shaders, p.threads, false, img, o.frames, o.warmup);
                p.ms = std::min(p.ms, t.median_ms);
                p.e = errors(img, ideal);
                p.skipped = counter(t.stats, "octaves_skipped");
                p.shaded = counter(t.stats, "fragments_shaded");
                std::printf(
                    "  round %d  %dt band_limit %-3s %8.2f ms  RMSE frame %.4e interior %.4e  octaves_skipped %lld "
                    "of %lld fragments x 3\n",
                    round + 1, p.threads, p.band_limit ? "on" : "off", t.median_ms, p.e.frame, p.e.interior,
                    (long long)p.skipped, (long long)p.shaded);
                std::fflush(stdout);
            }

        const size_t slash = o.csv.rfind('/');
        if (slash != std::string::npos) mkdir(o.csv.substr(0, slash).c_str(), 0755);
        FILE* csv = std::fopen(o.csv.c_str(), "w");
        if (!csv) throw std::runtime_error("cannot write " + o.csv);
        std::fprintf(csv, "scene,renderer,tier,threads,ms,rmse,band_limit,width,height,reference_samples,rmse_interior,"
                          "octaves_skipped,fragments_shaded\n");
        std::fprintf(csv, "marble,reference-1spp,-,0,0,%.4e,-,%d,%d,%d,%.4e,0,0\n", ref_err.frame, o.width, o.height,
                     o.samples * o.samples, ref_err.interior);
        std::printf("\n%7s %10s %9s %12s %14s %16s\n", "threads", "band_limit", "ms", "rmse frame", "rmse interior",
                    "octaves skipped");
        for (const Point& p : points) {
            std::fprintf(csv, "marble,smash,accurate,%d,%.3f,%.4e,%s,%d,%d,%d,%.4e,%lld,%lld\n", p.threads, p.ms,
                         p.e.frame, p.band_limit ? "on" : "off", o.width, o.height, o.samples * o.samples, p.e.interior,
                         (long long)p.skipped, (long long)p.shaded);
            std::printf("%7d %10s %9.2f %12.4e %14.4e %16lld\n", p.threads, p.band_limit ? "on" : "off", p.ms,
                        p.e.frame, p.e.interior, (long long)p.skipped);
        }
        std::fclose(csv);
        std::printf("ms: median of %d frames, best of %d alternated rounds; RMSE over RGB against the %dx%d-sample "
                    "double reference (interior: every sample covered)\nwrote %s\n",
                    o.frames, o.rounds, o.samples, o.samples, o.csv.c_str());
        return 0;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "band_limit: %s\n", e.what());
        return 1;
    }
}
