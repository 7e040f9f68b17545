// A smash::pipeline::Executor over a oneTBB task arena: a renderer that schedules its own work
// with oneTBB gives it to ContextOptions::executor, and smash's vertex batches, bins and tiles run
// as tasks of that arena, beside the renderer's own, on the arena's threads and no others.
#pragma once

#include <functional>

#include <oneapi/tbb/blocked_range.h>
#include <oneapi/tbb/parallel_for.h>
#include <oneapi/tbb/task_arena.h>
#include <smash/pipeline/executor.hpp>

namespace smash::examples {

class TbbExecutor final : public pipeline::Executor {
public:
    explicit TbbExecutor(tbb::task_arena& arena) : arena_(arena) {}
    int concurrency() const override { return arena_.max_concurrency(); }
    void parallel_for(size_t n, const std::function<void(size_t, int)>& fn) override {
        arena_.execute([&] {
            // Isolated: a thread waiting for smash's items takes no unrelated task of the host
            // meanwhile (which could hold it for long), only smash's own.
            tbb::this_task_arena::isolate([&] {
                tbb::parallel_for(tbb::blocked_range<size_t>(0, n, 1), [&](const tbb::blocked_range<size_t>& r) {
                    // The arena numbers its threads 0 .. max_concurrency() - 1; one task at a
                    // time runs on each.
                    const int thread = tbb::this_task_arena::current_thread_index();
                    for (size_t i = r.begin(); i != r.end(); ++i) fn(i, thread);
                });
            });
        });
    }

private:
    tbb::task_arena& arena_;
};

}  // namespace smash::examples
