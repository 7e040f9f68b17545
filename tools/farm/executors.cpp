// The two ways tasks run: Slurm job arrays (sbatch, followed through squeue, then sacct once the
// controller has forgotten a job) and local processes (--local, for a workstation). Both run the
// same command, `smash-farm task OUT ATTEMPT`, which writes the task's status file.
#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <deque>
#include <fstream>
#include <sstream>

#include "farm/farm.hpp"

namespace smash::farm {

bool is_live_state(const std::string& s) {
    static const char* live[] = {"PENDING",   "RUNNING",     "CONFIGURING",  "COMPLETING", "SUSPENDED",
                                 "REQUEUED",  "REQUEUE_FED", "REQUEUE_HOLD", "RESIZING",   "SIGNALING",
                                 "STAGE_OUT", "STOPPED",     "RESV_DEL_HOLD"};
    for (const char* l : live)
        if (s == l) return true;
    return false;
}

namespace {

std::string first_line(const std::string& s) {
    const size_t nl = s.find('\n');
    return nl == std::string::npos ? s : s.substr(0, nl);
}

std::string trim(std::string s) {
    while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
    return s;
}

class SlurmExecutor : public Executor {
public:
    Submission submit(const Spec& spec, const std::vector<int>& tasks, int attempt) override {
        const std::string script = state_dir(spec.out) + "/job.sh";
        {
            std::ofstream f(script, std::ios::trunc);
            f << "#!/bin/sh\n"
                 "# Written by smash-farm: one task of the farm in "
              << spec.out << " (its index from SLURM_ARRAY_TASK_ID, the attempt in $1).\n"
              << "exec " << shell_quote(self_path()) << " task " << shell_quote(spec.out) << " \"$1\"\n";
            if (!f) throw FarmError("cannot write the job script '" + script + "'");
        }
        std::vector<std::string> argv = {
            "sbatch",
            "--parsable",
            "--array=" + format_list(tasks),
            "--job-name=smash-farm-" + spec.name,
            "--output=" + state_dir(spec.out) + "/logs/task_%a.try_" + std::to_string(attempt) + ".log",
            "--cpus-per-task=" + std::to_string(spec.cpus),
            "--chdir=" + spec.out};
        if (!spec.partition.empty()) argv.push_back("--partition=" + spec.partition);
        if (!spec.time_limit.empty()) argv.push_back("--time=" + spec.time_limit);
        argv.push_back(script);
        argv.push_back(std::to_string(attempt));
        const CommandResult r = run_command(argv);
        if (r.rc == 127)
            throw FarmError("cannot run sbatch: install Slurm's commands (Debian: slurm-client) or use --local");
        std::string job = first_line(trim(r.output));
        job = job.substr(0, job.find(';'));  // "ID;cluster"
        if (r.rc != 0 || job.empty() || job.find_first_not_of("0123456789") != std::string::npos)
            throw FarmError("sbatch refused the job array (exit " + std::to_string(r.rc) + "): " + trim(r.output));
        Submission s{job, attempt, tasks, unix_now()};
        return s;
    }

    void poll(const std::vector<Submission>& subs) override {
        for (const Submission& s : subs) {
            Job& job = jobs_[s.job];
            if (job.final) continue;  // every element ended: nothing changes any more
            job.elements.clear();
            CommandResult r = run_command({"squeue", "-h", "-r", "-t", "all", "-j", s.job, "-o", "%K|%T|%N"});
            if (r.rc != 0 || r.output.empty()) {
                // The controller no longer knows the job (past MinJobAge, or restarted): accounting.
                r = run_command({"sacct", "-n", "-P", "-X", "-j", s.job, "-o", "JobID,State,NodeList"});
                if (r.rc != 0) r.output.clear();
                std::istringstream in(r.output);
                for (std::string line; std::getline(in, line);) {
                    const size_t us = line.find('_'), bar = line.find('|');
                    if (us == std::string::npos || bar == std::string::npos || us > bar) continue;
                    Element e;
                    const std::string rest = line.substr(bar + 1);
                    e.state = rest.substr(0, rest.find_first_of(" |"));
                    e.node = rest.substr(rest.find('|') == std::string::npos ? rest.size() : rest.find('|') + 1);
                    job.elements[std::atoi(line.c_str() + us + 1)] = e;
                }
            } else {
                std::istringstream in(r.output);
                for (std::string line; std::getline(in, line);) {
                    const size_t a = line.find('|'), b = line.find('|', a + 1);
                    if (a == std::string::npos || b == std::string::npos) continue;
                    job.elements[std::atoi(line.c_str())] = Element{line.substr(a + 1, b - a - 1), line.substr(b + 1)};
                }
            }
            bool all_final = !job.elements.empty();
            for (int t : s.tasks) {
                const auto it = job.elements.find(t);
                all_final &= it != job.elements.end() && !is_live_state(it->second.state);
            }
            job.final = all_final;
        }
    }

