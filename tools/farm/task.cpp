// `smash-farm task`: what runs inside each job array element (or local process). It runs
// smash-render on the task's share of the frames, passes its output through to the log, and
// writes the task's status file when smash-render exits: exit status, node, times, frames rendered
// and kept, kernels compiled and loaded, and the last error line. A task killed before that (scancel,
// a lost node, a time limit) leaves no status file, which is how smash-farm tells it was lost.
#include <poll.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <regex>

#include "farm/farm.hpp"

namespace smash::farm {

namespace {

bool has_option(const std::vector<std::string>& args, const std::string& name) {
    for (const std::string& a : args)
        if (a == name || a.rfind(name + "=", 0) == 0) return true;
    return false;
}

// Reads the lines of both pipes until both close, echoing them and keeping what the status needs.
struct Reader {
    TaskStatus& status;
    std::string pending[2];

    void line(int which, const std::string& l) {
        static const std::regex summary(
            R"((\d+) rendered, (\d+) kept; kernels: (\d+) compiled, (\d+) loaded from disk, (\d+) reused in process)");
        std::smatch m;
        if (which == 0 && std::regex_search(l, m, summary)) {
            status.rendered = std::stoi(m[1]);
            status.kept = std::stoi(m[2]);
            status.compiled = std::stol(m[3]);
            status.loaded = std::stol(m[4]);
            status.reused = std::stol(m[5]);
        }
        if (which == 1 && l.find("smash-render: ") != std::string::npos && l.find("warning:") == std::string::npos)
            status.error = l;
    }

    void feed(int which, const char* data, size_t n) {
        std::string& p = pending[which];
        p.append(data, n);
        for (size_t nl; (nl = p.find('\n')) != std::string::npos;) {
            line(which, p.substr(0, nl));
            p.erase(0, nl + 1);
        }
    }
};

}  // namespace

int run_task(const std::string& out, int attempt, std::optional<int> task_arg) {
    const Spec spec = read_spec(out);
    int task = 0;
    if (task_arg) task = *task_arg;
    else {
        const char* id = std::getenv("SLURM_ARRAY_TASK_ID");
        if (!id || !*id) throw UsageError("task: no task index given and SLURM_ARRAY_TASK_ID is not set");
        task = std::atoi(id);
    }
    if (task < 0 || task >= spec.tasks)
        throw UsageError("task: " + std::to_string(task) + " is not a task of this farm (0 to " +
                         std::to_string(spec.tasks - 1) + ")");

    std::vector<std::string> argv = {spec.render, spec.scene,
                                     "--frames",  std::to_string(spec.frames),
                                     "--task",    std::to_string(task) + "/" + std::to_string(spec.tasks),
                                     "--out",     spec.out + "/",
                                     "--cache",   spec.cache};
    if (!has_option(spec.render_args, "--threads")) argv.insert(argv.end(), {"--threads", std::to_string(spec.cpus)});
    // A retry renders only what the last attempt did not finish.
    if (attempt > 0 || spec.resume) argv.push_back("--resume");
    argv.insert(argv.end(), spec.render_args.begin(), spec.render_args.end());

    TaskStatus status;
    char host[256] = {};
    ::gethostname(host, sizeof host - 1);
    const char* node = std::getenv("SLURMD_NODENAME");
    status.node = node && *node ? node : host;
    const char* job = std::getenv("SLURM_JOB_ID");
    status.job = job && *job ? job : "local";
    status.start = unix_now();
    std::string cmd;
    for (const std::string& a : argv) cmd += (cmd.empty() ? "" : " ") + shell_quote(a);
    std::printf("smash-farm: task %d/%d, attempt %d, on %s: %s\n", task, spec.tasks, attempt, status.node.c_str(),
                cmd.c_str());
    std::fflush(stdout);

    int out_pipe[2], err_pipe[2];
    if (::pipe(out_pipe) != 0 || ::pipe(err_pipe) != 0) throw FarmError(std::string("pipe: ") + std::strerror(errno));
    const pid_t parent = ::getpid();
    const pid_t pid = ::fork();
    if (pid < 0) throw FarmError(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
        // smash-render goes when this wrapper goes (a kill -9 of the task's process).
        ::prctl(PR_SET_PDEATHSIG, SIGTERM);
        if (::getppid() != parent) ::_exit(128 + SIGTERM);
        ::dup2(out_pipe[1], 1);
        ::dup2(err_pipe[1], 2);
        ::close(out_pipe[0]), ::close(out_pipe[1]), ::close(err_pipe[0]), ::close(err_pipe[1]);
        std::vector<char*> args;
        for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        ::execv(args[0], args.data());
        std::fprintf(stderr, "smash-render: cannot run %s: %s\n", args[0], std::strerror(errno));
        ::_exit(127);
    }
    ::close(out_pipe[1]);
    ::close(err_pipe[1]);
    Reader reader{status, {}};
    pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
    int open_fds = 2;
    char buf[4096];
    while (open_fds > 0) {
        if (::poll(fds, 2, -1) < 0) {
            if (errno == EINTR) continue;
            break;
        }
        for (int i = 0; i < 2; ++i) {
            if (fds[i].fd < 0 || !(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
            const ssize_t n = ::read(fds[i].fd, buf, sizeof buf);
            if (n > 0) {
                std::fwrite(buf, 1, size_t(n), i == 0 ? stdout : stderr);
                std::fflush(i == 0 ? stdout : stderr);
                reader.feed(i, buf, size_t(n));
            } else if (n == 0 || errno != EINTR) {
                ::close(fds[i].fd);
                fds[i].fd = -1;
                --open_fds;
            }
        }
    }
    for (int i = 0; i < 2; ++i)
        if (!reader.pending[i].empty()) reader.line(i, reader.pending[i]);
    int wstatus = 0;
    while (::waitpid(pid, &wstatus, 0) < 0 && errno == EINTR) {}
    status.rc = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    status.end = unix_now();
    if (status.rc != 0 && status.error.empty())
        status.error = "smash-render exited with status " + std::to_string(status.rc);
    write_status(spec.out, task, attempt, status);
    std::printf("smash-farm: task %d attempt %d: exit %d after %.2f s\n", task, attempt, status.rc,
                status.end - status.start);
    return status.rc;
}

}  // namespace smash::farm
