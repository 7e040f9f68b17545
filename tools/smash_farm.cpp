// smash-farm submit|wait|status: renders a sequence as a Slurm job array (or as local processes),
// follows it, resubmits failed and lost tasks, and checks every frame at the end. The farm's state
// (its spec, submissions, task logs and status files) lives in OUT/.smash-farm/ beside the frames,
// on the file system the nodes share.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <smash/version.hpp>
#include <thread>

#include "farm/farm.hpp"

namespace {

using namespace smash::farm;
namespace fs = std::filesystem;

void usage(FILE* f) {
    std::fprintf(
        f,
        "usage: smash-farm submit SCENE --frames N [--tasks M] [--out DIR] [--partition P] [--time T]\n"
        "                         [--cpus-per-task C] [--retries R] [--cache DIR] [--wait] [--resume]\n"
        "                         [--local [--parallel K]] [--render PATH] [-- smash-render options]\n"
        "       smash-farm wait [--out] DIR\n"
        "       smash-farm status [--out] DIR\n"
        "       smash-farm --version | --help\n"
        "\n"
        "Renders frames 0 .. N-1 of SCENE (a smash-render scene or asset file) as M tasks: an sbatch --array\n"
        "job of M elements, task I rendering every M-th frame from frame I (smash-render --task I/M: strided,\n"
        "so tasks share expensive stretches of a shot and finish together).\n"
        "  submit   writes DIR/.smash-farm/ (spec, job script, logs, status) and submits the array; with --wait\n"
        "           (always with --local) it then does what wait does\n"
        "  wait     follows the farm through squeue (sacct once the controller forgets a job): a task that\n"
        "           fails or is lost (cancelled, killed, node down, time limit) is resubmitted, up to R times,\n"
        "           rendering only the frames it had not finished (smash-render --resume); a task that\n"
        "           smash-render refuses (bad scene or options, exit 2) is not retried. Then it reads every\n"
        "           frame back (whole EXR, the expected size, a header of this scene, frame and smash version)\n"
        "           and prints a summary: frames, tasks, resubmissions, nodes, times, kernels per task\n"
        "  status   one look: each task's latest attempt and state, and the frames there so far\n"
        "options:\n"
        "  --frames N          frames in the sequence (required)\n"
        "  --tasks M           tasks (job array elements), at most N (default 1)\n"
        "  --out DIR           where the frames go, SCENE_0000.exr ...; on a file system every node sees\n"
        "                      (default: out/SCENE)\n"
        "  --partition P       sbatch --partition\n"
        "  --time T            sbatch --time, each task's time limit (a task past it is lost and resubmitted)\n"
        "  --cpus-per-task C   sbatch --cpus-per-task and smash-render --threads (default 1)\n"
        "  --retries R         resubmissions of each task at most (default 2)\n"
        "  --cache DIR         the kernel cache every task shares (default DIR/.smash-farm/kernels): the first\n"
        "                      task on each CPU model compiles, later ones load\n"
        "  --resume            keep the frames already in DIR that smash-render --resume would keep (after\n"
        "                      an interrupted or failed farm); retries always resume\n"
        "  --local             run the tasks as local processes instead of through Slurm\n"
        "  --parallel K        --local: tasks at once (default: CPUs / C)\n"
        "  --render PATH       smash-render to run (default: beside smash-farm, else on PATH)\n"
        "  -- ...              the rest goes to smash-render (--width, --height, --tier, --eye, ...)\n"
        "Exit status: 0 every frame verified, 1 frames missing or bad (listed) or Slurm failed, 2 bad command line.\n");
}

int parse_count(const std::string& flag, const std::string& v, int lo, int hi) {
    char* end = nullptr;
    errno = 0;
    const long x = std::strtol(v.c_str(), &end, 10);
    if (v.empty() || *end || errno == ERANGE) throw UsageError(flag + ": '" + v + "' is not an integer");
    if (x < lo || x > hi)
        throw UsageError(flag + ": " + v + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
    return int(x);
}

std::string absolute(const std::string& p) { return fs::absolute(fs::path(p)).lexically_normal().string(); }

bool is_asset(const std::string& scene) {
    const std::string ext = fs::path(scene).extension().string();
    return ext == ".gltf" || ext == ".glb" || ext == ".obj";
}

std::string find_render(const std::string& given) {
    auto usable = [](const fs::path& p) { return ::access(p.c_str(), X_OK) == 0 && fs::is_regular_file(p); };
    if (!given.empty()) {
        if (!usable(given)) throw UsageError("--render: '" + given + "' is not an executable file");
        return absolute(given);
    }
    if (const char* env = std::getenv("SMASH_RENDER"); env && *env) {
        if (!usable(env)) throw UsageError("SMASH_RENDER: '" + std::string(env) + "' is not an executable file");
        return absolute(env);
    }
    const fs::path dir = fs::path(self_path()).parent_path();
    for (const fs::path& p : {dir / "smash-render", dir / ".." / "examples" / "smash-render"})
        if (usable(p)) return fs::canonical(p).string();
    if (const char* path = std::getenv("PATH"))
        for (std::string rest = path; !rest.empty();) {
            const size_t colon = rest.find(':');
            const fs::path p = fs::path(rest.substr(0, colon)) / "smash-render";
            if (usable(p)) return absolute(p.string());
            rest = colon == std::string::npos ? "" : rest.substr(colon + 1);
        }
    throw UsageError("cannot find smash-render (beside smash-farm or on PATH); give --render PATH");
}

// The smash-render options after --: the ones the farm sets itself are refused, the image size is
// read for the final check.
void check_render_args(Spec& spec) {
    static const char* owned[] = {"--out",  "--frames", "--frame-range", "--frame-start", "--task", "--resume",
                                  "--cache", "--list",  "--help",        "--version"};
    const auto& a = spec.render_args;
    for (size_t i = 0; i < a.size(); ++i) {
        const std::string name = a[i].substr(0, a[i].find('='));
        for (const char* o : owned)
            if (name == o)
                throw UsageError("'" + name + "' after -- is smash-farm's to set (" +
                                 (name == "--cache" ? std::string("give --cache before --")
                                  : name == "--out"         ? std::string("give --out before --")
                                  : name == "--frame-start" ? std::string("a farm's frames are numbered from 0")
                                                            : std::string("the farm passes it to each task")) +
                                 ")");
        for (const char* dim : {"--width", "--height"}) {
            if (name != dim) continue;
            const bool inline_value = a[i].find('=') != std::string::npos;
            if (!inline_value && i + 1 >= a.size()) throw UsageError(std::string(dim) + " after -- needs a value");
            const std::string v = inline_value ? a[i].substr(a[i].find('=') + 1) : a[i + 1];
            (std::string(dim) == "--width" ? spec.width : spec.height) = parse_count(dim, v, 1, 16384);
        }
    }
}

Spec parse_submit(int argc, char** argv, int i, bool& wait) {
    Spec s;
    std::string out, render, cache;
    bool frames_given = false;
    for (; i < argc; ++i) {
        std::string arg = argv[i], value;
        bool has_value = false;
        if (arg == "--") {
            for (++i; i < argc; ++i) s.render_args.push_back(argv[i]);
            break;
        }
        if (arg.rfind("--", 0) == 0 && arg.find('=') != std::string::npos)
            value = arg.substr(arg.find('=') + 1), arg = arg.substr(0, arg.find('=')), has_value = true;
        auto need = [&]() -> std::string {
            if (has_value) return value;
            if (i + 1 >= argc) throw UsageError(arg + " needs a value");
            return argv[++i];
        };
        if (arg == "--frames")
            s.frames = parse_count(arg, need(), 1, 1000000), frames_given = true;
        else if (arg == "--tasks")
            s.tasks = parse_count(arg, need(), 1, 100000);
        else if (arg == "--out")
            out = need();
        else if (arg == "--partition")
            s.partition = need();
        else if (arg == "--time")
            s.time_limit = need();
        else if (arg == "--cpus-per-task")
            s.cpus = parse_count(arg, need(), 1, 4096);
        else if (arg == "--retries")
            s.retries = parse_count(arg, need(), 0, 100);
        else if (arg == "--cache")
            cache = need();
        else if (arg == "--parallel")
            s.parallel = parse_count(arg, need(), 1, 4096);
        else if (arg == "--render")
            render = need();
        else if (arg == "--local")
            s.local = true;
        else if (arg == "--wait")
            wait = true;
        else if (arg == "--resume")
            s.resume = true;
        else if (arg.size() > 1 && arg[0] == '-')
            throw UsageError("submit: unknown option '" + arg + "'");
        else if (s.scene.empty())
            s.scene = arg;
        else
            throw UsageError("submit: more than one scene given ('" + s.scene + "' and '" + arg + "')");
    }
    if (s.scene.empty()) throw UsageError("submit: no scene given (smash-render --list names them)");
    if (!frames_given) throw UsageError("submit: --frames N is required");
    if (s.tasks == 0) s.tasks = 1;
    if (s.tasks > s.frames)
        throw UsageError("--tasks " + std::to_string(s.tasks) + " is more than the " + std::to_string(s.frames) +
                         " frame(s): some tasks would have nothing to render");
    if (s.parallel && !s.local) throw UsageError("--parallel is for --local runs; Slurm decides how many run at once");
    for (const std::string* v : {&out, &cache, &s.partition, &s.time_limit})
        if (v->find('\n') != std::string::npos) throw UsageError("a value holds a line break");
    for (const std::string& a : s.render_args)
        if (a.find('\n') != std::string::npos) throw UsageError("a smash-render option holds a line break");
    s.name = is_asset(s.scene) ? fs::path(s.scene).stem().string() : s.scene;
    if (is_asset(s.scene)) s.scene = absolute(s.scene);  // the tasks may start elsewhere
    s.out = absolute(out.empty() ? "out/" + s.name : out);
    s.cache = absolute(cache.empty() ? state_dir(s.out) + "/kernels" : cache);
    s.render = find_render(render);
    check_render_args(s);
    if (s.local && s.parallel == 0) s.parallel = std::max(1, int(std::thread::hardware_concurrency()) / s.cpus);
    return s;
}

// Follows the farm until no task can run any more, resubmitting failed and lost ones, then checks
// the frames.
int follow(const Spec& spec, Executor& exec, std::vector<Submission> subs) {
    Outcome outcome;
    std::map<int, Submission> latest;  // task -> its latest attempt's submission
    for (const Submission& s : subs) {
        for (int t : s.tasks) latest[t] = s;
        outcome.first_submitted =
            outcome.first_submitted == 0 ? s.submitted : std::min(outcome.first_submitted, s.submitted);
    }
    for (const auto& [t, s] : latest) outcome.attempts[t] = s.attempt + 1;
    std::map<int, bool> finished;
    std::map<int, int> gone_polls;  // polls a task has been over without a status file
    std::map<int, std::string> last_state;
    for (;;) {
        exec.poll(subs);
        std::map<int, std::vector<int>> retry;  // attempt -> tasks
        int live = 0;
        for (auto& [t, s] : latest) {
            if (finished[t]) continue;
            std::string failure;
            if (const auto st = read_status(spec.out, t, s.attempt)) {
                if (st->rc == 0) {
                    finished[t] = true;
                    std::printf(
                        "smash-farm: task %d done on %s: %d rendered, %d kept, kernels %ld compiled, %ld "
                        "loaded (%.2f s)\n",
                        t, st->node.c_str(), st->rendered, st->kept, st->compiled, st->loaded, st->end - st->start);
                    continue;
                }
                if (st->rc == 2) {  // smash-render refused its command line: the same every time
                    finished[t] = true;
                    outcome.given_up[t] = st->error + " (smash-render exit 2: not retried)";
                    continue;
                }
                failure = "exit " + std::to_string(st->rc) + (st->error.empty() ? "" : ": " + st->error);
            } else {
                const std::string state = exec.state(s, t);
                if (state != last_state[t]) {
                    const std::string node = state == "PENDING" ? "" : exec.node(s, t);
                    std::printf("smash-farm: task %d attempt %d: %s%s\n", t, s.attempt, state.c_str(),
                                node.empty() ? "" : (" on " + node).c_str());
                    last_state[t] = state;
                }
                // A final state with no status file: killed, cancelled or lost. Looked at twice,
                // for a status file the shared file system shows late.
                if (is_live_state(state) || ++gone_polls[t] < 2) {
                    ++live;
                    continue;
                }
                failure = state + " with no status file (killed, cancelled or lost)";
            }
            gone_polls[t] = 0;
            if (s.attempt < spec.retries) {
                std::printf("smash-farm: task %d attempt %d failed (%s): resubmitting (%d of %d retries)\n", t,
                            s.attempt, failure.c_str(), s.attempt + 1, spec.retries);
                retry[s.attempt + 1].push_back(t);
            } else {
                finished[t] = true;
                outcome.given_up[t] = failure + " (after " + std::to_string(spec.retries) + " retries)";
            }
        }
        for (const auto& [attempt, tasks] : retry) {
            const Submission s = exec.submit(spec, tasks, attempt);
            append_submission(spec.out, s);
            subs.push_back(s);
            for (int t : tasks) latest[t] = s, outcome.attempts[t] = attempt + 1, last_state[t] = "";
            std::printf("smash-farm: resubmitted task(s) %s as %s\n", format_list(tasks).c_str(), s.job.c_str());
            live += int(tasks.size());
        }
        std::fflush(stdout);
        if (live == 0) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
    }
    return verify_and_report(spec, outcome);
}

// One farm followed at a time: a second `wait` would resubmit the same tasks.
void lock_farm(const std::string& out) {
    const std::string path = state_dir(out) + "/lock";
    const int fd = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw FarmError("cannot open '" + path + "': " + std::strerror(errno));
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0)
        throw FarmError("another smash-farm follows the farm in " + out + " (it holds " + path + ")");
    // Held until this process exits.
}

std::string farm_dir(int argc, char** argv, int i, const char* command) {
    std::string dir;
    for (; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--out" && i + 1 < argc)
            dir = argv[++i];
        else if (a.rfind("--out=", 0) == 0)
            dir = a.substr(6);
        else if (a[0] != '-' && dir.empty())
            dir = a;
        else
            throw UsageError(std::string(command) + ": unexpected argument '" + a + "'");
    }
    if (dir.empty()) throw UsageError(std::string(command) + ": give the farm's output directory");
    return absolute(dir);
}

int status(const std::string& out) {
    const Spec spec = read_spec(out);
    const std::vector<Submission> subs = read_submissions(out);
    std::unique_ptr<Executor> exec = make_slurm_executor();
    if (!spec.local) exec->poll(subs);
    std::map<int, Submission> latest;
    for (const Submission& s : subs)
        for (int t : s.tasks) latest[t] = s;
    int present = 0;
    std::error_code ec;
    for (int f = 0; f < spec.frames; ++f) present += fs::exists(frame_path(spec, f), ec);
    std::printf("smash-farm: %s, %d frame(s) in %d task(s) -> %s: %d frame file(s) there\n", spec.scene.c_str(),
                spec.frames, spec.tasks, out.c_str(), present);
    for (int t = 0; t < spec.tasks; ++t) {
        const auto it = latest.find(t);
        if (it == latest.end()) {
            std::printf("  task %d: not submitted\n", t);
            continue;
        }
        const Submission& s = it->second;
        std::string state = spec.local ? "local" : exec->state(s, t);
        if (const auto st = read_status(out, t, s.attempt))
            state = "exit " + std::to_string(st->rc) + " on " + st->node + (st->error.empty() ? "" : ": " + st->error);
        std::printf("  task %d (frames %s): attempt %d, job %s: %s\n", t, format_list(task_frames(spec, t)).c_str(),
                    s.attempt, s.job.c_str(), state.c_str());
    }
    return 0;
}

int submit(Spec spec, bool wait) {
    write_spec(spec);
    lock_farm(spec.out);
    std::vector<int> all;
    for (int t = 0; t < spec.tasks; ++t) all.push_back(t);
    std::unique_ptr<Executor> exec = spec.local ? make_local_executor(spec.parallel) : make_slurm_executor();
    const Submission s = exec->submit(spec, all, 0);
    append_submission(spec.out, s);
    std::printf(
        "smash-farm: %s, frames 0-%d in %d task(s) -> %s (%s, kernel cache %s)\n", spec.scene.c_str(), spec.frames - 1,
        spec.tasks, spec.out.c_str(),
        spec.local ? ("local, " + std::to_string(spec.parallel) + " at once").c_str() : ("Slurm job " + s.job).c_str(),
        spec.cache.c_str());
    std::fflush(stdout);
    if (!spec.local && !wait) {
        std::printf("smash-farm: follow it with: smash-farm wait %s\n", shell_quote(spec.out).c_str());
        return 0;
    }
    return follow(spec, *exec, {s});
}

}  // namespace

