#include "thread_pool.hpp"

#include <chrono>
#include <string>

#include "smash/error.hpp"

namespace smash::pipeline::detail {

ThreadPool::ThreadPool(int threads) {
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { work(t); });
}

ThreadPool::ThreadPool(std::shared_ptr<Executor> executor, int threads)
    : executor_(std::move(executor)), executor_threads_(threads) {}

// The executor runs the items through run_item, as smash's own threads do: the first exception is
// kept (the rest of the items are skipped) and rethrown here, and a thread index outside the
// executor's concurrency is refused before it could touch another thread's state.
namespace {

int64_t now_ns() {
    return std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now().time_since_epoch())
        .count();
}

}  // namespace

double ThreadPool::run_on_executor(size_t n, const std::function<void(size_t, int)>& fn) {
    {
        std::lock_guard lock(mutex_);
        failed_ = false;
        error_ = nullptr;
    }
    busy_ns_ = 0;
    const int threads = executor_threads_;
    const std::function<void(size_t, int)> checked = [&](size_t item, int thread) {
        if (thread < 0 || thread >= threads)
            throw Error("ContextOptions::executor: parallel_for passed thread " + std::to_string(thread) +
                        ", outside its concurrency() of " + std::to_string(threads));
        fn(item, thread);
    };
    executor_->parallel_for(n, [&](size_t item, int thread) {
        if (failed_.load(std::memory_order_relaxed)) return;
        const int64_t t0 = now_ns();
        run_item(checked, item, thread);
        busy_ns_.fetch_add(now_ns() - t0, std::memory_order_relaxed);
    });
    std::exception_ptr error;
    {
        std::lock_guard lock(mutex_);
        error = error_;
        error_ = nullptr;
    }
    if (error) std::rethrow_exception(error);
    return double(busy_ns_.load()) * 1e-6;
}

ThreadPool::~ThreadPool() {
    {
        std::lock_guard lock(mutex_);
        stop_ = true;
    }
    wake_.notify_all();
    for (auto& w : workers_) w.join();
}

void ThreadPool::drain(int thread) {
    const int64_t t0 = now_ns();
    for (;;) {
        if (failed_.load(std::memory_order_relaxed)) break;
        const size_t i = next_.fetch_add(1, std::memory_order_relaxed);
        if (i >= items_) break;
        run_item(*job_, i, thread);
    }
    busy_ns_.fetch_add(now_ns() - t0, std::memory_order_relaxed);
}

void ThreadPool::run_item(const std::function<void(size_t, int)>& fn, size_t i, int thread) {
    try {
        fn(i, thread);
    } catch (...) {
        std::lock_guard lock(mutex_);
        if (!error_) error_ = std::current_exception();
        failed_ = true;
    }
}

namespace {

// Spins up to ThreadPool::spin_us until ready() holds; whether it did.
template <class Ready>
bool spin_until(Ready ready, int us) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::microseconds(us);
    for (int n = 0;; ++n) {
        if (ready()) return true;
#if defined(__x86_64__) || defined(__i386__)
        __builtin_ia32_pause();
#endif
        if (n % 64 == 63 && std::chrono::steady_clock::now() > end) return false;
    }
}

}  // namespace

void ThreadPool::work(int thread) {
    uint64_t seen = 0;
    for (;;) {
        spin_until([&] { return published_.load(std::memory_order_acquire) != seen; }, spin_us);
        {
            std::unique_lock lock(mutex_);
            wake_.wait(lock, [&] { return stop_ || generation_ != seen; });
            if (stop_) return;
            seen = generation_;
        }
        drain(thread);
        if (busy_.fetch_sub(1, std::memory_order_acq_rel) == 1) {
            std::lock_guard lock(mutex_);
            done_.notify_all();
        }
    }
}

double ThreadPool::run(size_t n, const std::function<void(size_t, int)>& fn) {
    if (n == 0) return 0;
    if (executor_) return run_on_executor(n, fn);
    if (workers_.empty() || n == 1) {
        const int64_t t0 = now_ns();
        for (size_t i = 0; i < n; ++i) fn(i, 0);
        return double(now_ns() - t0) * 1e-6;
    }
    {
        std::lock_guard lock(mutex_);
        job_ = &fn;
        items_ = n;
        next_ = 0;
        failed_ = false;
        error_ = nullptr;
        busy_ns_ = 0;
        busy_ = int(workers_.size());
        ++generation_;
        published_.store(generation_, std::memory_order_release);
    }
    wake_.notify_all();
    drain(0);
    spin_until([&] { return busy_.load(std::memory_order_acquire) == 0; }, spin_us);
    std::exception_ptr error;
    {
        std::unique_lock lock(mutex_);
        done_.wait(lock, [&] { return busy_.load(std::memory_order_acquire) == 0; });
        job_ = nullptr;
        error = error_;
        error_ = nullptr;
    }
    if (error) std::rethrow_exception(error);
    return double(busy_ns_.load()) * 1e-6;
}

}  // namespace smash::pipeline::detail
