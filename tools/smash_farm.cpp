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
#include <optional>
#include <thread>

#include <CLI/CLI.hpp>
#include <smash/version.hpp>

#include "cli.hpp"
#include "farm/farm.hpp"

namespace {

using namespace smash::farm;
namespace fs = std::filesystem;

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
    static const char* owned[] = {"--out",    "--frames", "--frame-range", "--frame-start", "--task",
                                  "--resume", "--cache",  "--list",        "--help",        "--version"};
    const auto& a = spec.render_args;
    for (size_t i = 0; i < a.size(); ++i) {
        const std::string name = a[i].substr(0, a[i].find('='));
        for (const char* o : owned)
            if (name == o)
                throw UsageError("'" + name + "' after -- is smash-farm's to set (" +
                                 (name == "--cache"         ? std::string("give --cache before --")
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

// The submit command's options into a spec (CLI11 reads them; each value is checked by
// parse_count, naming the option); the spec's render_args are the smash-render options after --.
struct SubmitOptions {
    Spec spec;
    std::string out, render, cache;
    bool frames_given = false, wait = false;
};

void add_submit_options(CLI::App& submit, SubmitOptions& o) {
    Spec& s = o.spec;
    auto count = [&](const std::string& flag, int lo, int hi, int& to, const std::string& what) {
        return submit
            .add_option_function<std::string>(
                flag, [flag, lo, hi, &to](const std::string& v) { to = parse_count(flag, v, lo, hi); }, what)
            ->type_name("N");
    };
    submit.add_option("scene", s.scene, "a smash-render scene or asset file")->type_name("SCENE");
    count("--frames", 1, 1000000, s.frames, "frames in the sequence (required)");
    count("--tasks", 1, 100000, s.tasks, "tasks (job array elements), at most N (default 1)")->type_name("M");
    submit
        .add_option("--out", o.out,
                    "where the frames go, SCENE_0000.exr ...; on a file system every node sees "
                    "(default: out/SCENE)")
        ->type_name("DIR");
    submit.add_option("--partition", s.partition, "sbatch --partition")->type_name("P");
    submit
        .add_option("--time", s.time_limit,
                    "sbatch --time, each task's time limit (a task past it is lost and resubmitted)")
        ->type_name("T");
    count("--cpus-per-task", 1, 4096, s.cpus, "sbatch --cpus-per-task and smash-render --threads (default 1)")
        ->type_name("C");
    count("--retries", 0, 100, s.retries, "resubmissions of each task at most (default 2)")->type_name("R");
    submit
        .add_option("--cache", o.cache,
                    "the kernel cache every task shares (default DIR/.smash-farm/kernels): the "
                    "first task on each CPU model compiles, later ones load")
        ->type_name("DIR");
    submit.add_flag("--resume", s.resume,
                    "keep the frames already in DIR that smash-render --resume would keep (after an interrupted or "
                    "failed farm); retries always resume");
    submit.add_flag("--local", s.local, "run the tasks as local processes instead of through Slurm");
    count("--parallel", 1, 4096, s.parallel, "--local: tasks at once (default: CPUs / C)")->type_name("K");
    submit.add_option("--render", o.render, "smash-render to run (default: beside smash-farm, else on PATH)")
        ->type_name("PATH");
    submit.add_flag("--wait", o.wait, "then follow the farm, as wait does (always with --local)");
}

Spec finish_submit(SubmitOptions& o) {
    Spec& s = o.spec;
    std::string &out = o.out, &render = o.render, &cache = o.cache;
    const bool frames_given = o.frames_given;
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
                    std::printf("smash-farm: task %d done on %s: %d rendered, %d kept, kernels %ld compiled, %ld "
                                "loaded (%.2f s)\n",
                                t, st->node.c_str(), st->rendered, st->kept, st->compiled, st->loaded,
                                st->end - st->start);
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
    // What follows -- goes to smash-render as it is; CLI11 reads what comes before.
    int ours = argc;
    for (int i = 1; i < argc; ++i)
        if (std::string(argv[i]) == "--") {
            ours = i;
            break;
        }
    SubmitOptions submit_options;
    for (int i = ours + 1; i < argc; ++i) submit_options.spec.render_args.push_back(argv[i]);
    bool version = false;
    std::string dir, task_out;
    int attempt = 0;
    std::optional<int> task;
    CLI::App app("Renders frames 0 .. N-1 of SCENE (a smash-render scene or asset file) as M tasks: an sbatch --array "
                 "job of M elements, task I rendering every M-th frame from frame I (smash-render --task I/M: strided, "
                 "so tasks share expensive stretches of a shot and finish together).",
                 "smash-farm");
    app.add_flag("--version", version, "print the version and exit");
    CLI::App* submit_cmd = app.add_subcommand(
        "submit", "writes DIR/.smash-farm/ (spec, job script, logs, status) and submits the array; with --wait (always "
                  "with --local) it then does what wait does. Options after -- go to smash-render (--width, --height, "
                  "--tier, --eye, ...)");
    add_submit_options(*submit_cmd, submit_options);
    CLI::App* wait_cmd = app.add_subcommand(
        "wait", "follows the farm through squeue (sacct once the controller forgets a job): a task that fails or is "
                "lost (cancelled, killed, node down, time limit) is resubmitted, up to R times, rendering only the "
                "frames it had not finished (smash-render --resume); a task that smash-render refuses (bad scene or "
                "options, exit 2) is not retried. Then it reads every frame back (whole EXR, the expected size, a "
                "header of this scene, frame and smash version) and prints a summary: frames, tasks, resubmissions, "
                "nodes, times, kernels per task");
    CLI::App* status_cmd =
        app.add_subcommand("status", "one look: each task's latest attempt and state, and the frames "
                                     "there so far");
    for (CLI::App* c : {wait_cmd, status_cmd}) {
        c->add_option("dir", dir, "the farm's output directory")->type_name("DIR");
        c->add_option("--out", dir, "the same, as an option")->type_name("DIR");
    }
    // Inside a job: smash-farm task OUT ATTEMPT [TASK] (the job script's command; not for users).
    CLI::App* task_cmd = app.add_subcommand("task", "")->group("");
    task_cmd->add_option("out", task_out)->required();
    task_cmd
        ->add_option_function<std::string>("attempt",
                                           [&](const std::string& v) { attempt = parse_count("attempt", v, 0, 1000); })
        ->required();
    task_cmd->add_option_function<std::string>(
        "task", [&](const std::string& v) { task = parse_count("task", v, 0, 1 << 30); });
    app.footer("Exit status: 0 every frame verified, 1 frames missing or bad (listed) or Slurm failed, 2 bad command "
               "line.");
    smash::tools::format_help(app, 22);
    smash::tools::format_help(*submit_cmd, 22);
    try {
        try {
            app.parse(ours, argv);
        } catch (const CLI::CallForHelp&) {
            std::fputs(app.help("", CLI::AppFormatMode::All).c_str(), stdout);
            return 0;
        } catch (const CLI::ParseError& e) {
            throw UsageError(e.what());
        }
        if (version) {
            std::printf("smash-farm %s\n", smash::version());
            return 0;
        }
        if (app.get_subcommands().empty()) throw UsageError("no command given (submit, wait or status)");
        if (ours < argc && !submit_cmd->parsed())
            throw UsageError("only submit passes options to smash-render after --");
        if (submit_cmd->parsed()) {
            submit_options.frames_given = submit_cmd->count("--frames") > 0;
            Spec spec = finish_submit(submit_options);
            return submit(std::move(spec), submit_options.wait);
        }
        if (task_cmd->parsed()) return run_task(absolute(task_out), attempt, task);
        const char* command = wait_cmd->parsed() ? "wait" : "status";
        if (dir.empty()) throw UsageError(std::string(command) + ": give the farm's output directory");
        const std::string out = absolute(dir);
        if (status_cmd->parsed()) return status(out);
        const Spec spec = read_spec(out);
        if (spec.local) throw FarmError("the farm in " + out + " ran locally; its smash-farm submit followed it");
        lock_farm(out);
        std::unique_ptr<Executor> exec = make_slurm_executor();
        return follow(spec, *exec, read_submissions(out));
    } catch (const UsageError& e) {
        std::fprintf(stderr, "smash-farm: %s\n(smash-farm --help for usage)\n", e.what());
        return 2;
    } catch (const std::exception& e) {
        std::fflush(stdout);
        std::fprintf(stderr, "smash-farm: %s\n", e.what());
        return 1;
    }
}
