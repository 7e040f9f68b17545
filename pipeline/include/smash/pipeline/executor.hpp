// The scheduler a context runs its parallel loops on. By default a context has its own threads
// (ContextOptions::threads); a host that already runs a task scheduler (oneTBB, a game engine's
// job system, OpenMP) gives one instead, so that smash's tiles run among its own tasks and the
// cores are not oversubscribed. examples/tbb_executor.hpp runs them in a oneTBB task arena.
#pragma once

#include <cstddef>
#include <functional>

namespace smash::pipeline {

class Executor {
public:
    virtual ~Executor() = default;
    // How many calls of a loop's body may run at once: the loop's thread indices are 0 ..
    // concurrency() - 1, and the context keeps that many copies of its per-thread state. At
    // least 1; read once, when the context is made.
    virtual int concurrency() const = 0;
    // Calls fn(item, thread) once for every item in [0, n), in any order and on any threads, and
    // returns when all calls have returned. `thread` must be in [0, concurrency()) and no two
    // calls running at the same time may pass the same one (a oneTBB arena's
    // this_task_arena::current_thread_index(), an OpenMP thread number). fn does not throw: the
    // context catches its own errors and rethrows them after the loop. Frames do not depend on
    // which thread runs which item or in what order: the same bits as with smash's own threads.
    virtual void parallel_for(size_t n, const std::function<void(size_t item, int thread)>& fn) = 0;
};

}  // namespace smash::pipeline
