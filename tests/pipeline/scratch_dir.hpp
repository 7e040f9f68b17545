// A fixture with a fresh directory for one test's files, removed after the test.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace smash::test {

struct ScratchDir : ::testing::Test {
    // `prefix` names the directory under the system's temporary directory (with the process id).
    explicit ScratchDir(const std::string& prefix)
        : dir(std::filesystem::temp_directory_path() / (prefix + std::to_string(::getpid()))) {}
    void SetUp() override {
        std::filesystem::remove_all(dir);
        std::filesystem::create_directories(dir);
    }
    void TearDown() override { std::filesystem::remove_all(dir); }
    // Writes `bytes` to `name` in the directory; returns its path.
    std::string file(const std::string& name, const std::string& bytes) const {
        const std::string p = (dir / name).string();
        std::ofstream(p, std::ios::binary) << bytes;
        return p;
    }
    std::filesystem::path dir;
};

}  // namespace smash::test
