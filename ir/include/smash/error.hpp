// smash::Error, the one exception type for user misuse and run-time failures, and SMASH_ASSERT.
#pragma once

#include <stdexcept>
#include <string>

namespace smash {

// Thrown for misuse of the API and for run-time failures. The message names the shader,
// the statement and what to do about it.
class Error : public std::runtime_error {
public:
    explicit Error(const std::string& message) : std::runtime_error(message) {}
};

// An Error about names: a shader file's attribute or texture that the loading program has none
// (or several) of, or of another size or sampler; an object saved without a name. The C API
// reports it as SM_INVALID_NAME.
class NameError : public Error {
public:
    using Error::Error;
};

namespace detail {
[[noreturn]] void assert_failed(const char* condition, const char* message, const char* file, int line);
}  // namespace detail

}  // namespace smash

// An internal invariant: failing it is a bug in smash, reported as an exception that says so.
#define SMASH_ASSERT(cond, msg)                                                        \
    do {                                                                               \
        if (!(cond)) ::smash::detail::assert_failed(#cond, (msg), __FILE__, __LINE__); \
    } while (0)
