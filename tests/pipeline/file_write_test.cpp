// Frames and previews on disk are whole or absent: a full disk (RLIMIT_FSIZE in a forked child,
// so the limit stays there), a 255-byte name, writers racing for one name, and SIGTERM (a traced
// child stopped at its write system call) or SIGXFSZ in the middle of a write.
#include <gtest/gtest.h>

#include <sys/ptrace.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <sys/user.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <mutex>
#include <thread>

#include <smash/atomic_file.hpp>
#include <smash/pipeline/pipeline.hpp>
#include <smash/smash.hpp>

#include "pipeline/child_process.hpp"
#include "pipeline/scratch_dir.hpp"

using namespace smash;
using namespace smash::pipeline;
using smash::test::in_child;
using smash::test::ScratchDir;
namespace fs = std::filesystem;

namespace {

// A framebuffer of noise (ZIP cannot shrink it), different per seed.
Framebuffer noisy(int w, int h, uint32_t seed) {
    Framebuffer fb(w, h, 16);
    const float clear[4] = {0, 0, 0, 0};
    fb.clear(true, true, clear, 1.0f);
    for (int t = 0; t < fb.tiles(); ++t) fb.resolve_tile(t);
    uint32_t x = seed * 2654435761u + 1;
    for (int y = 0; y < h; ++y)
        for (int i = 0; i < w; ++i) {
            float* c = fb.color(i, y);
            for (int k = 0; k < 4; ++k) {
                x ^= x << 13, x ^= x >> 17, x ^= x << 5;
                c[k] = float(x >> 8) / float(1 << 24);
            }
        }
    return fb;
}

std::string contents(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), {});
}

struct FileWrite : ScratchDir {
    FileWrite() : ScratchDir("smash-file-write-test-") {}
    std::vector<std::string> names() const {
        std::vector<std::string> v;
        for (const auto& e : fs::directory_iterator(dir)) v.push_back(e.path().filename().string());
        std::sort(v.begin(), v.end());
        return v;
    }
};

}  // namespace

TEST_F(FileWrite, FullDiskKeepsThePreviousExrAndPngWholeAndLeavesNoTemporary) {
    // 241 rows, the last one black: the last ZIP chunk is that row, a few bytes that the stream
    // kept buffered until OpenEXR's destructor, which swallowed the failed flush (and the file was
    // renamed into place, truncated).
    const Framebuffer before = noisy(64, 48, 1);
    Framebuffer after = noisy(320, 241, 2);
    std::fill(after.color(0, 0), after.color(0, 0) + 4 * 320, 0.0f);
    struct Case {
        const char* name;
        std::function<void(const std::string&, const Framebuffer&)> write;
    };
    const Case cases[] = {
        {"f.exr", [](const std::string& p, const Framebuffer& fb) { write_exr(p, fb); }},
        {"f-float.exr",
         [](const std::string& p, const Framebuffer& fb) {
             ExrOptions o;
             o.half = false, o.depth = true;
             write_exr(p, fb, o);
         }},
        {"f.png", [](const std::string& p, const Framebuffer& fb) { write_png_preview(p, fb); }},
    };
    for (const Case& c : cases) {
        const fs::path path = dir / c.name, probe = dir / "probe";
        c.write(probe.string(), after);
        const off_t full = off_t(fs::file_size(probe));
        fs::remove(probe);
        c.write(path.string(), before);
        const std::string previous = contents(path);
        // A few bytes short (the last buffered write fails), one to two pages, and half the size.
        for (off_t limit : {full - 20, full - 6000, full / 2}) {
            SCOPED_TRACE(std::string(c.name) + " limit " + std::to_string(limit) + " of " + std::to_string(full));
            const std::string verdict = in_child(RLIMIT_FSIZE, rlim_t(limit), [&] { c.write(path.string(), after); });
            EXPECT_EQ(verdict.rfind("Error: cannot write", 0), 0u) << verdict;
            EXPECT_NE(verdict.find(path.string()), std::string::npos) << verdict;
            EXPECT_NE(verdict.find("free space"), std::string::npos) << verdict;
            EXPECT_TRUE(contents(path) == previous) << "the previous file changed";
            EXPECT_EQ(names(), std::vector<std::string>{c.name}) << "a temporary was left";
        }
        // With room enough, the same child writes the whole file.
        EXPECT_EQ(in_child(RLIMIT_FSIZE, rlim_t(full + 1), [&] { c.write(path.string(), after); }), "no error");
        EXPECT_EQ(off_t(fs::file_size(path)), full);
        fs::remove(path);
    }
    const ExrImage img = [&] {
        write_exr((dir / "check.exr").string(), after);
        return read_exr((dir / "check.exr").string());
    }();
    EXPECT_EQ(img.height, 241);
}

TEST_F(FileWrite, A255ByteNameWrites) {
    const Framebuffer fb = noisy(8, 8, 3);
    const std::string stem(251, 'n');
    write_exr((dir / (stem + ".exr")).string(), fb);
    write_png_preview((dir / (stem + ".png")).string(), fb);
    EXPECT_EQ(names(), (std::vector<std::string>{stem + ".exr", stem + ".png"}));
    EXPECT_EQ(read_exr((dir / (stem + ".exr")).string()).width, 8);
    EXPECT_EQ(read_image((dir / (stem + ".png")).string()).height, 8);
}

