// Runs a piece of a test in a forked child under a resource limit (file size, address space), so
// that the limit never reaches the test process; the child reports what the piece threw.
#pragma once

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <functional>
#include <string>

#include <smash/error.hpp>

namespace smash::test {

// "no error", "Error: <message>" for a smash::Error, "not a smash::Error: <what>" for any other
// exception, or "child died: signal N" / "setrlimit failed". SIGXFSZ is ignored in the child, so
// that a write past RLIMIT_FSIZE fails with EFBIG as it would on a full disk.
inline std::string in_child(int resource, rlim_t limit, const std::function<void()>& piece) {
    int fds[2];
    if (::pipe(fds) != 0) return "pipe failed";
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::close(fds[0]);
        std::signal(SIGXFSZ, SIG_IGN);
        const rlimit r{limit, limit};
        std::string verdict = "no error";
        if (::setrlimit(resource, &r) != 0) {
            verdict = "setrlimit failed";
        } else {
            try {
                piece();
            } catch (const Error& e) {
                verdict = std::string("Error: ") + e.what();
            } catch (const std::exception& e) {
                verdict = std::string("not a smash::Error: ") + e.what();
            }
        }
        (void)!::write(fds[1], verdict.data(), verdict.size());
        ::_exit(0);
    }
    ::close(fds[1]);
    std::string verdict;
    char buf[512];
    for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) > 0;) verdict.append(buf, size_t(n));
    ::close(fds[0]);
    int status = 0;
    ::waitpid(pid, &status, 0);
    if (!WIFEXITED(status)) return "child died: signal " + std::to_string(WTERMSIG(status));
    return verdict;
}

// The address space this process uses now, in bytes (for an RLIMIT_AS a little above it).
inline rlim_t address_space_in_use() {
    FILE* f = std::fopen("/proc/self/statm", "r");
    unsigned long pages = 0;
    if (f) {
        if (std::fscanf(f, "%lu", &pages) != 1) pages = 0;
        std::fclose(f);
    }
    return rlim_t(pages) * rlim_t(::sysconf(_SC_PAGESIZE));
}

}  // namespace smash::test
