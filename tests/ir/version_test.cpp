// smash::version() and the SMASH_VERSION_* macros against the version CMake's project() declares.
#include <gtest/gtest.h>

#include <string>

#include "smash/version.hpp"

TEST(Version, LibraryAndMacrosAgreeWithTheProject) {
    EXPECT_STREQ(smash::version(), SMASH_PROJECT_VERSION);
    EXPECT_STREQ(SMASH_VERSION_STRING, SMASH_PROJECT_VERSION);
    EXPECT_EQ(std::to_string(SMASH_VERSION_MAJOR) + "." + std::to_string(SMASH_VERSION_MINOR) + "." +
                  std::to_string(SMASH_VERSION_PATCH),
              SMASH_PROJECT_VERSION);
}
