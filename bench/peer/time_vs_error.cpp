// time_vs_error: for PEER_SCENE.md's phong and marble frames, frame time against error vs the
// double-precision reference, for smash's accurate and fast tiers (at the given thread counts)
// and, when peer_llvmpipe was built beside it, llvmpipe (run as a child process: it brings its
// own LLVM). Writes DIR/time_vs_error.csv and one Pareto chart per scene, DIR/<scene>.png
// (x: median frame ms, y: RMSE on a log scale), and prints the table.
#include <png.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <smash/jit/cache.hpp>

#include "cli.hpp"
#include "child_process.hpp"
#include "image.hpp"
#include "peer_scene.hpp"
#include "reference.hpp"
#include "smash_peer.hpp"

using namespace smash::peer;

namespace {

constexpr Shading shadings[] = {Shading::phong, Shading::marble};

struct Options {
    int frames = 10, warmup = 2, reference_threads = 0, rounds = 1;
    std::vector<int> threads{1, 2};
    std::string out = "out/time_vs_error";
    bool llvmpipe = true;
};

[[noreturn]] void usage() {
    std::fprintf(stderr,
                 "usage: time_vs_error [--out DIR] [--frames N] [--warmup N] [--threads 1,2]\n"
                 "                     [--reference-threads N] [--no-llvmpipe] [--rounds N]\n"
                 "  --out     output directory for time_vs_error.csv, phong.png, marble.png\n"
                 "            (default out/time_vs_error)\n"
                 "  --frames  timed frames per point, the median is reported (at least 10; default 10)\n"
                 "  --rounds  smash and llvmpipe alternate N times; a point's time is its best round median\n");
    std::exit(2);
}

Options parse(int argc, char** argv) {
    Options o;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        auto value = [&]() -> std::string {
            if (i + 1 >= argc) usage();
            return argv[++i];
        };
        if (a == "--frames")
            o.frames = std::max(10, std::stoi(value()));
        else if (a == "--warmup")
            o.warmup = std::max(0, std::stoi(value()));
        else if (a == "--rounds")
            o.rounds = std::max(1, std::stoi(value()));
        else if (a == "--reference-threads")
            o.reference_threads = std::stoi(value());
        else if (a == "--out")
            o.out = value();
        else if (a == "--no-llvmpipe")
            o.llvmpipe = false;
        else if (a == "--threads") {
            o.threads = parse_int_list(value());
            for (int& t : o.threads) t = std::max(1, t);
            if (o.threads.empty()) usage();
        } else
            usage();
    }
    return o;
}

// mkdir -p.
void make_dirs(const std::string& path) {
    for (size_t p = 1; p <= path.size(); ++p)
        if (p == path.size() || path[p] == '/') {
            const std::string prefix = path.substr(0, p);
            if (mkdir(prefix.c_str(), 0755) != 0 && errno != EEXIST)
                throw std::runtime_error("cannot create directory " + prefix);
        }
}

struct Point {
    std::string scene, renderer, tier;  // tier: accurate / fast for smash, "-" for llvmpipe
    int threads = 1;
    double ms = 0;
    ImageDiff d;
};

// ---------------------------------------------------------------------------------------------
// A tiny RGBA8 canvas with a 5x7 bitmap font (digits, upper-case letters, a little punctuation).

struct Rgb {
    uint8_t r, g, b;
};

