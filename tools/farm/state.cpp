// The farm's state on disk: farm.conf (the spec), submissions (one line per sbatch), and one status
// file per task attempt. Every file is written whole or not at all (temporary + rename), so that
// a reader on another node never sees half of one.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "farm/farm.hpp"

namespace smash::farm {

namespace fs = std::filesystem;

std::string state_dir(const std::string& out) { return (fs::path(out) / ".smash-farm").string(); }

std::string log_path(const std::string& out, int task, int attempt) {
    return state_dir(out) + "/logs/task_" + std::to_string(task) + ".try_" + std::to_string(attempt) + ".log";
}

std::string status_path(const std::string& out, int task, int attempt) {
    return state_dir(out) + "/status/task_" + std::to_string(task) + ".try_" + std::to_string(attempt);
}

std::string frame_path(const Spec& spec, int frame) {
    char suffix[16];
    std::snprintf(suffix, sizeof suffix, "_%04d.exr", frame);
    return (fs::path(spec.out) / (spec.name + suffix)).string();
}

namespace {

void write_whole(const std::string& path, const std::string& text) {
    const std::string temp = path + ".tmp." + std::to_string(::getpid());
    {
        std::ofstream f(temp, std::ios::trunc);
        f << text;
        f.flush();
        if (!f) throw FarmError("cannot write '" + temp + "': " + std::strerror(errno));
    }
    if (std::rename(temp.c_str(), path.c_str()) != 0) {
        const int e = errno;
        std::remove(temp.c_str());
        throw FarmError("cannot write '" + path + "': " + std::strerror(e));
    }
}

// key=value lines; a key may repeat (arg=).
std::vector<std::pair<std::string, std::string>> read_pairs(const std::string& path) {
    std::ifstream f(path);
    if (!f) return {};
    std::vector<std::pair<std::string, std::string>> pairs;
    std::string line;
    while (std::getline(f, line)) {
        const size_t eq = line.find('=');
        if (eq != std::string::npos) pairs.emplace_back(line.substr(0, eq), line.substr(eq + 1));
    }
    return pairs;
}

int to_int(const std::string& v) { return int(std::strtol(v.c_str(), nullptr, 10)); }

}  // namespace

void write_spec(const Spec& s) {
    for (const std::string& d : {state_dir(s.out), state_dir(s.out) + "/logs", state_dir(s.out) + "/status"}) {
        std::error_code ec;
        fs::create_directories(d, ec);
        if (!fs::is_directory(d)) throw FarmError("cannot create '" + d + "': " + ec.message());
    }
    std::ostringstream o;
    o << "scene=" << s.scene << "\nname=" << s.name << "\nframes=" << s.frames << "\ntasks=" << s.tasks
      << "\nwidth=" << s.width << "\nheight=" << s.height << "\ncpus=" << s.cpus << "\nretries=" << s.retries
      << "\nparallel=" << s.parallel << "\nlocal=" << (s.local ? 1 : 0) << "\nresume=" << (s.resume ? 1 : 0)
      << "\nout=" << s.out << "\ncache=" << s.cache << "\nrender=" << s.render << "\npartition=" << s.partition
      << "\ntime=" << s.time_limit << "\n";
    for (const std::string& a : s.render_args) o << "arg=" << a << "\n";
    write_whole(state_dir(s.out) + "/farm.conf", o.str());
    // A new farm in an old folder: the last farm's submissions, status files and logs would pass
    // for this one's (its frames stay: --resume may keep them).
    std::remove((state_dir(s.out) + "/submissions").c_str());
    for (const char* sub : {"/status", "/logs"}) {
        std::error_code ec;
        for (const auto& e : fs::directory_iterator(state_dir(s.out) + sub, ec)) fs::remove(e.path(), ec);
    }
}

Spec read_spec(const std::string& out) {
    const std::string path = state_dir(out) + "/farm.conf";
    const auto pairs = read_pairs(path);
    if (pairs.empty())
        throw FarmError("'" + out + "' holds no farm (no " + path + "); start one with smash-farm submit ... --out " +
                        out);
    Spec s;
    for (const auto& [k, v] : pairs) {
        if (k == "scene") s.scene = v;
        else if (k == "name") s.name = v;
        else if (k == "frames") s.frames = to_int(v);
        else if (k == "tasks") s.tasks = to_int(v);
        else if (k == "width") s.width = to_int(v);
        else if (k == "height") s.height = to_int(v);
        else if (k == "cpus") s.cpus = to_int(v);
        else if (k == "retries") s.retries = to_int(v);
        else if (k == "parallel") s.parallel = to_int(v);
        else if (k == "local") s.local = v == "1";
        else if (k == "resume") s.resume = v == "1";
        else if (k == "out") s.out = v;
        else if (k == "cache") s.cache = v;
        else if (k == "render") s.render = v;
        else if (k == "partition") s.partition = v;
        else if (k == "time") s.time_limit = v;
        else if (k == "arg") s.render_args.push_back(v);
    }
    if (s.frames < 1 || s.tasks < 1 || s.render.empty()) throw FarmError(path + " is damaged; submit the farm again");
    return s;
}

std::vector<int> task_frames(const Spec& spec, int task) {
    std::vector<int> v;
    for (int f = task; f < spec.frames; f += spec.tasks) v.push_back(f);
    return v;
}

std::string format_list(const std::vector<int>& v) {
    if (v.empty()) return "none";
    std::string s;
    // Runs of consecutive numbers as A-B.
    for (size_t i = 0; i < v.size();) {
        size_t j = i;
        while (j + 1 < v.size() && v[j + 1] == v[j] + 1) ++j;
        s += (s.empty() ? "" : ",") + std::to_string(v[i]) + (j > i ? "-" + std::to_string(v[j]) : "");
        i = j + 1;
    }
    return s;
}

void append_submission(const std::string& out, const Submission& sub) {
    // One line, appended with O_APPEND in one write: whole even if two writers raced.
    std::string line = sub.job + " " + std::to_string(sub.attempt) + " " + std::to_string(sub.submitted) + " ";
    for (size_t i = 0; i < sub.tasks.size(); ++i) line += (i ? "," : "") + std::to_string(sub.tasks[i]);
    line += "\n";
    const std::string path = state_dir(out) + "/submissions";
    const int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd < 0 || ::write(fd, line.data(), line.size()) != ssize_t(line.size())) {
        const int e = errno;
        if (fd >= 0) ::close(fd);
        throw FarmError("cannot record the submission in '" + path + "': " + std::strerror(e));
    }
    ::close(fd);
}

