// smash-farm's parts: the farm's state on disk (spec, submissions, task status files), the two
// executors (Slurm's job arrays, local processes), the task wrapper that runs inside a job, and
// the final check of the frames. Everything lives in OUT/.smash-farm/ beside the frames, on the
// file system the nodes share.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace smash::farm {

// A bad command line: message to stderr, exit code 2.
struct UsageError : std::runtime_error {
    using std::runtime_error::runtime_error;
};
// Anything else that stops smash-farm (a failed sbatch, an unreadable state file): exit code 1.
struct FarmError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

// What `submit` was asked for, kept in OUT/.smash-farm/farm.conf so that `wait`, `status` and the
// tasks read the same thing.
struct Spec {
    std::string scene;  // as smash-render takes it (a scene name or an asset file's path)
    std::string name;   // the frames' file name stem: the scene, or the asset file's stem
    int frames = 0, tasks = 0;
    int width = 1920, height = 1080;  // what the frames must measure (smash-render's defaults)
    int cpus = 1;                     // CPUs per task (sbatch --cpus-per-task, smash-render --threads)
    int retries = 2;                  // resubmissions of a failed or lost task, at most
    int parallel = 0;                 // --local: tasks at once
    bool local = false;
    bool resume = false;  // attempt 0 keeps the frames already there too (smash-render --resume)
    std::string out;      // absolute
    std::string cache;    // absolute: the shared kernel cache directory
    std::string render;   // absolute path of smash-render
    std::string partition, time_limit;
    std::vector<std::string> render_args;  // after --, as given
};

std::string state_dir(const std::string& out);  // OUT/.smash-farm
std::string log_path(const std::string& out, int task, int attempt);
std::string status_path(const std::string& out, int task, int attempt);
std::string frame_path(const Spec& spec, int frame);

void write_spec(const Spec& spec);
Spec read_spec(const std::string& out);  // throws FarmError when OUT holds no farm

// The frames of task `task` of `tasks` (strided, as smash-render --task takes them).
std::vector<int> task_frames(const Spec& spec, int task);
// "0-11", "1-9:4", "2,3,7", "none".
std::string format_list(const std::vector<int>& v);

// One submission: a Slurm job array (or a batch of local processes) running `tasks` as attempt
// `attempt` (0 the first, then one more per resubmission).
struct Submission {
    std::string job;  // Slurm's job id, or "local"
    int attempt = 0;
    std::vector<int> tasks;
    double submitted = 0;  // Unix time
};
void append_submission(const std::string& out, const Submission& s);
std::vector<Submission> read_submissions(const std::string& out);

// What a task attempt left in its status file (written by `smash-farm task` when smash-render
// exits; a task killed before that leaves none).
struct TaskStatus {
    int rc = -1;                // smash-render's exit status (128 + N: killed by signal N)
    std::string node;           // SLURMD_NODENAME, or the host name
    std::string job;            // SLURM_JOB_ID (or "local")
    double start = 0, end = 0;  // Unix time
    int rendered = 0, kept = 0;
    long compiled = -1, loaded = -1, reused = -1;  // kernels, from smash-render's summary line (-1: none)
    std::string error;                             // smash-render's last error line on stderr
};
void write_status(const std::string& out, int task, int attempt, const TaskStatus& s);
std::optional<TaskStatus> read_status(const std::string& out, int task, int attempt);

// An executed command's exit status and what it printed (stdout and stderr together).
struct CommandResult {
    int rc = -1;
    std::string output;
};
CommandResult run_command(const std::vector<std::string>& argv);
std::string shell_quote(const std::string& s);
double unix_now();
std::string self_path();  // this executable's absolute path

// Starts attempts of tasks and says how each stands. state() answers "PENDING", "RUNNING" (and
// Slurm's other live states) while it may still run, or a final state ("COMPLETED", "FAILED",
// "CANCELLED", "TIMEOUT", "NODE_FAIL", ..., "UNKNOWN" when nobody knows it any more).
class Executor {
public:
    virtual ~Executor() = default;
    virtual Submission submit(const Spec& spec, const std::vector<int>& tasks, int attempt) = 0;
    virtual void poll(const std::vector<Submission>& submissions) = 0;  // refresh before state()
    virtual std::string state(const Submission& s, int task) = 0;
    virtual std::string node(const Submission& s, int task) = 0;  // "" when not known
};
bool is_live_state(const std::string& state);
std::unique_ptr<Executor> make_slurm_executor();
std::unique_ptr<Executor> make_local_executor(int parallel);

// `smash-farm task OUT ATTEMPT [TASK]`: runs task TASK (default: SLURM_ARRAY_TASK_ID) of the
// farm in OUT as attempt ATTEMPT and writes its status file. Returns smash-render's exit status.
int run_task(const std::string& out, int attempt, std::optional<int> task);

// The end: every frame read back and checked (size, header), a summary. Returns the exit status
// (0 all frames there, 1 some missing or bad, listed).
struct Outcome {
    std::map<int, int> attempts;          // task -> attempts started
    std::map<int, std::string> given_up;  // task -> why it was not retried
    double first_submitted = 0;
};
int verify_and_report(const Spec& spec, const Outcome& outcome);

}  // namespace smash::farm
