/* A shader pair defined with the low-level C calls (<smash/sm.h>), compiled as C: a tinted,
 * projected quad drawn with smDrawElements into a 64x64 framebuffer. Checks the centre pixel
 * against the colour the shaders compute and a corner against the clear colour; writes the frame
 * as OpenEXR when given a path. Exit status 0 when the pixels are right. */
#include <math.h>
#include <stdio.h>

#include <smash/sm.h>

/* Every call returns an error code; this example stops at the first failure with its message. */
#define CHECK(call)                                                                            \
    do {                                                                                       \
        int rc_ = (call);                                                                      \
        if (rc_ != SM_OK) {                                                                    \
            fprintf(stderr, "c_shader: %s failed (%d): %s\n", #call, rc_, smGetErrorString()); \
            return 1;                                                                          \
        }                                                                                      \
    } while (0)

enum { W = 64, H = 64 };

/* The vertex shader: pd = xform * p (a Point3 gets w = 1), oc = c * tint. */
static int define_vertex_shader(unsigned* shader) {
    unsigned c, p, oc, pd, v, tint;
    CHECK(smBeginShader(0, "c_tint0", shader));
    CHECK(smDeclare(SM_INPUT, SM_COLOR, 3, "c", &c)); /* packet inputs, in order */
    CHECK(smDeclare(SM_INPUT, SM_POINT, 3, "p", &p));
    CHECK(smDeclare(SM_OUTPUT, SM_COLOR, 3, "oc", &oc)); /* packet outputs, in order */
    CHECK(smDeclare(SM_OUTPUT, SM_POINT, 4, "pd", &pd));
    CHECK(smMatrixTimes("xform", SM_MATRIX_PLAIN, p, &v));
    CHECK(smAssign(pd, v));
    CHECK(smReadAttribute("tint", &tint));
    CHECK(smOp2(SM_OP_MUL, c, tint, &v));
    CHECK(smAssign(oc, v));
    return smEndShader();
}

/* The fragment shader: fc = clamp(ec, 0, 1) squared where its red exceeds 0.5, else ec itself;
 * depth and position passed through. */
static int define_fragment_shader(unsigned* shader) {
    unsigned ec, pdz, pdxy, fc, fpdz, fpdxy, zero, one, half, clamped, sq, red, brighter, v;
    const int x = 0;
    CHECK(smBeginShader(1, "c_tint1", shader));
    CHECK(smDeclare(SM_INPUT, SM_COLOR, 3, "ec", &ec));
    CHECK(smDeclare(SM_INPUT, SM_PARAM, 1, "pdz", &pdz));
    CHECK(smDeclare(SM_INPUT, SM_PARAM2US, 2, "pdxy", &pdxy));
    CHECK(smDeclare(SM_OUTPUT, SM_COLOR, 3, "fc", &fc));
    CHECK(smDeclare(SM_OUTPUT, SM_PARAM, 1, "fpdz", &fpdz));
    CHECK(smDeclare(SM_OUTPUT, SM_PARAM2US, 2, "fpdxy", &fpdxy));
    CHECK(smConstant1f(0.0f, &zero));
    CHECK(smConstant1f(1.0f, &one));
    CHECK(smConstant1f(0.5f, &half));
    CHECK(smOp3(SM_OP_CLAMP, ec, zero, one, &clamped));
    CHECK(smOp2(SM_OP_MUL, clamped, clamped, &sq));
    CHECK(smSwizzle(ec, 1, &x, &red));
    CHECK(smOp2(SM_OP_GT, red, half, &brighter));
    CHECK(smOp3(SM_OP_SELECT, brighter, sq, ec, &v));
    CHECK(smAssign(fc, v));
    CHECK(smAssign(fpdz, pdz));
    CHECK(smAssign(fpdxy, pdxy));
    return smEndShader();
}

int main(int argc, char** argv) {
    /* Attributes live by name; shaders read them when bound. */
    const float tint[3] = {0.9f, 0.5f, 0.25f};
    /* Row-major: x and y scaled by 0.5, z moved to 0.5, w = 1. */
    const float xform[16] = {0.5f, 0, 0, 0, 0, 0.5f, 0, 0, 0, 0, 1, 0.5f, 0, 0, 0, 1};
    /* Interleaved colour (3) and position (3) per vertex: a quad of two triangles. */
    const float vertices[4 * 6] = {1, 1, 1, -1, -1, 0, 1, 1, 1, 1, -1, 0, 1, 1, 1, 1, 1, 0, 1, 1, 1, -1, 1, 0};
    const uint32_t indices[6] = {0, 1, 2, 0, 2, 3};
    float rgba[W * H * 4];
    unsigned vs, fs;
    SmContext* context;
    const float* centre;
    const float* corner;
    float expected[3];
    int k;

    CHECK(smCreateAttribute("tint", SM_COLOR, 3));
    CHECK(smSetAttributefv("tint", 3, tint));
    CHECK(smCreateMatrixAttribute("xform", SM_PROJECTIVE_4X4));
    CHECK(smSetAttributefv("xform", 16, xform));
    if (define_vertex_shader(&vs) != SM_OK || define_fragment_shader(&fs) != SM_OK) {
        fprintf(stderr, "c_shader: defining the shaders failed: %s\n", smGetErrorString());
        return 1;
    }

    CHECK(smCreateContext(W, H, 1, 0, &context));
    CHECK(smMakeCurrent(context));
    CHECK(smBindShader(vs));
    CHECK(smBindShader(fs));
    CHECK(smClearColor(0, 0, 0, 1));
    CHECK(smClear(SM_COLOR_BUFFER_BIT | SM_DEPTH_BUFFER_BIT));
    CHECK(smEnable(SM_DEPTH_TEST));
    CHECK(smParamArray(0, 3, 6 * sizeof(float), 4, vertices));
    CHECK(smParamArray(1, 3, 6 * sizeof(float), 4, vertices + 3));
    CHECK(smDrawElements(SM_TRIANGLES, 6, indices));
    CHECK(smReadColor(rgba));
    if (argc > 1) CHECK(smWriteEXR(argv[1], SM_EXR_FLOAT, "c_shader example"));

    /* The quad covers the middle half of the viewport. Red 0.9 > 0.5: the colour is squared. */
    centre = rgba + 4 * ((H / 2) * W + W / 2);
    corner = rgba + 4 * (2 * W + 2);
    for (k = 0; k < 3; ++k) expected[k] = tint[k] * tint[k];
    for (k = 0; k < 3; ++k)
        if (fabsf(centre[k] - expected[k]) > 1e-5f || corner[k] != 0.0f) {
            fprintf(stderr, "c_shader: channel %d: centre %g (expected %g), corner %g (expected 0)\n", k, centre[k],
                    expected[k], corner[k]);
            return 1;
        }
    printf("c_shader: centre pixel %g %g %g as computed\n", centre[0], centre[1], centre[2]);

    CHECK(smMakeCurrent(NULL));
    CHECK(smDestroyContext(context));
    CHECK(smDeleteShader(vs));
    CHECK(smDeleteShader(fs));
    CHECK(smDestroyAttribute("tint"));
    CHECK(smDestroyAttribute("xform"));
    return 0;
}
