// A fixed pool of std::threads that runs parallel loops; the calling thread takes part. Or, given
// the host's Executor, the loops run on it and the pool has no threads.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "smash/pipeline/executor.hpp"

namespace smash::pipeline::detail {

class ThreadPool {
public:
    explicit ThreadPool(int threads);                             // threads - 1 workers
    ThreadPool(std::shared_ptr<Executor> executor, int threads);  // threads: its concurrency(), checked
    ~ThreadPool();
    ThreadPool(const ThreadPool&) = delete;
    ThreadPool& operator=(const ThreadPool&) = delete;

    int size() const { return executor_ ? executor_threads_ : int(workers_.size()) + 1; }
    // Calls fn(item, thread) for every item in [0, n), items taken in increasing order by
    // whichever thread is free (thread 0 is the caller). Returns when all are done, with the
    // threads' busy time in milliseconds (each thread's time from taking its first item to finding
    // none left, summed; on a host's Executor, the items' times summed); rethrows the first
    // exception (the remaining items are skipped).
    double run(size_t n, const std::function<void(size_t item, int thread)>& fn);

private:
    // How long a thread spins for the next loop (or the last worker) before it sleeps: a draw's
    // phases follow each other within microseconds, and waking a sleeping thread (a halted
    // virtual CPU) takes tens of them.
    static constexpr int spin_us = 50;
    void work(int thread);
    void drain(int thread);  // adds its time to busy_ns_
    // fn(i, thread); its exception, the loop's first, kept in error_, and failed_ set.
    void run_item(const std::function<void(size_t, int)>& fn, size_t i, int thread);

    double run_on_executor(size_t n, const std::function<void(size_t, int)>& fn);

    std::shared_ptr<Executor> executor_;
    int executor_threads_ = 0;
    std::vector<std::thread> workers_;
    std::mutex mutex_;
    std::condition_variable wake_, done_;
    uint64_t generation_ = 0;
    std::atomic<uint64_t> published_{0};  // generation_, read without the lock while spinning
    std::atomic<int> busy_{0};
    bool stop_ = false;
    const std::function<void(size_t, int)>* job_ = nullptr;
    size_t items_ = 0;
    std::atomic<size_t> next_{0};
    std::atomic<int64_t> busy_ns_{0};  // this loop's threads' busy time
    std::atomic<bool> failed_{false};
    std::exception_ptr error_;
};

}  // namespace smash::pipeline::detail
