// SMASH_DUMP_IR is read as a value: =0 prints nothing, =1 the program after every pass.
#include <gtest/gtest.h>

#include <cstdlib>
#include <string>

#include <smash/frontend/operators.hpp>
#include <smash/frontend/shader.hpp>
#include <smash/frontend/variable.hpp>

using namespace smash;

TEST(EnvSwitch, DumpIrZeroIsOff) {
    for (const char* value : {"0", "1", "off", "on"}) {
        ::setenv("SMASH_DUMP_IR", value, 1);
        testing::internal::CaptureStderr();
        SmShader s = SmBeginShader(1, (std::string("env_dump_") + value).c_str());
        {
            SmInputColor3f x;
            SmOutputColor3f c;
            c = x * 2.0f;
        }
        SmEndShader();
        (void)s.specialized_program();
        const std::string err = testing::internal::GetCapturedStderr();
        ::unsetenv("SMASH_DUMP_IR");
        const bool on = value[0] == '1' || std::string(value) == "on";
        if (on) EXPECT_NE(err.find("; after"), std::string::npos) << value << ": " << err;
        else EXPECT_EQ(err, "") << value;
    }
}
