// The host's scheduler (ContextOptions::executor): frames bit-identical to smash's own threads
// whatever order and threads the executor runs the items on, no thread of smash's own, errors
// from inside a loop rethrown, and executors that break their contract refused.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <random>
#include <thread>

#include "pipeline/pipeline_helpers.hpp"
#include "smash/error.hpp"
#include "sphere_scene.hpp"

using namespace smash;
using namespace smash::pipeline;
using namespace smash::test;

namespace {

// Runs each loop on `threads` fresh std::threads, the items in a shuffled order, thread index k
// on the k-th of them: nothing like smash's own pool.
class ShufflingExecutor final : public Executor {
public:
    explicit ShufflingExecutor(int threads, int bad_thread = -1) : threads_(threads), bad_thread_(bad_thread) {}
    int concurrency() const override { return threads_; }
    void parallel_for(size_t n, const std::function<void(size_t, int)>& fn) override {
        ++loops;
        std::vector<size_t> order(n);
        for (size_t i = 0; i < n; ++i) order[i] = i;
        std::shuffle(order.begin(), order.end(), rng_);
        std::atomic<size_t> next{0};
        std::vector<std::thread> team;
        for (int t = 0; t < threads_; ++t)
            team.emplace_back([&, t] {
                for (size_t i; (i = next.fetch_add(1)) < n;) fn(order[i], bad_thread_ >= 0 ? bad_thread_ : t);
            });
        for (std::thread& th : team) th.join();
    }
    std::atomic<int> loops{0};

private:
    int threads_, bad_thread_;
    std::mt19937 rng_{11};
};

struct Frame {
    std::vector<float> color, depth;
};

Frame sphere_frame(ContextOptions o) {
    examples::SphereScene scene;
    o.width = 320, o.height = 180, o.tile_size = 16;
    Context ctx(o);
    scene.bind(ctx);
    scene.frame(ctx);
    return {copy_of(ctx.framebuffer().color()), copy_of(ctx.framebuffer().depth())};
}

}  // namespace

TEST(Executor, FramesAreTheBitsOfSmashsOwnThreads) {
    ContextOptions own;
    own.threads = 2;
    const Frame want = sphere_frame(own);
    for (int threads : {1, 3}) {
        auto executor = std::make_shared<ShufflingExecutor>(threads);
        ContextOptions o;
        o.executor = executor;
        o.threads = 7;  // ignored
        const Frame got = sphere_frame(o);
        EXPECT_TRUE(same_bits(want.color, got.color)) << threads << " executor threads";
        EXPECT_TRUE(same_bits(want.depth, got.depth)) << threads << " executor threads";
        EXPECT_GT(executor->loops.load(), 2) << "the vertex stage, binning and the tiles all ran on it";
    }
}

TEST(Executor, TheContextsThreadsAreTheExecutors) {
    ContextOptions o;
    o.executor = std::make_shared<ShufflingExecutor>(5);
    Context ctx(o);
    EXPECT_EQ(ctx.threads(), 5);
}

TEST(Executor, ConcurrencyOutOfRangeIsRefused) {
    for (int bad : {0, -1, 5000}) {
        ContextOptions o;
        o.executor = std::make_shared<ShufflingExecutor>(bad);
        try {
            Context ctx(o);
            ADD_FAILURE() << "concurrency " << bad << " was taken";
        } catch (const Error& e) {
            EXPECT_NE(std::string(e.what()).find("concurrency() is " + std::to_string(bad)), std::string::npos)
                << e.what();
        }
    }
}

// An executor that passes a thread index outside its concurrency would share another thread's
// state: the draw stops with an error naming it.
TEST(Executor, AThreadIndexOutsideTheConcurrencyIsAnError) {
    SmBindShader(pass_vertex_shader());
    SmBindShader(uv_fragment_shader());
    ContextOptions o;
    o.width = 64, o.height = 64, o.tile_size = 16;
    o.executor = std::make_shared<ShufflingExecutor>(2, 2);
    Context ctx(o);
    const std::vector<V> tri = {{0, 0, -1, -1, 0, 1}, {1, 0, 1, -1, 0, 1}, {0, 1, -1, 1, 0, 1}};
    try {
        draw(ctx, tri);
        ADD_FAILURE() << "the draw ran on a bad thread index";
    } catch (const Error& e) {
        EXPECT_NE(std::string(e.what()).find("passed thread 2, outside its concurrency() of 2"), std::string::npos)
            << e.what();
    }
}
