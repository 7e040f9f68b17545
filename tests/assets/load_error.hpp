// What loading a bad asset file says: the asset tests' check that a file is refused with a
// message naming the file and what is wrong in it.
#pragma once

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <smash/assets/asset.hpp>
#include <smash/error.hpp>

namespace smash::asset_test {

// The smash::Error that loading `p` throws, or "(no error)".
inline std::string error_of(const std::filesystem::path& p) {
    try {
        assets::load(p.string());
    } catch (const Error& e) {
        return e.what();
    }
    return "(no error)";
}

// Loading `f` fails with a message naming the file and containing `needle`.
inline void expect_error(const std::filesystem::path& f, const std::string& needle) {
    const std::string e = error_of(f);
    EXPECT_NE(e.find(f.string()), std::string::npos) << e;
    EXPECT_NE(e.find(needle), std::string::npos) << e;
}

}  // namespace smash::asset_test