// Each glyph: 7 rows, top first, of 5 pixels (bit 4 = leftmost).
const std::map<char, std::array<uint8_t, 7>>& font() {
    static const std::map<char, std::array<uint8_t, 7>> f = {
        {'0', {0x0e, 0x11, 0x13, 0x15, 0x19, 0x11, 0x0e}}, {'1', {0x04, 0x0c, 0x04, 0x04, 0x04, 0x04, 0x0e}}, {'2', {0x0e, 0x11, 0x01, 0x02, 0x04, 0x08, 0x1f}},
        {'3', {0x1f, 0x02, 0x04, 0x02, 0x01, 0x11, 0x0e}}, {'4', {0x02, 0x06, 0x0a, 0x12, 0x1f, 0x02, 0x02}}, {'5', {0x1f, 0x10, 0x1e, 0x01, 0x01, 0x11, 0x0e}},
        {'6', {0x06, 0x08, 0x10, 0x1e, 0x11, 0x11, 0x0e}}, {'7', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x08, 0x08}}, {'8', {0x0e, 0x11, 0x11, 0x0e, 0x11, 0x11, 0x0e}},
        {'9', {0x0e, 0x11, 0x11, 0x0f, 0x01, 0x02, 0x0c}}, {'A', {0x0e, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}}, {'B', {0x1e, 0x11, 0x11, 0x1e, 0x11, 0x11, 0x1e}},
        {'C', {0x0e, 0x11, 0x10, 0x10, 0x10, 0x11, 0x0e}}, {'D', {0x1c, 0x12, 0x11, 0x11, 0x11, 0x12, 0x1c}}, {'E', {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x1f}},
        {'F', {0x1f, 0x10, 0x10, 0x1e, 0x10, 0x10, 0x10}}, {'G', {0x0e, 0x11, 0x10, 0x17, 0x11, 0x11, 0x0f}}, {'H', {0x11, 0x11, 0x11, 0x1f, 0x11, 0x11, 0x11}},
        {'I', {0x0e, 0x04, 0x04, 0x04, 0x04, 0x04, 0x0e}}, {'J', {0x07, 0x02, 0x02, 0x02, 0x02, 0x12, 0x0c}}, {'K', {0x11, 0x12, 0x14, 0x18, 0x14, 0x12, 0x11}},
        {'L', {0x10, 0x10, 0x10, 0x10, 0x10, 0x10, 0x1f}}, {'M', {0x11, 0x1b, 0x15, 0x15, 0x11, 0x11, 0x11}}, {'N', {0x11, 0x11, 0x19, 0x15, 0x13, 0x11, 0x11}},
        {'O', {0x0e, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}}, {'P', {0x1e, 0x11, 0x11, 0x1e, 0x10, 0x10, 0x10}}, {'Q', {0x0e, 0x11, 0x11, 0x11, 0x15, 0x12, 0x0d}},
        {'R', {0x1e, 0x11, 0x11, 0x1e, 0x14, 0x12, 0x11}}, {'S', {0x0f, 0x10, 0x10, 0x0e, 0x01, 0x01, 0x1e}}, {'T', {0x1f, 0x04, 0x04, 0x04, 0x04, 0x04, 0x04}},
        {'U', {0x11, 0x11, 0x11, 0x11, 0x11, 0x11, 0x0e}}, {'V', {0x11, 0x11, 0x11, 0x11, 0x11, 0x0a, 0x04}}, {'W', {0x11, 0x11, 0x11, 0x15, 0x15, 0x15, 0x0a}},
        {'X', {0x11, 0x11, 0x0a, 0x04, 0x0a, 0x11, 0x11}}, {'Y', {0x11, 0x11, 0x0a, 0x04, 0x04, 0x04, 0x04}}, {'Z', {0x1f, 0x01, 0x02, 0x04, 0x08, 0x10, 0x1f}},
        {'.', {0x00, 0x00, 0x00, 0x00, 0x00, 0x0c, 0x0c}}, {'-', {0x00, 0x00, 0x00, 0x1f, 0x00, 0x00, 0x00}}, {'+', {0x00, 0x04, 0x04, 0x1f, 0x04, 0x04, 0x00}},
        {'/', {0x01, 0x01, 0x02, 0x04, 0x08, 0x10, 0x10}}, {'(', {0x02, 0x04, 0x08, 0x08, 0x08, 0x04, 0x02}}, {')', {0x08, 0x04, 0x02, 0x02, 0x02, 0x04, 0x08}},
        {':', {0x00, 0x0c, 0x0c, 0x00, 0x0c, 0x0c, 0x00}}, {'=', {0x00, 0x00, 0x1f, 0x00, 0x1f, 0x00, 0x00}}, {',', {0x00, 0x00, 0x00, 0x00, 0x0c, 0x04, 0x08}},
        {'_', {0x00, 0x00, 0x00, 0x00, 0x00, 0x00, 0x1f}},

    };
    return f;
}

struct Canvas {
    int w, h;
    std::vector<uint8_t> px;
    Canvas(int w_, int h_) : w(w_), h(h_), px(size_t(w_) * h_ * 4, 255) {}

