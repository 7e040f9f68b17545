// Vertex arrays carry their length: draws reaching past them are refused before any vertex is read
// or the vertex store grows (C++ and C API), and arrays of unknown length cannot make a stray
// index allocate gigabytes; INT_MIN viewports are refused like any out-of-range one. Arrays of
// any layout are read as the same vertices, and not past their last component.
#include <gtest/gtest.h>

#include <sys/mman.h>
#include <unistd.h>

#include <climits>
#include <random>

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

// The vertex stage reads arrays of any layout as the same vertices: separate tightly packed
// arrays, interleaved ones, and strides padded to 11 floats, with 393 and 1 203 vertices (a batch
// and part of one; 8-vertex tiles and a tail). Each array ends at a page the process may not
// read, so a read past its last vertex's last component is a crash here, not only under ASan.
// Drawn with draw_arrays: the same bits as immediate mode.
TEST(VertexArrayLayouts, AnyStrideReadsTheSameVerticesAndNothingPastTheLastComponent) {
    std::mt19937 rng(41);
    std::uniform_real_distribution<float> unit(0, 1);
    const long page = sysconf(_SC_PAGESIZE);
    for (size_t count : {size_t(393), size_t(1203)}) {
        std::vector<V> v;
        for (size_t i = 0; i < count; ++i)
            v.push_back({unit(rng), unit(rng), 2 * unit(rng) - 1, 2 * unit(rng) - 1, 2 * unit(rng) - 1, 1});
        pipeline::Context imm = make_context(48, 40, 2, 16);
        imm.bind(pass_vertex_shader());
        imm.bind(uv_fragment_shader());
        draw(imm, v);
        const std::vector<float> want = copy_of(imm.framebuffer().color());
        // Floats per vertex of the texture coordinate's and the position's arrays.
        for (const auto& [su, sp] : {std::pair<size_t, size_t>{2, 4}, {6, 6}, {11, 11}, {3, 5}}) {
            // Each array in its own mapping, its last float just before a page with no access.
            struct Placed {
                void* map;
                size_t bytes;
                const float* data;
            };
            const auto place = [&](size_t stride, int size, auto fill) {
                const size_t floats = (count - 1) * stride + size_t(size);
                const size_t bytes = (floats * sizeof(float) + size_t(page) - 1) / size_t(page) * size_t(page);
                void* m =
                    mmap(nullptr, bytes + size_t(page), PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
                EXPECT_NE(m, MAP_FAILED);
                EXPECT_EQ(mprotect(static_cast<char*>(m) + bytes, size_t(page), PROT_NONE), 0);
                float* const a = reinterpret_cast<float*>(static_cast<char*>(m) + bytes) - floats;
                for (size_t i = 0; i < count; ++i) fill(a + i * stride, v[i]);
                return Placed{m, bytes + size_t(page), a};
            };
            const Placed uv = place(su, 2, [](float* p, const V& x) { p[0] = x.u, p[1] = x.v; });
            const Placed pos =
                place(sp, 4, [](float* p, const V& x) { p[0] = x.x, p[1] = x.y, p[2] = x.z, p[3] = x.w; });
            pipeline::Context c = make_context(48, 40, 2, 16);
            c.bind(pass_vertex_shader());
            c.bind(uv_fragment_shader());
            c.param_pointer(0, 2, su * sizeof(float), uv.data, count);
            c.param_pointer(1, 4, sp * sizeof(float), pos.data, count);
            c.draw_arrays(Primitive::Triangles, 0, int(count));
            EXPECT_TRUE(same_bits(copy_of(c.framebuffer().color()), want))
                << count << " vertices, strides " << su << " and " << sp;
            munmap(uv.map, uv.bytes);
            munmap(pos.map, pos.bytes);
        }
    }
}
