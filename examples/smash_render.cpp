// smash-render SCENE [options]: renders one of the paper's example scenes through the packet
// pipeline to OpenEXR frames (RGBA + Z), with an optional tone-mapped PNG preview per frame.
// Animation time t rotates the model about y by t radians; frame k is at t = t0 + k * dt.
// Uses only the public API, so a reader can copy it into their own renderer.
#include <pwd.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <glm/glm.hpp>
#include <smash/smash.hpp>

#include "cli.hpp"
#include "scenes/asset.hpp"
#include "scenes/scene.hpp"

namespace {

using namespace smash;
using examples::scene_list;
using examples::SceneInfo;
namespace fs = std::filesystem;

volatile std::sig_atomic_t g_interrupted = 0;
extern "C" void on_sigint(int) { g_interrupted = 1; }

// A bad command line: message to stderr, exit code 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// ---------------------------------------------------------------------------------------------
// Command line.

// Frames A to B of the sequence, both included (--frame-range A:B).
struct FrameRange {
    int first = 0, last = 0;
};

// Task I of M (--task I/M, or a Slurm array's environment): every M-th frame of the range, from
// its I-th (strided, not contiguous chunks; see --help).
struct Task {
    int index = 0, count = 1;
    std::string source;  // "--task" or the Slurm variables it came from
};

struct Options {
    std::string scene;
    int width = 1920, height = 1080, frames = 1, threads = 0, samples = 1;
    int frame_start = 0;  // the number of the sequence's first frame (--frame-start)
    bool frames_given = false;
    std::optional<FrameRange> range;
    std::optional<Task> task;
    bool resume = false;
    std::string cache;  // --cache DIR: the kernel cache directory for this run
    double t0 = 0, dt = 1.0 / 30;
    ir::Tier tier = ir::Tier::Accurate;
    std::optional<glm::vec3> eye, target;
    std::optional<float> fov;
    std::string out;
    std::string save_shaders, load_shaders;
    std::string shader;  // asset files: --shader NAME, --camera N, --animation N
    int camera = -1, animation = -1;
    bool preview = false, list = false, help = false, stats = false, version = false, quiet = false;
    float exposure = 1;
    pipeline::Tonemap tonemap = pipeline::Tonemap::Reinhard;
    std::optional<float> near_plane, far_plane;
};

long parse_int(const std::string& flag, const std::string& v, long lo, long hi) {
    char* end = nullptr;
    errno = 0;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end != '\0' || errno == ERANGE) throw UsageError(flag + ": '" + v + "' is not an integer");
    if (x < lo || x > hi)
        throw UsageError(flag + ": " + v + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return x;
}

double parse_double(const std::string& flag, const std::string& v) {
    char* end = nullptr;
    errno = 0;
    const double x = std::strtod(v.c_str(), &end);
    if (v.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(x))
        throw UsageError(flag + ": '" + v + "' is not a finite number");
    return x;
}

std::string format_number(double v) {
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.9g", v);
    return buf;
}

std::string format_vec3(const glm::vec3& v) {
    return format_number(v.x) + "," + format_number(v.y) + "," + format_number(v.z);
}

glm::vec3 parse_vec3(const std::string& flag, const std::string& v) {
    glm::vec3 r;
    size_t begin = 0;
    for (int k = 0; k < 3; ++k) {
        const size_t comma = v.find(',', begin);
        if ((k < 2) != (comma != std::string::npos))
            throw UsageError(flag + ": '" + v + "' is not three comma-separated numbers X,Y,Z");
        r[k] = float(parse_double(flag, v.substr(begin, k < 2 ? comma - begin : std::string::npos)));
        begin = comma + 1;
    }
    return r;
}

// --fov: degrees in (0, 180) that stay so in single precision.
float parse_fov(const std::string& flag, const std::string& v) {
    const double f = parse_double(flag, v);
    if (!(f > 0 && f < 180)) throw UsageError(flag + ": " + v + " is not in (0, 180) degrees");
    // The camera works in single precision: a value that rounds to an end of the range
    // gives a projection of zeros or infinities, and a frame with nothing in it.
    const float f32 = float(f);
    const float focal = 1.0f / std::tan(0.5f * glm::radians(f32));
    if (!(f32 > 0 && f32 < 180) || !std::isfinite(focal) || !(focal > 0))
        throw UsageError(flag + ": " + v + " rounds to " + format_number(f32) +
                         " degrees in single precision, which sees nothing; give a value in (0, 180)");
    return f32;
}

// "A:B", 0 <= A <= B.
FrameRange parse_range(const std::string& flag, const std::string& v) {
    const size_t colon = v.find(':');
    if (colon == std::string::npos)
        throw UsageError(flag + ": '" + v + "' is not a range FIRST:LAST (frames FIRST to LAST, both included)");
    FrameRange r;
    r.first = int(parse_int(flag + " (first frame)", v.substr(0, colon), 0, 999999));
    r.last = int(parse_int(flag + " (last frame)", v.substr(colon + 1), 0, 999999));
    if (r.last < r.first)
        throw UsageError(flag + ": '" + v + "' ends before it starts (frames FIRST to LAST, both included)");
    return r;
}

// "I/M", 0 <= I < M.
Task parse_task(const std::string& flag, const std::string& v) {
    const size_t slash = v.find('/');
    if (slash == std::string::npos) throw UsageError(flag + ": '" + v + "' is not I/M (task I of M, from 0)");
    Task t;
    t.count = int(parse_int(flag + " (task count)", v.substr(slash + 1), 1, 1000000));
    t.index = int(parse_int(flag + " (task index)", v.substr(0, slash), 0, 1000000));
    if (t.index >= t.count)
        throw UsageError(flag + ": task " + std::to_string(t.index) + " of " + std::to_string(t.count) +
                         " does not exist (tasks are numbered 0 to " + std::to_string(t.count - 1) + ")");
    t.source = "--task";
    return t;
}

// A Slurm job array's task, from the variables sbatch --array sets: ids MIN, MIN+STEP, ..., MAX
// (COUNT of them) become tasks 0 .. COUNT-1. An array of uneven ids (--array=1,3,4) cannot say
// which share of the frames is this one's: refused, asking for --task.
std::optional<Task> task_from_slurm() {
    const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
    if (!id || !*id) return std::nullopt;
    auto var = [](const char* name, const char* fallback) -> std::string {
        const char* v = std::getenv(name);
        if (v && *v) return v;
        if (fallback) return fallback;
        throw UsageError(std::string("SLURM_ARRAY_TASK_ID is set but ") + name +
                         " is not: give --task I/M (or unset SLURM_ARRAY_TASK_ID)");
    };
    const long task_id = parse_int("SLURM_ARRAY_TASK_ID", id, 0, 1L << 31);
    const long count = parse_int("SLURM_ARRAY_TASK_COUNT", var("SLURM_ARRAY_TASK_COUNT", nullptr), 1, 1L << 31);
    const long min = parse_int("SLURM_ARRAY_TASK_MIN", var("SLURM_ARRAY_TASK_MIN", nullptr), 0, 1L << 31);
    const long max = parse_int("SLURM_ARRAY_TASK_MAX", var("SLURM_ARRAY_TASK_MAX", nullptr), 0, 1L << 31);
    const long step = parse_int("SLURM_ARRAY_TASK_STEP", var("SLURM_ARRAY_TASK_STEP", "1"), 1, 1L << 31);
    const std::string vars = "SLURM_ARRAY_TASK_ID=" + std::to_string(task_id) + ", _MIN=" + std::to_string(min) +
                             ", _MAX=" + std::to_string(max) + ", _STEP=" + std::to_string(step) +
                             ", _COUNT=" + std::to_string(count);
    if (max - min != (count - 1) * step || task_id < min || task_id > max || (task_id - min) % step != 0)
        throw UsageError("the Slurm array's task ids are not evenly spaced from 0 (" + vars +
                         "), so its task cannot tell its share of the frames: give --task I/M");
    Task t;
    t.index = int((task_id - min) / step);
    t.count = int(count);
    t.source = vars;
    return t;
}

std::string lower(std::string s) {
    for (char& c : s) c = char(std::tolower(static_cast<unsigned char>(c)));
    return s;
}

// The extension of a path's last part, lower case, without the dot ("" for none).
std::string extension_of(const std::string& path) {
    const std::string e = fs::path(path).extension().string();
    return e.empty() ? e : lower(e.substr(1));
}

// A frame-number pattern in the file name of --out: printf's %d or %0Nd, or a run of #, one digit
// per # (shot.####.exr). `at`..`at + length` is the pattern, `digits` the zero-padded width.
struct FramePattern {
    size_t at = 0, length = 0;
    int digits = 1;
};
std::optional<FramePattern> frame_pattern(const std::string& out) {
    const size_t name = out.find_last_of('/') == std::string::npos ? 0 : out.find_last_of('/') + 1;
    for (size_t i = name; i < out.size(); ++i) {
        if (out[i] == '#') {
            size_t j = i;
            while (j < out.size() && out[j] == '#') ++j;
            return FramePattern{i, j - i, int(j - i)};
        }
        if (out[i] != '%') continue;
        size_t j = i + 1;
        int digits = 1;
        if (j < out.size() && out[j] == '0' && j + 1 < out.size() &&
            std::isdigit(static_cast<unsigned char>(out[j + 1]))) {
            digits = out[j + 1] - '0';
            j += 2;
        }
        if (j < out.size() && out[j] == 'd') return FramePattern{i, j + 1 - i, digits};
        throw UsageError("--out: '" + out + "' has a '%' that is not a frame number pattern (%d, %04d) at character " +
                         std::to_string(i + 1));
    }
    return std::nullopt;
}

std::string expand(const std::string& out, const FramePattern& p, int frame) {
    char number[32];
    std::snprintf(number, sizeof number, "%0*d", p.digits, frame);
    return out.substr(0, p.at) + number + out.substr(p.at + p.length);
}

// --out is an .exr file (any case), perhaps a pattern, or a directory: a path ending in another
// image type would otherwise become a directory of that name.
void check_out(const std::string& out) {
    if (out.empty()) return;
    const std::string ext = extension_of(out);
    static const char* images[] = {"png", "jpg", "jpeg", "tif", "tiff", "hdr",  "ppm",
                                   "pgm", "pfm", "bmp",  "tga", "dpx",  "webp", "gif"};
    for (const char* i : images)
        if (ext == i)
            throw UsageError("--out: '" + out + "' names a ." + ext +
                             " file; smash-render writes OpenEXR: give FILE.exr " +
                             "or a directory (--preview adds a PNG beside each EXR)");
    if (ext != "exr" && frame_pattern(out))
        throw UsageError("--out: '" + out + "' has a frame number pattern but does not end in .exr");
}

// The command line, read by CLI11; `help` gets the --help text. Each value is converted by smash's
// own checks (parse_int, ...), so that a bad one is refused with the option's name and range.
Options parse(int argc, char** argv, std::string* help) {
    Options o;
    CLI::App app("Renders an example scene or an asset file through smash's packet pipeline to OpenEXR (RGBA half + Z "
                 "float). Animation time t rotates the model about the y axis by t radians; frame f is at "
                 "t0 + (f - S) * dt.",
                 "smash-render");
    // A value option read by `set`, which throws UsageError naming the option.
    auto value = [&](const std::string& names, const std::string& type, const std::string& what,
                     std::function<void(const std::string& flag, const std::string& v)> set) {
        const std::string flag = names.substr(names.rfind(',') + 1);
        return app
            .add_option_function<std::string>(
                names, [flag, set](const std::string& v) { set(flag, v); }, what)
            ->type_name(type);
    };
    app.add_option("scene", o.scene, "an example scene (--list names them) or a .gltf, .glb or .obj file")
        ->type_name("SCENE|FILE");
    value("--width", "W", "image width in pixels (default 1920)",
          [&](auto& f, auto& v) { o.width = int(parse_int(f, v, 1, 16384)); });
    value("--height", "H", "image height in pixels (default 1080)",
          [&](auto& f, auto& v) { o.height = int(parse_int(f, v, 1, 16384)); });
    value("--frames", "N", "frames in the sequence, S .. S+N-1 (default 1, or B-S+1 with --frame-range)",
          [&](auto& f, auto& v) { o.frames = int(parse_int(f, v, 1, 1000000)), o.frames_given = true; });
    value("--frame-start", "S",
          "the number of the sequence's first frame, in file names and headers (default 0; e.g. 1001); frame f "
          "is at time t0 + (f-S)*dt",
          [&](auto& f, auto& v) { o.frame_start = int(parse_int(f, v, 0, 999999)); });
    value("--frame-range", "A:B", "render only frames A to B of the sequence (S <= A <= B), both included",
          [&](auto& f, auto& v) { o.range = parse_range(f, v); });
    value("--task", "I/M",
          "render task I's share of M tasks (0 <= I < M): every M-th frame of the range starting at its I-th, "
          "i.e. frames A+I, A+I+M, ... (strided, not contiguous chunks: frames that cost more come in runs, a "
          "camera move into detail, and striding spreads each run over all tasks, so tasks end together and the "
          "start of the whole sequence is done first). Under a Slurm job array (SLURM_ARRAY_TASK_ID set) and "
          "without --task, I and M come from SLURM_ARRAY_TASK_ID, _MIN, _MAX, _COUNT (and _STEP): "
          "I = (ID - MIN) / STEP, M = COUNT; --task 0/1 renders the whole range",
          [&](auto& f, auto& v) { o.task = parse_task(f, v); });
    app.add_flag("--resume", o.resume,
                 "keep each frame whose EXR exists, reads back whole and carries this scene, these options and this "
                 "smash version in its header; render the rest");
    value("--cache", "DIR",
          "keep compiled kernels in DIR (created if missing) for this run instead of SMASH_CACHE_DIR or "
          "~/.cache/smash: on a farm, one directory every task shares (entries are per CPU model) lets later tasks "
          "load what the first compiled",
          [&](auto& f, auto& v) {
              if (v.empty()) throw UsageError(f + ": empty path");
              o.cache = v;
          });
    value("--t0", "T",
          "animation time of the first frame, in radians of rotation, or seconds with --animation (default 0)",
          [&](auto& f, auto& v) { o.t0 = parse_double(f, v); });
    value("--dt", "D", "time step between frames (default 1/30)", [&](auto& f, auto& v) { o.dt = parse_double(f, v); });
    value("--threads", "K", "worker threads; 0 = one per hardware thread (default 0)",
          [&](auto& f, auto& v) { o.threads = int(parse_int(f, v, 0, 1024)); });
    value("--samples", "N",
          "samples per pixel: 1 (default), or 4 or 8 for MSAA (box-filtered; the Z channel holds each pixel's "
          "nearest sample)",
          [&](auto& f, auto& v) {
              o.samples = int(parse_int(f, v, -(1L << 30), 1L << 30));
              if (o.samples != 1 && o.samples != 4 && o.samples != 8)
                  throw UsageError(f + " " + v + ": use 1 (no multisampling), 4 or 8 (MSAA)");
          });
    value("--tier", "accurate|fast", "JIT math tier: accurate (default) or fast approximations", [&](auto& f, auto& t) {
        if (t == "accurate") o.tier = ir::Tier::Accurate;
        else if (t == "fast") o.tier = ir::Tier::Fast;
        else throw UsageError(f + ": '" + t + "' is not a tier (accurate or fast)");
    });
    value("--eye", "X,Y,Z", "camera position in world space (default: the scene's)",
          [&](auto& f, auto& v) { o.eye = parse_vec3(f, v); });
    value("--target", "X,Y,Z", "point the camera looks at (default: the scene's)",
          [&](auto& f, auto& v) { o.target = parse_vec3(f, v); });
    value("--fov", "DEGREES", "vertical field of view, in (0, 180) (default: the scene's)",
          [&](auto& f, auto& v) { o.fov = parse_fov(f, v); });
    for (const char* plane : {"--near", "--far"})
        value(plane, "D",
              std::string("the camera's ") + (plane[2] == 'n' ? "near" : "far") +
                  " plane, 0 < near < far (default: the scene's); what lies outside the planes is not drawn",
              [&](auto& f, auto& v) {
                  const double d = parse_double(f, v);
                  if (!(d > 0) || !(float(d) > 0) || !std::isfinite(float(d)))
                      throw UsageError(f + ": " + v + " is not a positive distance in single precision");
                  (f == "--near" ? o.near_plane : o.far_plane) = float(d);
              });
    value("-o,--out", "DIR|FILE.exr",
          "a path ending in .exr (any case) is a file: frames numbered FILE_0000.exr ... when N > 1 or with "
          "--frame-range or --task, or where the name holds a pattern: %04d (printf's %d, %0Nd) or #### (one digit "
          "per #), as in shot.####.exr; a path ending in another image type (.png, .tif, ...) is an error; anything "
          "else is a directory, created if missing, that gets DIR/SCENE_0000.exr ... (default: out/SCENE.exr for "
          "one frame, out/ for more)",
          [&](auto& f, auto& v) {
              if (v.empty()) throw UsageError(f + ": empty path");
              o.out = v;
          });
    app.add_flag("--preview", o.preview, "also write a tone-mapped PNG preview beside each EXR");
    value("--exposure", "E", "the previews' exposure: colour times E (E > 0, default 1)", [&](auto& f, auto& v) {
        const double e = parse_double(f, v);
        if (!(e > 0) || !std::isfinite(float(e)) || !(float(e) > 0))
            throw UsageError(f + ": " + v + " is not a positive single-precision number");
        o.exposure = float(e);
    });
    value("--tonemap", "none|reinhard|aces",
          "the previews' curve after the exposure (default reinhard; none clamps to 1, aces is Narkowicz's fit of "
          "the ACES filmic curve)",
          [&](auto& f, auto& t) {
              if (t == "none") o.tonemap = pipeline::Tonemap::None;
              else if (t == "reinhard") o.tonemap = pipeline::Tonemap::Reinhard;
              else if (t == "aces") o.tonemap = pipeline::Tonemap::Aces;
              else throw UsageError(f + ": '" + t + "' is not a curve (none, reinhard or aces)");
          });
    app.add_flag(
        "--stats", o.stats,
        "per frame, what was drawn and skipped (triangles, fragments, tiles) and each phase's time; at the end, "
        "the kernel caches' "
        "counters (compiled, loaded, reused)");
    app.add_flag("-q,--quiet", o.quiet, "print only warnings, errors and the last line");
    app.add_option("--save-shaders", o.save_shaders, "write the scene's shaders as shader files DIR/SCENE.K.smsh")
        ->type_name("DIR");
    app.add_option("--load-shaders", o.load_shaders,
                   "draw with the shaders read from those files instead of the "
                   "scene's own")
        ->type_name("DIR");
    app.add_option("--shader", o.shader, "FILE only: draw every material with one shader (pbr, phong, marble, wood)")
        ->type_name("NAME");
    value("--camera", "N", "FILE only: look through the file's camera N (default: frame the bounding sphere)",
          [&](auto& f, auto& v) { o.camera = int(parse_int(f, v, 0, 1 << 20)); });
    value("--animation", "N",
          "glTF FILE only: play the file's animation N at t = --t0 + frame x --dt seconds (the model "
          "then does not turn)",
          [&](auto& f, auto& v) { o.animation = int(parse_int(f, v, 0, 1 << 20)); });
    app.add_flag("--list", o.list, "list the scenes and exit");
    app.add_flag("--version", o.version, "print the version (smash-render MAJOR.MINOR.PATCH) and exit");
    std::string scenes = "\nscenes:\n";
    for (const SceneInfo& s : scene_list())
        scenes += "  " + std::string(s.name) + std::string(9 - std::strlen(s.name), ' ') + s.summary + "\n";
    app.footer(
        "Each EXR holds RGBA and Z, the distance from the camera along its view axis (+inf where nothing was drawn), "
        "with the standard attributes comments (scene, options, smash version), owner (the user), capDate (UTC: the "
        "run's start, or SOURCE_DATE_EPOCH when set, for byte-identical files from any run), framesPerSecond (1/dt), "
        "worldToCamera and worldToNDC.\n\n"
        "Options also accept --name=value. On a terminal a progress bar shows frames/s and ETA (from the frames after "
        "the first, which also compiles the kernels); otherwise one plain line per frame. Ctrl-C stops after the "
        "current frame, keeping the frames already written; a frame appears under its name only once it is "
        "complete (written to a temporary file and renamed), also when the process is killed. The last line sums up "
        "the run: \"smash-render: task I/M, frames ...: R rendered, K kept; kernels: C compiled, L loaded from disk, "
        "P reused in process\". Exit codes: 0 done, 1 render or I/O error, 2 bad command line, 130 interrupted.\n" +
        scenes);
    tools::format_help(app);
    try {
        app.parse(argc, argv);
    } catch (const CLI::CallForHelp&) {
        *help = app.help();
        o.help = true;
        return o;
    } catch (const CLI::ParseError& e) {
        throw UsageError(e.what());
    }
    if (o.help || o.list || o.version) return o;
    if (o.scene.empty()) throw UsageError("no scene given (try --list)");
    bool known = false;
    for (const SceneInfo& s : scene_list()) known |= o.scene == s.name;
    if (!known && !assets::is_asset_path(o.scene))
        throw UsageError("unknown scene '" + o.scene + "' (try --list, or give a .gltf, .glb or .obj file)");
    if (known && (!o.shader.empty() || o.camera >= 0 || o.animation >= 0))
        throw UsageError("--shader, --camera and --animation are for asset files (.gltf, .glb, .obj), not the scene '" +
                         o.scene + "'");
    if (o.range) {
        const std::string range =
            "--frame-range " + std::to_string(o.range->first) + ":" + std::to_string(o.range->last);
        if (o.range->first < o.frame_start)
            throw UsageError(range + " starts before the sequence's first frame, " + std::to_string(o.frame_start) +
                             " (--frame-start " + std::to_string(o.frame_start) + ")");
        if (!o.frames_given) o.frames = o.range->last - o.frame_start + 1;
        else if (o.range->last >= o.frame_start + o.frames)
            throw UsageError(range + " goes past the sequence's last frame, " +
                             std::to_string(o.frame_start + o.frames - 1) + " (--frame-start " +
                             std::to_string(o.frame_start) + ", --frames " + std::to_string(o.frames) + ")");
    }
    check_out(o.out);
    if (!o.task) o.task = task_from_slurm();
    return o;
}

// The name frames and shader files take: the scene's, or an asset file's stem ("duck" for
// models/duck.glb).
std::string output_name(const Options& o) {
    return assets::is_asset_path(o.scene) ? fs::path(o.scene).stem().string() : o.scene;
}

// The scene to draw: an example scene, or an asset file read with its materials as shaders. A
// file that cannot be read is a bad input (exit 2), refused before anything is written.
std::unique_ptr<examples::Scene> make_scene(const Options& o) {
    if (!assets::is_asset_path(o.scene)) return examples::make_scene(o.scene, o.tier);
    assets::Asset a;
    try {
        a = assets::load(o.scene);
    } catch (const Error& e) {
        throw UsageError(e.what());
    }
    if (!o.quiet)
        std::printf("smash-render: loaded %s in %.1f ms: %zu mesh(es), %zu triangles, %zu vertices, %zu material(s), "
                    "%zu texture(s), %zu camera(s), %zu light(s)\n",
                    o.scene.c_str(), a.load_ms, a.meshes.size(), a.triangles(), a.vertices(), a.materials.size(),
                    a.textures.size(), a.cameras.size(), a.lights.size());
    for (const std::string& note : a.notes)
        if (!o.quiet) std::printf("smash-render: note: %s\n", note.c_str());
    if (!o.quiet && !a.animations.empty() && o.animation < 0)
        std::printf("smash-render: note: %zu animation(s) in the file; --animation N plays one\n", a.animations.size());
    try {
        return std::make_unique<examples::AssetScene>(std::move(a), o.tier, o.shader, o.camera, o.animation);
    } catch (const Error& e) {
        throw UsageError(e.what());  // --shader, --camera or --animation that the file cannot take
    }
}

std::string frame_suffix(int k) {
    char buf[16];
    std::snprintf(buf, sizeof buf, "_%04d", k);
    return buf;
}

// The EXR path of each frame of the sequence, by its index from 0 (frame number frame_start + k).
std::vector<std::string> output_paths(const Options& o) {
    std::vector<std::string> paths;
    std::string out = o.out;
    // One frame alone is unnumbered; a part of a sequence (a range, a task) is numbered.
    const bool single = o.frames == 1 && !o.range && !o.task;
    if (out.empty()) out = single ? "out/" + output_name(o) + ".exr" : "out";
    if (const std::optional<FramePattern> p = frame_pattern(out)) {
        for (int k = 0; k < o.frames; ++k) paths.push_back(expand(out, *p, o.frame_start + k));
    } else if (extension_of(out) == "exr") {
        if (single) return {out};
        const std::string stem = out.substr(0, out.size() - 4);
        for (int k = 0; k < o.frames; ++k)
            paths.push_back(stem + frame_suffix(o.frame_start + k) + out.substr(out.size() - 4));
    } else {
        for (int k = 0; k < o.frames; ++k)
            paths.push_back((fs::path(out) / (output_name(o) + frame_suffix(o.frame_start + k) + ".exr")).string());
    }
    return paths;
}

// The frames this run renders, by number: those of the range (the whole sequence without
// --frame-range), then the task's share of them.
std::vector<int> selected_frames(const Options& o) {
    const int first = o.range ? o.range->first : o.frame_start,
              last = o.range ? o.range->last : o.frame_start + o.frames - 1;
    const Task task = o.task.value_or(Task{});
    std::vector<int> frames;
    for (long f = long(first) + task.index; f <= last; f += task.count) frames.push_back(int(f));
    return frames;
}

// A list of frames in Slurm's array notation: "none", "7", "0-11", "1-9:4" (1, 5, 9), "2,3,7".
std::string format_frames(const std::vector<int>& v) {
    if (v.empty()) return "none";
    if (v.size() == 1) return std::to_string(v[0]);
    const int step = v[1] - v[0];
    bool even = true;
    for (size_t i = 1; i < v.size(); ++i) even &= v[i] - v[i - 1] == step;
    if (even && (v.size() > 2 || step == 1))
        return std::to_string(v.front()) + "-" + std::to_string(v.back()) +
               (step == 1 ? "" : ":" + std::to_string(step));
    std::string s;
    for (int f : v) s += (s.empty() ? "" : ",") + std::to_string(f);
    return s;
}

// Frame f of the sequence is at t0 + (f - frame_start) * dt.
double frame_time(const Options& o, int frame) { return o.t0 + (frame - o.frame_start) * o.dt; }

// The camera a frame was seen through, for its Z channel and its worldToCamera/worldToNDC.
pipeline::ExrCamera exr_camera(const examples::Camera& c, int width, int height) {
    pipeline::ExrCamera e;
    const glm::mat4 view = c.view(), projection = c.projection(width, height);
    for (int i = 0; i < 16; ++i) e.world_to_camera[size_t(i)] = view[i / 4][i % 4];
    for (int i = 0; i < 16; ++i) e.projection[size_t(i)] = projection[i / 4][i % 4];
    return e;
}

// 1/dt as a fraction with a small denominator (30 for dt = 1/30, 30000/1001 for NTSC's 29.97), or
// none when dt is not a positive step or not close to such a rate.
std::optional<std::pair<int, unsigned>> frame_rate(double dt) {
    if (!(dt > 0) || !(1 / dt < 1e6)) return std::nullopt;
    const double fps = 1 / dt;
    for (unsigned d : {1u, 1001u, 2u, 3u, 4u, 5u, 8u, 10u, 100u, 1000u}) {
        const double n = std::round(fps * d);
        if (n >= 1 && std::fabs(n / d - fps) <= 1e-9 * fps) return std::pair<int, unsigned>(int(n), d);
    }
    return std::nullopt;
}

// What every frame of the run carries in its header besides its own description: the owner (the
// user), the capture date (SOURCE_DATE_EPOCH when set, so that two runs write the same bytes; else
// now) and the frame rate.
pipeline::ExrOptions exr_header(const Options& o) {
    pipeline::ExrOptions e;
    e.depth = true;
    if (const passwd* pw = ::getpwuid(::getuid()); pw && pw->pw_name) e.owner = pw->pw_name;
    else if (const char* user = std::getenv("USER")) e.owner = user;
    const char* epoch = std::getenv("SOURCE_DATE_EPOCH");
    if (epoch && *epoch) e.capture_time = parse_int("SOURCE_DATE_EPOCH", epoch, 0, 253402300799L);
    else e.capture_time = int64_t(std::time(nullptr));
    e.frames_per_second = frame_rate(o.dt);
    return e;
}

// What a frame's header says about how it was made, beside the "smash" description: what decides
// its pixels (the scene, size, tier, camera, time, an asset's shader and camera choice) and the
// smash version. --resume keeps a frame only when both match; smash-farm checks them too. Not
// --load-shaders: a folder's name says nothing of the files in it, and shader files saved from
// the scene draw its frames byte for byte, header included (SmashRenderAsset.ShaderFilesDraw...).
std::map<std::string, std::string> frame_attributes(const Options& o, const examples::Camera& c, int k, double t) {
    char time[64];
    std::snprintf(time, sizeof time, "%.17g", t);
    std::string key = "scene=" + o.scene + " frame=" + std::to_string(k) + " size=" + std::to_string(o.width) + "x" +
                      std::to_string(o.height) + " tier=" + (o.tier == ir::Tier::Fast ? "fast" : "accurate") +
                      " t=" + time + " eye=" + format_vec3(c.eye) + " target=" + format_vec3(c.target) +
                      " up=" + format_vec3(c.up) + " fov=" + format_number(c.fov_y_degrees) +
                      " near=" + format_number(c.near_plane) + " far=" + format_number(c.far_plane) + " depth=camera";
    if (!o.shader.empty()) key += " shader=" + o.shader;
    if (o.camera >= 0) key += " camera=" + std::to_string(o.camera);
    if (o.animation >= 0) key += " animation=" + std::to_string(o.animation);
    if (o.samples != 1) key += " samples=" + std::to_string(o.samples);
    return {{"smashRender", key}, {"smashVersion", version()}};
}

// Why the file at `path` cannot stand for frame `k` under --resume ("" when it can): missing,
// unreadable or truncated (it must read back whole), another size, or a header from other options
// or another smash version.
std::string resume_problem(const Options& o, const std::string& path, const std::map<std::string, std::string>& want) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return "missing";
    pipeline::ExrImage img;
    try {
        img = pipeline::read_exr(path);
    } catch (const Error& e) {
        return e.what();
    }
    if (img.width != o.width || img.height != o.height)
        return "it is " + std::to_string(img.width) + "x" + std::to_string(img.height) + ", not " +
               std::to_string(o.width) + "x" + std::to_string(o.height);
    for (const auto& [name, value] : want) {
        const auto it = img.attributes.find(name);
        if (it == img.attributes.end()) return "its header has no '" + name + "' (not written by this smash-render)";
        if (it->second != value) return "its header's " + name + " is '" + it->second + "', this run's '" + value + "'";
    }
    if (o.preview && !fs::exists(path.substr(0, path.size() - 4) + ".png", ec)) return "its PNG preview is missing";
    return "";
}