    std::string state(const Submission& s, int task) override {
        const auto& el = jobs_[s.job].elements;
        const auto it = el.find(task);
        return it == el.end() ? "UNKNOWN" : it->second.state;
    }

    std::string node(const Submission& s, int task) override {
        const auto& el = jobs_[s.job].elements;
        const auto it = el.find(task);
        return it == el.end() ? "" : it->second.node;
    }

private:
    struct Element {
        std::string state, node;
    };
    struct Job {
        std::map<int, Element> elements;
        bool final = false;
    };
    std::map<std::string, Job> jobs_;
};

// Tasks as child processes of this one, at most `parallel` at a time, each with its log file as
// stdout and stderr, in this process group: a Ctrl-C reaches them too (smash-render finishes the
// frame it draws, keeping the frames written, and a later submit --resume picks up).
class LocalExecutor : public Executor {
public:
    explicit LocalExecutor(int parallel) : parallel_(parallel < 1 ? 1 : parallel) {}

    Submission submit(const Spec& spec, const std::vector<int>& tasks, int attempt) override {
        out_ = spec.out;
        for (int t : tasks) {
            queue_.push_back({t, attempt});
            states_[{t, attempt}] = "PENDING";
        }
        start_some();
        return Submission{"local", attempt, tasks, unix_now()};
    }

    void poll(const std::vector<Submission>&) override {
        for (auto it = running_.begin(); it != running_.end();) {
            int status = 0;
            const pid_t r = ::waitpid(it->first, &status, WNOHANG);
            if (r == 0 || (r < 0 && errno == EINTR)) {
                ++it;
                continue;
            }
            std::string& state = states_[it->second];
            if (r < 0) state = "UNKNOWN";
            else if (WIFSIGNALED(status)) state = "CANCELLED";
            else state = WEXITSTATUS(status) == 0 ? "COMPLETED" : "FAILED";
            it = running_.erase(it);
        }
        start_some();
    }

    std::string state(const Submission& s, int task) override {
        const auto it = states_.find({task, s.attempt});
        return it == states_.end() ? "UNKNOWN" : it->second;
    }

    std::string node(const Submission&, int) override {
        char host[256] = {};
        ::gethostname(host, sizeof host - 1);
        return host;
    }

private:
    void start_some() {
        while (int(running_.size()) < parallel_ && !queue_.empty()) {
            const auto [task, attempt] = queue_.front();
            queue_.pop_front();
            const std::string log = log_path(out_, task, attempt), self = self_path();
            const pid_t pid = ::fork();
            if (pid < 0) throw FarmError(std::string("fork: ") + std::strerror(errno));
            if (pid == 0) {
                const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
                if (fd >= 0) ::dup2(fd, 1), ::dup2(fd, 2);
                ::unsetenv("SLURM_ARRAY_TASK_ID");  // a farm started from inside a Slurm job
                const std::string a = std::to_string(attempt), t = std::to_string(task);
                ::execl(self.c_str(), self.c_str(), "task", out_.c_str(), a.c_str(), t.c_str(), (char*)nullptr);
                std::fprintf(stderr, "smash-farm: cannot run %s: %s\n", self.c_str(), std::strerror(errno));
                ::_exit(127);
            }
            running_[pid] = {task, attempt};
            states_[{task, attempt}] = "RUNNING";
        }
    }

    int parallel_;
    std::string out_;
    std::deque<std::pair<int, int>> queue_;
    std::map<pid_t, std::pair<int, int>> running_;
    std::map<std::pair<int, int>, std::string> states_;
};

}  // namespace

std::unique_ptr<Executor> make_slurm_executor() { return std::make_unique<SlurmExecutor>(); }
std::unique_ptr<Executor> make_local_executor(int parallel) { return std::make_unique<LocalExecutor>(parallel); }

}  // namespace smash::farm
