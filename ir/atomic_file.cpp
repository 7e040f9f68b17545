#include "smash/atomic_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <climits>
#include <csignal>
#include <cstring>
#include <mutex>

#include "smash/error.hpp"

namespace smash {

namespace {

// The temporaries being written now, for the signal handler: fixed slots, no allocation, so that
// the handler only reads memory that is always valid (async-signal-safe).
struct Pending {
    std::atomic<bool> claimed{false};  // owned by a write in flight
    std::atomic<bool> live{false};     // `path` is complete: the handler may remove it
    char path[PATH_MAX] = {};
};
std::array<Pending, 64> g_pending;

extern "C" void remove_pending_and_reraise(int sig) {
    const int saved = errno;  // a handler must leave errno as it found it (unlink may set it)
    for (Pending& p : g_pending)
        if (p.live.load(std::memory_order_acquire)) ::unlink(p.path);
    std::signal(sig, SIG_DFL);
    std::raise(sig);
    errno = saved;  // reached only where the default action does not end the process
}

void install_handlers() {
    static std::once_flag once;
    std::call_once(once, [] {
        // SIGXFSZ: a write past the file size limit ends the process by default (SIG_IGN turns
        // it into EFBIG, which write_file_atomically reports instead).
        for (int sig : {SIGTERM, SIGINT, SIGHUP, SIGXFSZ}) {
            struct sigaction old {};
            if (sigaction(sig, nullptr, &old) != 0 || old.sa_handler != SIG_DFL || (old.sa_flags & SA_SIGINFO))
                continue;
            struct sigaction act {};
            act.sa_handler = remove_pending_and_reraise;
            sigemptyset(&act.sa_mask);
            sigaction(sig, &act, nullptr);
        }
    });
}

// Claims a slot for `path` (none when all are taken: the write goes on unprotected).
Pending* claim(const std::string& path) {
    if (path.size() >= PATH_MAX) return nullptr;
    for (Pending& p : g_pending) {
        bool expected = false;
        if (!p.claimed.compare_exchange_strong(expected, true)) continue;
        std::memcpy(p.path, path.c_str(), path.size() + 1);
        p.live.store(true, std::memory_order_release);
        return &p;
    }
    return nullptr;
}

std::string errno_text(int err) { return std::strerror(err); }

}  // namespace

void write_file_atomically(const std::string& path, std::string_view bytes, const char* what, unsigned mode) {
    auto fail = [&](const std::string& why, const char* fix) -> void {
        throw Error(std::string("cannot write ") + what + " '" + path + "': " + why + "; " + fix);
    };
    if (path.empty()) fail("the path is empty", "give a file name");
    const size_t slash = path.rfind('/');
    const std::string dir = slash == std::string::npos ? "." : slash == 0 ? "/" : path.substr(0, slash);
    if (slash + 1 == path.size()) fail("the path names a directory, not a file", "add a file name");
    struct stat st {};
    if (::stat(dir.c_str(), &st) != 0) fail("directory '" + dir + "' does not exist", "create it first");
    if (!S_ISDIR(st.st_mode)) fail("'" + dir + "' is not a directory", "fix the path");
    if (::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode))
        fail("it is an existing directory", "choose a file name inside it");

    static std::atomic<unsigned> serial{0};
    const std::string temp =
        dir + "/.smash-" + std::to_string(::getpid()) + "-" + std::to_string(serial.fetch_add(1)) + ".tmp";
    install_handlers();
    Pending* slot = claim(temp);
    auto release = [&] {
        if (!slot) return;
        slot->live.store(false, std::memory_order_release);
        slot->claimed.store(false, std::memory_order_release);
    };
    auto abandon = [&](int fd, const std::string& why, const char* fix) {
        if (fd >= 0) ::close(fd);
        ::unlink(temp.c_str());
        release();
        fail(why, fix);
    };

    const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, mode);
    if (fd < 0) {
        const int err = errno;
        release();
        fail("cannot create a temporary file in '" + dir + "' (" + errno_text(err) + ")",
             "check that the directory is writable");
    }
    const char* data = bytes.data();
    size_t left = bytes.size();
    while (left > 0) {
        const ssize_t n = ::write(fd, data, left);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) {
            const int err = n < 0 ? errno : ENOSPC;
            abandon(fd,
                    "writing " + std::to_string(bytes.size()) + " bytes failed after " +
                        std::to_string(bytes.size() - left) + " (" + errno_text(err) + ")",
                    "free space on the disk (or raise the file size limit) and write it again");
        }
        data += n;
        left -= static_cast<size_t>(n);
    }
    if (::fsync(fd) != 0) abandon(fd, "fsync failed (" + errno_text(errno) + ")", "check the disk");
    if (::fstat(fd, &st) != 0 || static_cast<size_t>(st.st_size) != bytes.size())
        abandon(
            fd,
            "the temporary file holds " + std::to_string(st.st_size) + " bytes, not " + std::to_string(bytes.size()),
            "check the disk");
    if (::close(fd) != 0) abandon(-1, "closing the file failed (" + errno_text(errno) + ")", "check the disk");
    if (::rename(temp.c_str(), path.c_str()) != 0) {
        const int err = errno;
        abandon(-1, "renaming the finished temporary file failed (" + errno_text(err) + ")", "check permissions");
    }
    release();
    // The rename itself is durable once the directory is synced (some file systems refuse: EINVAL).
    const int dfd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (dfd >= 0) {
        const int rc = ::fsync(dfd);
        const int err = errno;
        ::close(dfd);
        if (rc != 0 && err != EINVAL && err != EROFS)
            throw Error(std::string("cannot write ") + what + " '" + path + "': syncing its directory failed (" +
                        errno_text(err) + "); check the disk");
    }
}

std::string read_file(const std::string& path, const char* what, size_t max_bytes) {
    const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
    if (fd < 0) throw Error(std::string("cannot read ") + what + " '" + path + "': " + errno_text(errno));
    struct stat st {};
    if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
        ::close(fd);
        throw Error(std::string("cannot read ") + what + " '" + path + "': not a regular file");
    }
    if (static_cast<unsigned long long>(st.st_size) > max_bytes) {
        ::close(fd);
        throw Error(std::string("cannot read ") + what + " '" + path + "': it holds " + std::to_string(st.st_size) +
                    " bytes, more than the limit of " + std::to_string(max_bytes));
    }
    std::string out(static_cast<size_t>(st.st_size), '\0');
    size_t got = 0;
    while (got < out.size()) {
        const ssize_t n = ::read(fd, out.data() + got, out.size() - got);
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) break;
        got += static_cast<size_t>(n);
    }
    ::close(fd);
    if (got != out.size())
        throw Error(std::string("cannot read ") + what + " '" + path + "': it shrank while being read");
    return out;
}

}  // namespace smash