// --cache DIR: the kernel cache directory for this run (created if missing), before any kernel is
// compiled.
void use_cache_directory(const std::string& dir) {
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (!fs::is_directory(dir, ec))
        throw std::runtime_error("--cache: cannot create the kernel cache directory '" + dir + "'" +
                                 (ec ? ": " + ec.message() : ""));
    jit::CacheOptions c = jit::cache_options();
    c.enabled = true;
    c.directory = dir;
    jit::set_cache_options(c);
}

// Creates the folder that will hold `file`, or throws a clear message.
void ensure_parent(const std::string& file) {
    const fs::path dir = fs::path(file).parent_path();
    if (dir.empty()) return;
    std::error_code ec;
    if (fs::is_directory(dir, ec)) return;
    if (fs::exists(dir, ec))
        throw std::runtime_error("output folder '" + dir.string() + "' exists and is not a directory");
    fs::create_directories(dir, ec);
    if (ec || !fs::is_directory(dir))
        throw std::runtime_error("cannot create output folder '" + dir.string() + "': " + ec.message());
}

std::string format_duration(double s) {
    char buf[32];
    if (!std::isfinite(s) || s < 0) return "--:--";
    const long t = long(s + 0.5);
    if (t >= 3600) std::snprintf(buf, sizeof buf, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
    else std::snprintf(buf, sizeof buf, "%02ld:%02ld", t / 60, t % 60);
    return buf;
}

void draw_bar(int done, int total, double fps, double eta_s) {
    constexpr int width = 30;
    const int filled = total ? int(double(done) / total * width) : width;
    std::string bar(size_t(filled), '#');
    bar.append(size_t(width - filled), '-');
    std::printf("\r\033[K[%s] %d/%d  %.2f frames/s  ETA %s", bar.c_str(), done, total, fps,
                format_duration(eta_s).c_str());
    std::fflush(stdout);
}

using clock_type = std::chrono::steady_clock;
double seconds_since(clock_type::time_point t) { return std::chrono::duration<double>(clock_type::now() - t).count(); }

// --save-shaders / --load-shaders: the scene's shaders to and from shader files. A loaded shader's
// names bind to the objects the scene's own shader of that place uses (the showcase holds several
// objects of one name, one per model).
void exchange_shaders(examples::Scene& scene, const Options& o) {
    if (o.save_shaders.empty() && o.load_shaders.empty()) return;
    int k = 0;
    for (SmShader* s : scene.shaders()) {
        const std::string file = output_name(o) + "." + std::to_string(k++) + ".smsh";
        if (!o.save_shaders.empty()) {
            fs::create_directories(o.save_shaders);
            s->save((fs::path(o.save_shaders) / file).string());
        }
        if (!o.load_shaders.empty()) {
            try {
                *s = SmShader::load((fs::path(o.load_shaders) / file).string(), SmBindings::of(*s));
            } catch (const Error& e) {
                throw UsageError(e.what());  // a bad input file, as a bad option is
            }
        }
    }
    if (!o.save_shaders.empty() && !o.quiet)
        std::printf("smash-render: %d shader file(s) in %s\n", k, o.save_shaders.c_str());
}

// A camera lookAt cannot orient: the view matrix would be NaN, and the shaders' inverse(modelview)
// singular, which says nothing about the command line. Planes out of order clip everything.
void check_camera(const examples::Camera& c) {
    if (!(c.near_plane < c.far_plane))
        throw UsageError("the camera's near plane (" + format_number(c.near_plane) + ") is not before its far plane (" +
                         format_number(c.far_plane) + "); give --near N --far F with 0 < N < F");
    const glm::vec3 f = c.target - c.eye;
    if (glm::length(f) == 0)
        throw UsageError("the camera's eye and target are the same point (" + format_vec3(c.eye) +
                         "); move one (--eye, --target)");
    // The sine of the angle between the view direction and the up axis, in single precision
    // as glm::lookAt computes it: below ~1e-6 its cross product is zero or noise.
    const float sine = glm::length(glm::cross(glm::normalize(f), glm::normalize(c.up)));
    if (!(sine > 1e-6f))
        throw UsageError("the camera looks straight along its up axis (" + format_vec3(c.up) + "): the eye " +
                         format_vec3(c.eye) + " is directly " + (glm::dot(f, c.up) < 0 ? "above" : "below") +
                         " the target " + format_vec3(c.target) +
                         ", so no direction is up in the image; move --eye or --target sideways");
}

// The run's last line, which smash-farm reads: which frames, what became of them, and where the
// kernels came from.
void print_summary(const Options& o, const std::vector<int>& frames, int rendered, int kept) {
    const jit::CacheStats c = jit::cache_stats();
    std::string who;
    if (o.task) who = "task " + std::to_string(o.task->index) + "/" + std::to_string(o.task->count) + ", ";
    const int first = o.range ? o.range->first : o.frame_start,
              last = o.range ? o.range->last : o.frame_start + o.frames - 1;
    std::string cache = c.disabled.empty() ? "cache " + c.directory : "disk cache off: " + c.disabled;
    std::printf("smash-render: %sframes %s of %d-%d: %d rendered, %d kept; kernels: %zu compiled, %zu loaded from "
                "disk, %zu reused in process (%s)\n",
                who.c_str(), format_frames(frames).c_str(), first, last, rendered, kept, c.misses, c.disk_hits, c.hits,
                cache.c_str());
    std::fflush(stdout);
}

int run(const Options& o) {
    if (!o.cache.empty()) use_cache_directory(o.cache);      // before the scene compiles anything
    std::unique_ptr<examples::Scene> scene = make_scene(o);  // before any output exists
    const std::vector<std::string> paths = output_paths(o);
    ensure_parent(paths.front());  // every frame shares the folder
    const std::vector<int> frames = selected_frames(o);

    pipeline::ContextOptions co;
    co.width = o.width, co.height = o.height, co.threads = o.threads, co.samples = o.samples;
    pipeline::Context ctx(co);
    examples::View view;
    view.width = o.width, view.height = o.height;
    view.camera = scene->default_camera();
    if (o.eye) view.camera.eye = *o.eye;
    if (o.target) view.camera.target = *o.target;
    if (o.fov) view.camera.fov_y_degrees = *o.fov;
    if (o.near_plane) view.camera.near_plane = *o.near_plane;
    if (o.far_plane) view.camera.far_plane = *o.far_plane;
    check_camera(view.camera);
    exchange_shaders(*scene, o);
    scene->bind(ctx);

    const bool tty = isatty(STDOUT_FILENO) != 0;
    std::string share;
    if (o.task)
        share = ", task " + std::to_string(o.task->index) + "/" + std::to_string(o.task->count) +
                (o.task->source == "--task" ? "" : " (" + o.task->source + ")");
    if (!o.quiet)
        std::printf("smash-render: scene %s, %dx%d%s, %zu of %d frame(s) (%s)%s, %d thread(s), tier %s\n",
                    o.scene.c_str(), o.width, o.height,
                    o.samples > 1 ? (" " + std::to_string(o.samples) + "x MSAA").c_str() : "", frames.size(), o.frames,
                    format_frames(frames).c_str(), share.c_str(), ctx.threads(),
                    o.tier == ir::Tier::Fast ? "fast" : "accurate");
    std::fflush(stdout);

    // --resume: the frames already there, whole and from these options, are kept.
    std::vector<int> todo;
    int kept = 0;
    for (int k : frames) {
        const double t = frame_time(o, k);
        const std::string& path = paths[size_t(k - o.frame_start)];
        const std::string problem =
            o.resume ? resume_problem(o, path, frame_attributes(o, view.camera, k, t)) : "missing";
        if (problem.empty()) {
            ++kept;
            if (!o.quiet) std::printf("frame %d: kept (resume): %s\n", k, path.c_str());
        } else {
            if (problem != "missing" && !o.quiet)
                std::printf("frame %d: rendering again (resume): %s\n", k, problem.c_str());
            todo.push_back(k);
        }
    }
    if (o.resume && !o.quiet) {
        std::printf("smash-render: resume: %d of %zu frame(s) kept, %zu to render\n", kept, frames.size(), todo.size());
        std::fflush(stdout);
    }

    const pipeline::ExrOptions header = exr_header(o);
    const auto start = clock_type::now();
    double render_s = 0, first_s = 0;
    int done = 0, empty = 0;
    uint64_t loop_limited = 0;
    for (int k : todo) {
        if (g_interrupted) break;
        const double t = frame_time(o, k);
        view.t = t;
        scene->prepare(view);
        ctx.reset_stats();
        ctx.reset_timings();
        const auto f0 = clock_type::now();
        scene->frame(ctx);  // the first frame also JIT-compiles the kernels
        const double ms = seconds_since(f0) * 1e3;
        render_s += ms / 1e3;

        pipeline::ExrOptions exr = header;
        // No thread count: frames are the same bit for bit for any, so a farm's nodes write the
        // same bytes.
        char extra[160];
        std::snprintf(extra, sizeof extra, " %dx%d tier=%s frame=%d t=%.9g depth=less cull=off", o.width, o.height,
                      o.tier == ir::Tier::Fast ? "fast" : "accurate", k, t);
        exr.description = scene->description() + extra + "; smash-render " + version();
        exr.attributes = frame_attributes(o, view.camera, k, t);
        exr.camera = exr_camera(view.camera, o.width, o.height);
        const std::string& path = paths[size_t(k - o.frame_start)];
        ctx.write_exr(path, exr);
        std::string preview;
        if (o.preview) {
            preview = path.substr(0, path.size() - 4) + ".png";
            pipeline::write_png_preview(preview, ctx.framebuffer(), o.exposure, o.tonemap);
        }
        ++done;

        const pipeline::Stats& s = ctx.stats();
        const unsigned long long skipped_vs = s.vertex_words_skipped, skipped_interp = s.interpolations_skipped;
        // A frame that covers no pixel is written (it is what the camera saw) but never silently.
        if (s.triangles_in > 0 && s.fragments_covered == 0) {
            ++empty;
            std::fflush(stdout);
            std::fprintf(stderr,
                         "smash-render: warning: frame %d is empty: the camera (eye %s, target %s, fov %s) sees "
                         "none of the %llu triangles (%llu off-screen, %llu culled, %llu zero-area, %llu covering no "
                         "pixel centre); check --eye, --target, --fov, --near and --far\n",
                         k, format_vec3(view.camera.eye).c_str(), format_vec3(view.camera.target).c_str(),
                         format_number(view.camera.fov_y_degrees).c_str(), (unsigned long long)s.triangles_in,
                         (unsigned long long)s.triangles_offscreen, (unsigned long long)s.triangles_culled,
                         (unsigned long long)s.triangles_zero_area, (unsigned long long)s.triangles_no_samples);
        }
        // Lanes a shader loop stopped at its iteration limit hold what the loop had then.
        if (s.lanes_loop_limited > 0 && loop_limited == 0) {
            std::fflush(stdout);
            std::fprintf(stderr,
                         "smash-render: warning: frame %d: %llu vertices or fragments stopped at a shader loop's "
                         "iteration limit; their values are what the loop held then\n",
                         k, (unsigned long long)s.lanes_loop_limited);
        }
        loop_limited += s.lanes_loop_limited;
        if (done == 1) first_s = seconds_since(start);
        if (o.quiet) continue;
        char head[96];
        std::snprintf(head, sizeof head, "frame %d t=%.4g: %.2f ms -> ", k, t, ms);
        std::string line = head + path + (preview.empty() ? "" : " + " + preview);
        if (o.stats) {
            char detail[1024];
            std::snprintf(detail, sizeof detail,
                          "\n  triangles %llu (binned %llu, off-screen %llu, culled %llu, "
                          "zero-area %llu, no samples %llu), "
                          "fragments shaded %llu of %llu covered; skipped: %llu hidden triangle tiles, early-z %llu "
                          "fragments, overdrawn %llu, %llu empty tiles, "
                          "%llu tile clears, %llu vertex words, %llu interpolations; "
                          "%llu lanes stopped at a loop limit",
                          (unsigned long long)s.triangles_in, (unsigned long long)s.triangles_binned,
                          (unsigned long long)s.triangles_offscreen, (unsigned long long)s.triangles_culled,
                          (unsigned long long)s.triangles_zero_area, (unsigned long long)s.triangles_no_samples,
                          (unsigned long long)s.fragments_shaded, (unsigned long long)s.fragments_covered,
                          (unsigned long long)s.triangles_hidden, (unsigned long long)s.fragments_early_z_rejected,
                          (unsigned long long)s.fragments_overdrawn, (unsigned long long)s.tiles_empty,
                          (unsigned long long)s.tile_clears_skipped, skipped_vs, skipped_interp,
                          (unsigned long long)s.lanes_loop_limited);
            line += detail;
            // Where the frame's draws spent their time, and what their threads waited.
            const pipeline::PhaseTimes& pt = ctx.timings();
            line += "\n  ms:";
            for (int p = 0; p < pipeline::PhaseTimes::phases; ++p) {
                std::snprintf(detail, sizeof detail, " %s %.2f (threads waited %.2f)", pipeline::PhaseTimes::names[p],
                              pt.wall_ms[p], ctx.threads() * pt.wall_ms[p] - pt.busy_ms[p]);
                line += detail;
            }
        }
        // The rate and ETA leave out the first frame, which also compiled the kernels.
        const double after_first = seconds_since(start) - first_s;
        const double fps = done > 1 && after_first > 0 ? (done - 1) / after_first : 0;
        const double eta = fps > 0 ? double(todo.size() - size_t(done)) / fps : -1;
        if (tty) {
            std::printf("\r\033[K%s\n", line.c_str());
            draw_bar(done, int(todo.size()), fps, eta);
        } else {
            std::printf("%s\n", line.c_str());
            std::fflush(stdout);
        }
    }
    if (tty && !o.quiet) std::printf("\n");
    const double total = seconds_since(start);
    if (!o.quiet)
        std::printf("%d of %zu frame(s) in %.2f s (%.2f ms/frame rendering, %.2f frames/s overall)\n", done,
                    todo.size(), total, done ? render_s * 1e3 / done : 0.0, done && total > 0 ? done / total : 0.0);
    if (empty > 0 || loop_limited > 0) {
        std::fflush(stdout);
        std::fprintf(stderr, "smash-render: warning: %d of %d frame(s) empty, %llu lanes stopped at a loop limit\n",
                     empty, done, (unsigned long long)loop_limited);
    }
    if (o.stats) std::printf("%s\n", jit::cache_summary().c_str());
    print_summary(o, frames, done, kept);
    if (g_interrupted && size_t(done) < todo.size()) {
        std::printf("interrupted: stopped after %d frame(s); finished frames kept\n", done);
        return 130;
    }
    return 0;
}

}  // namespace

int main(int argc, char** argv) {
    Options o;
    std::string help;
    try {
        o = parse(argc, argv, &help);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "smash-render: %s\nRun with --help for the options.\n", e.what());
        return 2;
    }
    if (o.help) {
        std::fputs(help.c_str(), stdout);
        return 0;
    }
    if (o.version) {
        std::printf("smash-render %s\n", version());
        return 0;
    }
    if (o.list) {
        for (const SceneInfo& s : scene_list()) std::printf("%-8s %s\n", s.name, s.summary);
        return 0;
    }
    std::signal(SIGINT, on_sigint);
    // A file size limit makes a write fail (and the frame's error say so) instead of killing us.
    std::signal(SIGXFSZ, SIG_IGN);
    try {
        return run(o);
    } catch (const UsageError& e) {
        std::fprintf(stderr, "smash-render: %s\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fflush(stdout);
        std::fprintf(stderr, "\nsmash-render: %s\n", e.what());
        return 1;
    }
}
