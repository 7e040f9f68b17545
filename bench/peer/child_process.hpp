// Helpers shared by peer and time_vs_error for running the peer programs built beside them
// (peer_llvmpipe, peer_vulkan) as child processes: llvmpipe and lavapipe bring their own LLVM,
// SwiftShader its own JIT, so none shares a process with smash.
#pragma once

#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

extern char** environ;

namespace smash::peer {

// The directory of the running executable ("." when /proc/self/exe cannot be read).
inline std::string self_dir() {
    char buf[4096];
    const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
    if (n <= 0) return ".";
    std::string p(buf, size_t(n));
    return p.substr(0, p.rfind('/'));
}

// Runs argv, its stdout captured (and, when echo, printed through). Returns false when it failed
// to run; else exit_code is its exit status (-1 when it did not exit normally).
inline bool run_capture(const std::vector<std::string>& args, std::string& output, int& exit_code, bool echo = true) {
    int fds[2];
    if (pipe(fds) != 0) return false;
    posix_spawn_file_actions_t fa;
    posix_spawn_file_actions_init(&fa);
    posix_spawn_file_actions_adddup2(&fa, fds[1], 1);
    posix_spawn_file_actions_addclose(&fa, fds[0]);
    std::vector<std::string> a = args;
    std::vector<char*> argv;
    for (std::string& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    pid_t pid = 0;
    std::fflush(stdout);
    const int rc = posix_spawn(&pid, argv[0], &fa, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&fa);
    close(fds[1]);
    if (rc != 0) {
        close(fds[0]);
        return false;
    }
    char buf[4096];
    for (ssize_t n; (n = read(fds[0], buf, sizeof buf)) > 0;) {
        output.append(buf, size_t(n));
        if (echo) {
            std::fwrite(buf, 1, size_t(n), stdout);
            std::fflush(stdout);
        }
    }
    close(fds[0]);
    int status = 0;
    waitpid(pid, &status, 0);
    exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return true;
}

// One peer renderer and the program that runs it: `name` is also the prefix of the PFM images it
// dumps (<name>_<scene>_<N>t.pfm).
struct PeerProgram {
    std::string name;
    std::string path;               // beside the running executable
    std::vector<std::string> args;  // before the common ones
};

// The peers in the order the tables print them: llvmpipe (OSMesa), SwiftShader and lavapipe (Vulkan).
inline std::vector<PeerProgram> peer_programs() {
    const std::string dir = self_dir();
    return {{"llvmpipe", dir + "/peer_llvmpipe", {}},
            {"swiftshader", dir + "/peer_vulkan", {"--driver", "swiftshader"}},
            {"lavapipe", dir + "/peer_vulkan", {"--driver", "lavapipe"}}};
}

// Exit status of a peer program whose driver is not installed (no ICD, no device): skipped.
constexpr int peer_skipped = 77;

// Runs a peer program once with --dump dir, --frames, --threads (and --samples where not 1: llvmpipe
// multisamples, the Vulkan peers do not), and reads its default ("notrim") rows' ms per frame into
// ms by (scene, threads). False when it failed to run; else exit_code is its exit status.
inline bool run_peer(const PeerProgram& peer, const std::string& dir, int frames, const std::string& threads,
                     std::map<std::pair<std::string, int>, double>& ms, int& exit_code, bool echo = true,
                     int samples = 1) {
    std::vector<std::string> args = {peer.path};
    args.insert(args.end(), peer.args.begin(), peer.args.end());
    args.insert(args.end(), {"--dump", dir, "--frames", std::to_string(frames), "--threads", threads});
    if (samples != 1) args.insert(args.end(), {"--samples", std::to_string(samples)});
    std::string out;
    if (!run_capture(args, out, exit_code, echo)) return false;
    // Its rows: scene threads malloc ms/frame ...
    std::istringstream lines(out);
    for (std::string line; std::getline(lines, line);) {
        std::istringstream w(line);
        std::string scene_name, malloc_mode;
        int t = 0;
        double v = 0;
        if ((w >> scene_name >> t >> malloc_mode >> v) && (scene_name == "phong" || scene_name == "marble") &&
            malloc_mode == "notrim")
            ms[{scene_name, t}] = v;
    }
    return true;
}

}  // namespace smash::peer
