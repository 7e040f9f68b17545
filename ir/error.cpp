#include "smash/error.hpp"

#include <string>

namespace smash::detail {

void assert_failed(const char* condition, const char* message, const char* file, int line) {
    throw Error(std::string("smash internal error (please report): ") + message + " [" + condition + " at " + file +
                ":" + std::to_string(line) + "]");
}

}  // namespace smash::detail
