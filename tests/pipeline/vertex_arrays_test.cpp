// Vertex arrays carry their length: draws reaching past them are refused before any vertex is read
// or the vertex store grows (C++ and C API), and arrays of unknown length cannot make a stray
// index allocate gigabytes; INT_MIN viewports are refused like any out-of-range one.
#include <gtest/gtest.h>

#include <climits>

#include "pipeline/child_process.hpp"
#include "pipeline/pipeline_helpers.hpp"

using namespace smash;
using namespace smash::test;
using pipeline::Primitive;

namespace {

struct VertexArrays : ::testing::Test {
    pipeline::Context ctx = make_context(32, 32, 2, 16);
    // Interleaved u, v, x, y, z, w: the lower-left half of the viewport.
    std::vector<float> verts = {0, 0, -1, -1, 0, 1, 1, 0, 1, -1, 0, 1, 0, 1, -1, 1, 0, 1};
    void SetUp() override {
        ctx.bind(pass_vertex_shader());
        ctx.bind(uv_fragment_shader());
    }
    void arrays(size_t vertices) {
        ctx.param_pointer(0, 2, 24, verts.data(), vertices);
        ctx.param_pointer(1, 4, 24, verts.data() + 2, vertices);
    }
    template <class F>
    std::string error(F&& f) {
        try {
            f();
        } catch (const Error& e) {
            return e.what();
        }
        return "no error";
    }
};

}  // namespace

TEST_F(VertexArrays, IndicesPastTheArraysAreRefusedNamingTheDrawPositionAndLength) {
    arrays(3);
    const uint32_t good[] = {2, 0, 1}, bad[] = {0, 1, 5};
    ctx.draw_elements(Primitive::Triangles, 3, good);
    const std::vector<float> drawn = copy_of(ctx.framebuffer().color());
    const uint64_t draws = ctx.stats().draws, shaded = ctx.stats().vertices_shaded;
    ctx.clear(true, true);
    const std::string e = error([&] { ctx.draw_elements(Primitive::Triangles, 3, bad); });
    EXPECT_NE(e.find("smDrawElements (array draw 2 of this context)"), std::string::npos) << e;
    EXPECT_NE(e.find("index 5 at position 2 of the index list"), std::string::npos) << e;
    EXPECT_NE(e.find("holds 3 vertices (0 to 2)"), std::string::npos) << e;
    EXPECT_EQ(ctx.stats().draws, draws) << "the refused draw ran";
    EXPECT_EQ(ctx.stats().vertices_shaded, shaded);

    const std::string a = error([&] { ctx.draw_arrays(Primitive::Triangles, 1, 3); });
    EXPECT_NE(a.find("smDrawArrays (array draw 3 of this context): vertices 1 to 3"), std::string::npos) << a;
    EXPECT_NE(a.find("holds 3 vertices"), std::string::npos) << a;

    // The shortest array decides, and a draw within the lengths draws as before.
    ctx.param_pointer(1, 4, 24, verts.data() + 2, 2);
    const std::string shortest = error([&] { ctx.draw_elements(Primitive::Triangles, 3, good); });
    EXPECT_NE(shortest.find("input 1 '"), std::string::npos) << shortest;
    EXPECT_NE(shortest.find("array holds 2 vertices"), std::string::npos) << shortest;
    arrays(3);
    ctx.clear(true, true);
    ctx.draw_elements(Primitive::Triangles, 3, good);
    EXPECT_TRUE(same_bits(ctx.framebuffer().color(), drawn));
}

TEST_F(VertexArrays, ArraysOfUnknownLengthCannotMakeAStrayIndexAllocateGigabytes) {
    // One thread: the child below has no worker threads (a fork keeps only the caller).
    pipeline::Context one = make_context(32, 32, 1, 16);
    one.bind(pass_vertex_shader());
    one.bind(uv_fragment_shader());
    one.param_pointer(0, 2, 24, verts.data());
    one.param_pointer(1, 4, 24, verts.data() + 2);
    // The old form still draws.
    const uint32_t good[] = {2, 0, 1};
    one.draw_elements(Primitive::Triangles, 3, good);
    EXPECT_EQ(one.stats().draws, 1u);
    // Run where 256 MiB more address space is all there is: a vertex store for 10^9 or 2^32
    // vertices would throw bad_alloc there (or take minutes and 15 GB here).
    for (uint32_t stray : {1000000000u, 0xffffffffu}) {
        const uint32_t idx[] = {0, stray, 1};
        const std::string v = in_child(RLIMIT_AS, address_space_in_use() + (rlim_t(256) << 20),
                                       [&] { one.draw_elements(Primitive::Triangles, 3, idx); });
        EXPECT_EQ(v.rfind("Error: smDrawElements", 0), 0u) << v;
        EXPECT_NE(v.find("index " + std::to_string(stray) + " at position 1"), std::string::npos) << v;
        EXPECT_NE(v.find("unknown length"), std::string::npos) << v;
    }
}

TEST_F(VertexArrays, TheCApiTakesLengthsAndRefusesIndicesPastThem) {
    SmContext* c = nullptr;
    ASSERT_EQ(smCreateContext(32, 32, 1, 0, &c), SM_OK);
    ASSERT_EQ(smMakeCurrent(c), SM_OK);
    SmBindShader(pass_vertex_shader());
    SmBindShader(uv_fragment_shader());
    ASSERT_EQ(smParamArray(0, 2, 24, 3, verts.data()), SM_OK);
    ASSERT_EQ(smParamArray(1, 4, 24, 3, verts.data() + 2), SM_OK);
    const uint32_t good[] = {2, 0, 1}, bad[] = {0, 3, 1};
    EXPECT_EQ(smDrawElements(SM_TRIANGLES, 3, good), SM_OK);
    EXPECT_EQ(smDrawElements(SM_TRIANGLES, 3, bad), SM_INVALID_VALUE);
    const std::string e = smGetErrorString();
    EXPECT_NE(e.find("index 3 at position 1 of the index list"), std::string::npos) << e;
    EXPECT_NE(e.find("holds 3 vertices"), std::string::npos) << e;
    EXPECT_EQ(smDrawArrays(SM_TRIANGLES, 0, 4), SM_INVALID_VALUE);
    EXPECT_EQ(smDrawArrays(SM_TRIANGLES, 0, 3), SM_OK);
    smMakeCurrent(nullptr);
    smDestroyContext(c);
}

TEST_F(VertexArrays, ViewportAtIntMinIsRefused) {
    for (int v : {INT_MIN, -65537, INT_MAX}) {
        EXPECT_THROW(ctx.viewport(v, 0, 8, 8), Error) << v;
        EXPECT_THROW(ctx.viewport(0, v, 8, 8), Error) << v;
    }
    ctx.viewport(-65536, 65536, 8, 8);
}