std::vector<Submission> read_submissions(const std::string& out) {
    std::ifstream f(state_dir(out) + "/submissions");
    std::vector<Submission> subs;
    std::string line;
    while (std::getline(f, line)) {
        std::istringstream in(line);
        Submission s;
        std::string tasks;
        if (!(in >> s.job >> s.attempt >> s.submitted >> tasks)) continue;
        std::istringstream t(tasks);
        for (std::string x; std::getline(t, x, ',');) s.tasks.push_back(to_int(x));
        subs.push_back(std::move(s));
    }
    return subs;
}

void write_status(const std::string& out, int task, int attempt, const TaskStatus& s) {
    char times[96];
    std::snprintf(times, sizeof times, "start=%.6f\nend=%.6f\n", s.start, s.end);
    std::string error = s.error;
    for (char& c : error)
        if (c == '\n') c = ' ';
    write_whole(status_path(out, task, attempt),
                "rc=" + std::to_string(s.rc) + "\nnode=" + s.node + "\njob=" + s.job + "\n" + times +
                    "rendered=" + std::to_string(s.rendered) + "\nkept=" + std::to_string(s.kept) +
                    "\ncompiled=" + std::to_string(s.compiled) + "\nloaded=" + std::to_string(s.loaded) +
                    "\nreused=" + std::to_string(s.reused) + "\nerror=" + error + "\n");
}

std::optional<TaskStatus> read_status(const std::string& out, int task, int attempt) {
    const auto pairs = read_pairs(status_path(out, task, attempt));
    if (pairs.empty()) return std::nullopt;
    TaskStatus s;
    for (const auto& [k, v] : pairs) {
        if (k == "rc") s.rc = to_int(v);
        else if (k == "node") s.node = v;
        else if (k == "job") s.job = v;
        else if (k == "start") s.start = std::strtod(v.c_str(), nullptr);
        else if (k == "end") s.end = std::strtod(v.c_str(), nullptr);
        else if (k == "rendered") s.rendered = to_int(v);
        else if (k == "kept") s.kept = to_int(v);
        else if (k == "compiled") s.compiled = std::strtol(v.c_str(), nullptr, 10);
        else if (k == "loaded") s.loaded = std::strtol(v.c_str(), nullptr, 10);
        else if (k == "reused") s.reused = std::strtol(v.c_str(), nullptr, 10);
        else if (k == "error") s.error = v;
    }
    return s;
}

CommandResult run_command(const std::vector<std::string>& argv) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw FarmError(std::string("pipe: ") + std::strerror(errno));
    const pid_t pid = ::fork();
    if (pid < 0) throw FarmError(std::string("fork: ") + std::strerror(errno));
    if (pid == 0) {
        ::dup2(fds[1], 1);
        ::dup2(fds[1], 2);
        std::vector<char*> args;
        for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
        args.push_back(nullptr);
        ::execvp(args[0], args.data());
        std::fprintf(stderr, "cannot run %s: %s\n", args[0], std::strerror(errno));
        ::_exit(127);
    }
    ::close(fds[1]);
    CommandResult r;
    char buf[4096];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) break;
        r.output.append(buf, size_t(n));
    }
    ::close(fds[0]);
    int status = 0;
    while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {}
    r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    return r;
}

std::string shell_quote(const std::string& s) {
    std::string q = "'";
    for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return q + "'";
}

double unix_now() { return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count(); }

std::string self_path() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    if (ec) throw FarmError("cannot find smash-farm's own path (/proc/self/exe): " + ec.message());
    return p.string();
}

}  // namespace smash::farm