TEST_F(FileWrite, WritersRacingForOneNameAlwaysLeaveAWholeFile) {
    constexpr int writers = 4, rounds = 25;
    std::vector<Framebuffer> frames;
    for (int i = 0; i < writers; ++i) frames.push_back(noisy(96, 64, 10 + uint32_t(i)));
    for (const char* name : {"x.exr", "x.png"}) {
        SCOPED_TRACE(name);
        const std::string path = (dir / name).string();
        const bool exr = std::string(name).ends_with(".exr");
        std::atomic<int> failures{0}, running{writers}, reads{0};
        std::string first_failure;
        std::mutex m;
        std::vector<std::thread> threads;
        for (int i = 0; i < writers; ++i)
            threads.emplace_back([&, i] {
                for (int r = 0; r < rounds; ++r) try {
                        if (exr) write_exr(path, frames[size_t(i)]);
                        else write_png_preview(path, frames[size_t(i)]);
                    } catch (const std::exception& e) {
                        std::lock_guard lock(m);
                        if (!failures++) first_failure = e.what();
                    }
                --running;
            });
        // Meanwhile every read finds a whole file.
        while (running > 0)
            if (fs::exists(path)) try {
                    const Image img = read_image(path);
                    if (img.width != 96 || img.height != 64) ++failures;
                    ++reads;
                } catch (const std::exception& e) {
                    std::lock_guard lock(m);
                    if (!failures++) first_failure = std::string("read: ") + e.what();
                }
        for (auto& t : threads) t.join();
        EXPECT_EQ(failures, 0) << first_failure;
        const Image last = read_image(path);
        EXPECT_EQ(last.width, 96);
        EXPECT_EQ(names().size(), exr ? 1u : 2u) << "temporaries left";
        EXPECT_GT(reads, 0);
    }
}

// The child stops at its first write() system call after the temporary exists; the parent then
// sends SIGTERM and lets it go: the handler removes the temporary and the child dies of SIGTERM.
TEST_F(FileWrite, SigtermInTheMiddleOfAWriteRemovesTheTemporary) {
#if !defined(__x86_64__)
    GTEST_SKIP() << "reads the system call number from x86-64 registers";
#else
    const std::string path = (dir / "t.exr").string();
    const std::string bytes(8 << 20, 'x');
    const pid_t pid = ::fork();
    if (pid == 0) {
        ::ptrace(PTRACE_TRACEME, 0, nullptr, nullptr);
        ::raise(SIGSTOP);
        write_file_atomically(path, bytes, "test file");
        ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    if (!WIFSTOPPED(status)) GTEST_SKIP() << "ptrace is not permitted here";
    bool stopped_in_write = false;
    for (int stops = 0; stops < 10000; ++stops) {
        ASSERT_EQ(::ptrace(PTRACE_SYSCALL, pid, nullptr, nullptr), 0);
        ASSERT_EQ(::waitpid(pid, &status, 0), pid);
        if (!WIFSTOPPED(status)) break;
        user_regs_struct regs{};
        ::ptrace(PTRACE_GETREGS, pid, nullptr, &regs);
        if (regs.orig_rax == SYS_write && names().size() == 1 && names()[0].starts_with(".smash-")) {
            stopped_in_write = true;
            break;
        }
    }
    ASSERT_TRUE(stopped_in_write) << "the child never wrote its temporary";
    ::kill(pid, SIGTERM);
    ::ptrace(PTRACE_DETACH, pid, nullptr, nullptr);
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM) << "status " << status;
#if defined(__SANITIZE_THREAD__)
    // ThreadSanitizer runs a signal's handler at its own next safe point, which may come after the
    // rename (seen once in a full TSan run): then the whole file is there under its name, and no
    // temporary.
    if (!names().empty()) {
        EXPECT_EQ(names(), std::vector<std::string>{"t.exr"});
        EXPECT_EQ(fs::file_size(path), bytes.size());
    }
#else
    EXPECT_TRUE(names().empty()) << "left: " << (names().empty() ? "" : names()[0]);
#endif
#endif
}

// Past RLIMIT_FSIZE with SIGXFSZ at its default action (or the handler write_file_atomically
// installs in its place) the process ends; its temporary must not stay behind.
TEST_F(FileWrite, TheFileSizeSignalRemovesTheTemporary) {
    const std::string path = (dir / "big.bin").string();
    const std::string bytes(1 << 20, 'x');
    const pid_t pid = ::fork();
    if (pid == 0) {
        const rlimit r{4096, 4096};
        ::setrlimit(RLIMIT_FSIZE, &r);
        try {
            write_file_atomically(path, bytes, "test file");
        } catch (...) {}
        ::_exit(0);
    }
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    EXPECT_TRUE(WIFSIGNALED(status) && WTERMSIG(status) == SIGXFSZ) << "status " << status;
    EXPECT_TRUE(names().empty()) << "left: " << (names().empty() ? "" : names()[0]);
}