    void set(int x, int y, Rgb c) {
        if (x < 0 || y < 0 || x >= w || y >= h) return;
        uint8_t* p = &px[(size_t(y) * w + x) * 4];
        p[0] = c.r, p[1] = c.g, p[2] = c.b, p[3] = 255;
    }
    void rect(int x0, int y0, int x1, int y1, Rgb c) {  // inclusive, filled
        for (int y = std::min(y0, y1); y <= std::max(y0, y1); ++y)
            for (int x = std::min(x0, x1); x <= std::max(x0, x1); ++x) set(x, y, c);
    }
    void line(int x0, int y0, int x1, int y1, Rgb c, int thick = 1, int dash = 0) {
        const int n = std::max(std::abs(x1 - x0), std::abs(y1 - y0));
        for (int i = 0; i <= n; ++i) {
            if (dash > 0 && (i / dash) % 2 == 1) continue;
            const double t = n == 0 ? 0 : double(i) / n;
            const int x = int(std::lround(x0 + t * (x1 - x0))), y = int(std::lround(y0 + t * (y1 - y0)));
            rect(x - thick / 2, y - thick / 2, x - thick / 2 + thick - 1, y - thick / 2 + thick - 1, c);
        }
    }
    // Marker of radius r: shape 0 filled circle, 1 filled square, 2 filled diamond, 3 triangle;
    // with a dark outline.
    void marker(int cx, int cy, int r, int shape, Rgb c) {
        const Rgb dark{30, 30, 30};
        for (int dy = -r - 1; dy <= r + 1; ++dy)
            for (int dx = -r - 1; dx <= r + 1; ++dx) {
                auto inside = [&](double rr) {
                    switch (shape % 4) {
                        case 0: return dx * dx + dy * dy <= rr * rr;
                        case 1: return std::abs(dx) <= rr && std::abs(dy) <= rr;
                        case 2: return std::abs(dx) + std::abs(dy) <= rr * 1.3;
                        default: return dy <= rr && dy >= -rr && std::abs(dx) * 2 <= (dy + rr) * 1.15;
                    }
                };
                if (inside(r - 1))
                    set(cx + dx, cy + dy, c);
                else if (inside(r + 0.5))
                    set(cx + dx, cy + dy, dark);
            }
    }
    // Text at (x, y) = top left, each font pixel a scale x scale block; returns the width.
    int text(int x, int y, const std::string& s, Rgb c, int scale = 2) {
        int cx = x;
        for (char ch : s) {
            const char u = char(std::toupper(static_cast<unsigned char>(ch)));
            const auto it = font().find(u);
            if (it != font().end())
                for (int row = 0; row < 7; ++row)
                    for (int col = 0; col < 5; ++col) {
                        if (it->second[size_t(row)] & (0x10 >> col))
                            rect(cx + col * scale, y + row * scale, cx + col * scale + scale - 1,
                                 y + row * scale + scale - 1, c);
                    }
            cx += 6 * scale;
        }
        return cx - x;
    }
    static int text_width(const std::string& s, int scale = 2) { return int(s.size()) * 6 * scale; }

    void write_png(const std::string& path) const {
        png_image img{};
        img.version = PNG_IMAGE_VERSION;
        img.width = png_uint_32(w);
        img.height = png_uint_32(h);
        img.format = PNG_FORMAT_RGBA;
        if (!png_image_write_to_file(&img, path.c_str(), 0, px.data(), w * 4, nullptr))
            throw std::runtime_error("writing " + path + ": " + img.message);
    }
};

Rgb colour_of(const Point& p) {
    if (p.renderer == "llvmpipe") return {220, 40, 40};
    if (p.tier == "fast") return {240, 150, 20};
    return {40, 90, 220};
}

std::string legend_key(const Point& p) {
    return p.renderer == "llvmpipe" ? std::string("llvmpipe") : "smash " + p.tier;
}

// Tick step for a linear axis: 1, 2 or 5 times a power of ten, about n ticks over span.
double nice_step(double span, int n) {
    const double raw = span / n, p = std::pow(10.0, std::floor(std::log10(raw)));
    for (double m : {1.0, 2.0, 5.0, 10.0})
        if (m * p >= raw) return m * p;
    return 10 * p;
}

std::string fmt(const char* f, double v) {
    char buf[64];
    std::snprintf(buf, sizeof buf, f, v);
    return buf;
}

