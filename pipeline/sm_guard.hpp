// Internal: how the C API's calls turn C++ exceptions into error codes and this thread's message,
// so that no exception crosses the C boundary.
#pragma once

#include <new>
#include <string>

#include "context_impl.hpp"
#include "smash/error.hpp"
#include "smash/sm.h"

namespace smash::capi {

// Thrown inside the C API for errors with a code other than the call's default one.
struct Coded {
    int code;
    std::string message;
};

// This thread's last error message (smGetErrorString).
std::string& last_error();

template <class F>
int guard(int default_code, F&& f) {
    try {
        f();
        return SM_OK;
    } catch (const Coded& e) {
        last_error() = e.message;
        return e.code;
    } catch (const pipeline::detail::RangeError& e) {
        last_error() = e.what();
        return SM_INVALID_VALUE;
    } catch (const NameError& e) {
        last_error() = e.what();
        return SM_INVALID_NAME;
    } catch (const Error& e) {
        last_error() = e.what();
        return default_code;
    } catch (const std::bad_alloc&) {
        last_error() = "out of memory";
        return SM_INVALID_VALUE;
    } catch (const std::exception& e) {
        last_error() = std::string("internal error: ") + e.what();
        return SM_INTERNAL_ERROR;
    } catch (...) {
        last_error() = "internal error: an unknown exception";
        return SM_INTERNAL_ERROR;
    }
}

}  // namespace smash::capi
