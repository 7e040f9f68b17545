// Switches in the environment are read as values: 0/off is off, a typo is ignored with a warning
// rather than taken as on (tests/frontend/env_dump_test.cpp: SMASH_DUMP_IR=0 prints nothing).
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include "smash/env.hpp"

namespace {

struct Env {
    const char* name;
    explicit Env(const char* n, const char* value) : name(n) { ::setenv(n, value, 1); }
    ~Env() { ::unsetenv(name); }
};

TEST(EnvSwitch, ReadsValues) {
    const char* name = "SMASH_TEST_SWITCH";
    ::unsetenv(name);
    EXPECT_EQ(smash::env_switch(name), std::nullopt);
    EXPECT_TRUE(smash::env_switch(name, true));
    for (const char* on : {"1", "on", "ON", "true", "True", "yes"}) {
        Env e(name, on);
        EXPECT_EQ(smash::env_switch(name), true) << on;
    }
    for (const char* off : {"0", "off", "OFF", "false", "no", "No"}) {
        Env e(name, off);
        EXPECT_EQ(smash::env_switch(name), false) << off;
        EXPECT_FALSE(smash::env_switch(name, true)) << off;
    }
    {
        Env e(name, "");
        EXPECT_EQ(smash::env_switch(name), std::nullopt);
    }
    {
        Env e(name, "maybe");
        testing::internal::CaptureStderr();
        EXPECT_EQ(smash::env_switch(name), std::nullopt);
        EXPECT_TRUE(smash::env_switch(name, true));
        const std::string err = testing::internal::GetCapturedStderr();
        EXPECT_NE(err.find("SMASH_TEST_SWITCH='maybe'"), std::string::npos) << err;
        EXPECT_NE(err.find("ignored"), std::string::npos) << err;
        EXPECT_EQ(err.find("SMASH_TEST_SWITCH", err.find("SMASH_TEST_SWITCH") + 1), std::string::npos)
            << "one line for two reads: " << err;
    }
}

}  // namespace