void draw_chart(const std::string& scene, const std::vector<Point>& all, const std::string& path) {
    std::vector<Point> pts;
    for (const Point& p : all)
        if (p.scene == scene && p.d.rmse > 0 && std::isfinite(p.d.rmse) && p.ms > 0) pts.push_back(p);

    const int W = 1180, H = 600, L = 110, R = 330, T = 64, B = 80;  // plot area margins; legend right
    Canvas c(W, H);
    const Rgb black{0, 0, 0}, grid{225, 225, 225}, grey{120, 120, 120};
    const int px0 = L, px1 = W - R, py0 = T, py1 = H - B;  // plot box, y down

    c.text(L, 8, "TIME VS ERROR: " + scene + " (PEER SCENE, 1920X1080)", black, 2);
    if (pts.empty()) {
        c.text(L + 20, H / 2, "NO POINTS", black, 3);
        c.write_png(path);
        return;
    }

    // x: linear over nice bounds around the points' ms.
    double xmin = 1e300, xmax = 0;
    for (const Point& p : pts) xmin = std::min(xmin, p.ms), xmax = std::max(xmax, p.ms);
    const double xstep = nice_step(std::max(xmax * 1.08 - xmin * 0.85, 1e-3), 6);
    xmin = std::floor(xmin * 0.85 / xstep) * xstep;
    xmax = std::ceil(xmax * 1.08 / xstep) * xstep;
    // y: log10 RMSE, whole decades around the points (at least one decade).
    double ylo = 1e300, yhi = -1e300;
    for (const Point& p : pts) ylo = std::min(ylo, std::log10(p.d.rmse)), yhi = std::max(yhi, std::log10(p.d.rmse));
    ylo = std::floor(ylo - 0.15), yhi = std::ceil(yhi + 0.15);
    if (yhi - ylo < 1) yhi = ylo + 1;

    auto X = [&](double ms) { return int(std::lround(px0 + (ms - xmin) / (xmax - xmin) * (px1 - px0))); };
    auto Y = [&](double rmse) {
        return int(std::lround(py1 - (std::log10(rmse) - ylo) / (yhi - ylo) * (py1 - py0)));
    };

    // Grid, ticks, tick labels.
    for (int k = 0; xmin + k * xstep <= xmax + 1e-9; ++k) {
        const double v = xmin + k * xstep;
        const int x = X(v);
        c.line(x, py0, x, py1, grid);
        c.line(x, py1, x, py1 + 6, black);
        const std::string s = xstep < 1 ? fmt("%.1f", v) : fmt("%.0f", v);
        c.text(x - Canvas::text_width(s) / 2, py1 + 12, s, black, 2);
    }
    for (int e = int(ylo); e <= int(yhi); ++e) {
        const int y = Y(std::pow(10.0, e));
        c.line(px0, y, px1, y, grid);
        c.line(px0 - 8, y, px0, y, black);
        const std::string s = "1E" + std::to_string(e);
        c.text(px0 - 12 - Canvas::text_width(s), y - 7, s, black, 2);
        if (e < int(yhi))
            for (int m = 2; m <= 9; ++m) {  // minor ticks
                const int ym = Y(m * std::pow(10.0, e));
                c.line(px0 - 4, ym, px0, ym, black);
            }
    }
    // Axes box and titles.
    c.line(px0, py0, px1, py0, black);
    c.line(px0, py1, px1, py1, black);
    c.line(px0, py0, px0, py1, black);
    c.line(px1, py0, px1, py1, black);
    c.text((px0 + px1) / 2 - Canvas::text_width("FRAME TIME MS (MEDIAN)") / 2, H - 34, "FRAME TIME MS (MEDIAN)",
           black, 2);
    c.text(8, py0 - 24, "RMSE VS DOUBLE REF (LOG)", black, 2);

    // Targets of issue 7: accurate tier <= 1e-5.
    if (ylo <= -5 && yhi >= -5) {
        const int y = Y(1e-5);
        c.line(px0, y, px1, y, {40, 90, 220}, 1, 6);
        c.text(px1 - Canvas::text_width("TARGET 1E-5") - 4, y - 18, "TARGET 1E-5", {40, 90, 220}, 2);
    }

    // Pareto frontier (no other point both faster and at most as wrong), as a grey step line.
    std::vector<const Point*> sorted;
    for (const Point& p : pts) sorted.push_back(&p);
    std::sort(sorted.begin(), sorted.end(), [](const Point* a, const Point* b) {
        return a->ms < b->ms || (a->ms == b->ms && a->d.rmse < b->d.rmse);
    });
    std::vector<const Point*> front;
    for (const Point* p : sorted)
        if (front.empty() || p->d.rmse < front.back()->d.rmse) front.push_back(p);
    for (size_t i = 0; i + 1 < front.size(); ++i) {
        const int x0 = X(front[i]->ms), y0 = Y(front[i]->d.rmse);
        const int x1 = X(front[i + 1]->ms), y1 = Y(front[i + 1]->d.rmse);
        c.line(x0, y0, x1, y0, grey, 2, 5);
        c.line(x1, y0, x1, y1, grey, 2, 5);
    }

    // Points; marker shape by thread count. Then a label per point ("<tier> <threads>T"), in the
    // point's colour, at the first of a few spots around it that overlaps no label or marker.
    struct Box {
        int x0, y0, x1, y1;
        bool hits(const Box& o) const { return x0 <= o.x1 && o.x0 <= x1 && y0 <= o.y1 && o.y0 <= y1; }
    };
    std::vector<Box> taken;
    for (const Point& p : pts) {
        const int x = X(p.ms), y = Y(p.d.rmse);
        c.marker(x, y, 7, (p.threads - 1) % 4, colour_of(p));
        taken.push_back({x - 8, y - 8, x + 8, y + 8});
    }
    for (const Point& p : pts) {
        const int x = X(p.ms), y = Y(p.d.rmse);
        const std::string label =
            (p.renderer == "llvmpipe" ? std::string("LP") : p.tier == "fast" ? std::string("F") : std::string("A")) +
            " " + std::to_string(p.threads) + "T";
        const int tw = Canvas::text_width(label), th = 14;
        const int cand[][2] = {{11, -7},       {-11 - tw, -7}, {-tw / 2, -26},      {-tw / 2, 12},
                               {11, -26},      {11, 12},       {-11 - tw, -26},     {-11 - tw, 12},
                               {-tw / 2, -44}, {-tw / 2, 30},  {11, -44},           {11, 30},
                               {-11 - tw, -44}, {-11 - tw, 30}, {-tw / 2, -62},     {-tw / 2, 48}};
        Box best{x + 11, y - 7, x + 11 + tw, y - 7 + th};
        for (const auto& o : cand) {
            const Box b{x + o[0], y + o[1], x + o[0] + tw, y + o[1] + th};
            if (b.x0 < px0 + 2 || b.x1 > px1 - 2 || b.y0 < py0 + 2 || b.y1 > py1 - 2) continue;
            if (std::none_of(taken.begin(), taken.end(), [&](const Box& t) { return t.hits(b); })) {
                best = b;
                break;
            }
        }
        taken.push_back(best);
        c.rect(best.x0 - 1, best.y0 - 1, best.x1 - 2, best.y1, {255, 255, 255});
        const Rgb col = colour_of(p);
        c.text(best.x0, best.y0, label, {uint8_t(col.r * 3 / 4), uint8_t(col.g * 3 / 4), uint8_t(col.b * 3 / 4)}, 2);
    }

    // Legend: colour squares per renderer/tier, shapes per thread count.
    std::vector<std::pair<std::string, Rgb>> keys;
    for (const Point& p : pts) {
        const std::string k = legend_key(p);
        if (std::none_of(keys.begin(), keys.end(), [&](const auto& e) { return e.first == k; }))
            keys.push_back({k, colour_of(p)});
    }
    std::vector<int> threads;
    for (const Point& p : pts)
        if (std::find(threads.begin(), threads.end(), p.threads) == threads.end()) threads.push_back(p.threads);
    std::sort(threads.begin(), threads.end());
    const int rows = int(keys.size() + threads.size()) + 1;
    const int lw = 300, lh = rows * 22 + 10, lx = px1 + 15, ly = py0;
    c.rect(lx, ly, lx + lw, ly + lh, {255, 255, 255});
    c.line(lx, ly, lx + lw, ly, grey), c.line(lx, ly + lh, lx + lw, ly + lh, grey);
    c.line(lx, ly, lx, ly + lh, grey), c.line(lx + lw, ly, lx + lw, ly + lh, grey);
    int yy = ly + 10;
    for (const auto& [k, col] : keys) {
        c.rect(lx + 10, yy, lx + 24, yy + 14, col);
        c.text(lx + 34, yy + 1, k + (k == "llvmpipe" ? " (LP)" : k == "smash fast" ? " (F)" : " (A)"), black, 2);
        yy += 22;
    }
    for (int t : threads) {
        c.marker(lx + 17, yy + 7, 7, (t - 1) % 4, {200, 200, 200});
        c.text(lx + 34, yy + 1, std::to_string(t) + (t == 1 ? " THREAD" : " THREADS"), black, 2);
        yy += 22;
    }
    c.line(lx + 8, yy + 7, lx + 26, yy + 7, grey, 2, 5);
    c.text(lx + 34, yy + 1, "PARETO FRONT", black, 2);

    // The points as text under the legend: label, ms, RMSE.
    yy = ly + lh + 20;
    c.text(lx, yy, "POINT     MS     RMSE", black, 2);
    yy += 22;
    for (const Point* p : sorted) {
        if (yy > H - 20) break;
        const std::string label =
            (p->renderer == "llvmpipe" ? std::string("LP") : p->tier == "fast" ? std::string("F") : std::string("A")) +
            " " + std::to_string(p->threads) + "T";
        char buf[96];
        std::snprintf(buf, sizeof buf, "%-6s %7.1f  %.2E", label.c_str(), p->ms, p->d.rmse);
        const Rgb col = colour_of(*p);
        c.text(lx, yy, buf, {uint8_t(col.r * 3 / 4), uint8_t(col.g * 3 / 4), uint8_t(col.b * 3 / 4)}, 2);
        yy += 20;
    }

    c.write_png(path);
}

}  // namespace