int main(int argc, char** argv) {
    const std::string command = argc > 1 ? argv[1] : "";
    try {
        if (command == "--help" || command == "-h") {
            usage(stdout);
            return 0;
        }
        if (command == "--version") {
            std::printf("smash-farm %s\n", smash::version());
            return 0;
        }
        if (command == "submit") {
            bool wait = false;
            Spec spec = parse_submit(argc, argv, 2, wait);
            return submit(std::move(spec), wait);
        }
        if (command == "wait") {
            const std::string out = farm_dir(argc, argv, 2, "wait");
            const Spec spec = read_spec(out);
            if (spec.local) throw FarmError("the farm in " + out + " ran locally; its smash-farm submit followed it");
            lock_farm(out);
            std::unique_ptr<Executor> exec = make_slurm_executor();
            return follow(spec, *exec, read_submissions(out));
        }
        if (command == "status") return status(farm_dir(argc, argv, 2, "status"));
        if (command == "task") {  // inside a job: smash-farm task OUT ATTEMPT [TASK]
            if (argc < 4 || argc > 5) throw UsageError("task: usage: smash-farm task OUT ATTEMPT [TASK]");
            std::optional<int> task;
            if (argc == 5) task = parse_count("task", argv[4], 0, 1 << 30);
            return run_task(absolute(argv[2]), parse_count("attempt", argv[3], 0, 1000), task);
        }
        throw UsageError(command.empty() ? "no command given" : "unknown command '" + command + "'");
    } catch (const UsageError& e) {
        std::fprintf(stderr, "smash-farm: %s\n(smash-farm --help for usage)\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fflush(stdout);
        std::fprintf(stderr, "smash-farm: %s\n", e.what());
        return 1;
    }
}