int main(int argc, char** argv) {
    try {
        const Options o = parse(argc, argv);
        // Compiles measured from scratch, never from the disk cache (bench/startup measures that).
        smash::jit::set_cache_options({false, "", 0});
        make_dirs(o.out);
        const PeerScene scene = make_peer_scene();
        std::printf("peer scene (PEER_SCENE.md): %dx%d, %d vertices, %d triangles; %d warm-up + %d timed frames "
                    "per point\n",
                    scene.width, scene.height, scene.vertex_count(), scene.triangle_count(), o.warmup, o.frames);

        auto t0 = std::chrono::steady_clock::now();
        const ReferenceRenderer reference(scene, o.reference_threads);
        Image ref[2];
        for (int s = 0; s < 2; ++s) reference.render(shadings[s], ref[s]);
        std::printf("reference (double precision): %.1f s\n",
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
        std::fflush(stdout);

        std::vector<Point> points;
        SmashRenderer smash(scene);
        const std::string lp = self_dir() + "/peer_llvmpipe";
        const bool with_llvmpipe = o.llvmpipe && access(lp.c_str(), X_OK) == 0;
        if (!o.llvmpipe)
            std::printf("--no-llvmpipe: no llvmpipe points\n");
        else if (!with_llvmpipe)
            std::printf("%s not found (OSMesa missing at build time?): no llvmpipe points\n", lp.c_str());
        const std::string dir = o.out + "/llvmpipe";
        if (with_llvmpipe) make_dirs(dir);
        std::string threads_list;
        for (int t : o.threads) threads_list += (threads_list.empty() ? "" : ",") + std::to_string(t);
        std::map<std::pair<std::string, int>, double> lp_best;  // llvmpipe's best round median
        int lp_code = 0;
        for (int round = 0; round < o.rounds; ++round) {
            if (o.rounds > 1) std::printf("round %d of %d\n", round + 1, o.rounds);
            size_t n = 0;
            for (int s = 0; s < 2; ++s)
                for (bool fast : {false, true})
                    for (int threads : o.threads) {
                        Image img;
                        const SmashTiming t = smash.render(shadings[s], threads, fast, img, o.frames, o.warmup);
                        Point p{shading_name(shadings[s]), "smash", fast ? "fast" : "accurate", threads, t.median_ms,
                                compare(img, ref[s])};
                        std::printf("  smash %-6s %-8s %dt: %8.2f ms  RMSE %.3e\n", p.scene.c_str(), p.tier.c_str(),
                                    threads, p.ms, p.d.rmse);
                        std::fflush(stdout);
                        if (round == 0) points.push_back(p);
                        points[n].ms = std::min(points[n].ms, p.ms);
                        ++n;
                    }
            // ---- llvmpipe, in its own process (it renders its own copy of the reference too).
            if (!with_llvmpipe) continue;
            std::printf("running %s --dump %s --frames %d --threads %s\n", lp.c_str(), dir.c_str(), o.frames,
                        threads_list.c_str());
            std::map<std::pair<std::string, int>, double> lp_ms;
            if (!run_llvmpipe(lp, dir, o.frames, threads_list, lp_ms, lp_code, false)) {
                std::printf("could not run %s\n", lp.c_str());
                lp_code = -1;
                break;
            }
            if (lp_code != 0) std::printf("peer_llvmpipe exit code %d (its points are kept)\n", lp_code);
            for (const auto& [key, ms] : lp_ms) {
                const auto it = lp_best.find(key);
                lp_best[key] = it == lp_best.end() ? ms : std::min(it->second, ms);
            }
        }
        if (with_llvmpipe)
            for (int s = 0; s < 2; ++s)
                for (int threads : o.threads) {
                    const std::string name = shading_name(shadings[s]);
                    const std::string path = dir + "/llvmpipe_" + name + "_" + std::to_string(threads) + "t.pfm";
                    const auto it = lp_best.find({name, threads});
                    if (it == lp_best.end() || access(path.c_str(), R_OK) != 0) {
                        std::printf("  llvmpipe %s %dt: no timing or no image\n", name.c_str(), threads);
                        continue;
                    }
                    // llvmpipe's alpha is 1 everywhere; the diff is over the reference's covered pixels.
                    Point p{name, "llvmpipe", "-", threads, it->second, compare(read_pfm(path), ref[s])};
                    std::printf("  llvmpipe %-6s %dt: %8.2f ms  RMSE %.3e\n", name.c_str(), threads, p.ms, p.d.rmse);
                    points.push_back(p);
                }

        // ---- CSV, table, charts.
        const std::string csv_path = o.out + "/time_vs_error.csv";
        FILE* csv = std::fopen(csv_path.c_str(), "w");
        if (!csv) throw std::runtime_error("cannot write " + csv_path);
        std::fprintf(csv, "scene,renderer,tier,threads,ms,rmse,max_abs,psnr\n");
        std::printf("\n%-7s %-9s %-9s %7s %9s %10s %10s %8s\n", "scene", "renderer", "tier", "threads", "ms", "rmse",
                    "max_abs", "psnr");
        for (const Point& p : points) {
            std::fprintf(csv, "%s,%s,%s,%d,%.3f,%.4e,%.4e,%.2f\n", p.scene.c_str(), p.renderer.c_str(),
                         p.tier.c_str(), p.threads, p.ms, p.d.rmse, p.d.max_abs, p.d.psnr_db);
            std::printf("%-7s %-9s %-9s %7d %9.2f %10.3e %10.3e %8.2f\n", p.scene.c_str(), p.renderer.c_str(),
                        p.tier.c_str(), p.threads, p.ms, p.d.rmse, p.d.max_abs, p.d.psnr_db);
        }
        std::fclose(csv);
        std::printf("ms: median of %d frames, the best of %d round%s (llvmpipe: peer_llvmpipe's notrim rows); rmse, "
                    "max_abs over RGB of pixels covered by both, vs the double-precision reference; psnr = 20 "
                    "log10(reference peak / rmse) dB\n",
                    o.frames, o.rounds, o.rounds > 1 ? "s" : "");
        std::printf("wrote %s\n", csv_path.c_str());
        for (int s = 0; s < 2; ++s) {
            const std::string png = o.out + "/" + shading_name(shadings[s]) + ".png";
            draw_chart(shading_name(shadings[s]), points, png);
            std::printf("wrote %s (x: frame ms, y: RMSE log; colours: blue smash accurate, orange smash fast, red "
                        "llvmpipe; shapes: circle 1 thread, square 2 threads; dashed grey: Pareto front)\n",
                        png.c_str());
        }
        return lp_code == 0 ? 0 : 1;
    } catch (const std::exception& e) {
        std::fprintf(stderr, "time_vs_error: %s\n", e.what());
        return 1;
    }
}
