/* The low-level SMASH API (the paper's section 4): OpenGL-like, C-compatible, prefix `sm`.
 * Every function returns SM_OK or an error code; smGetErrorString() gives the message of this
 * thread's last error. Calls act on the calling thread's current context (smMakeCurrent).
 * The shader API (shaders, attributes, textures) is in <smash/sm_shader.h>, included here. */
#ifndef SMASH_SM_H
#define SMASH_SM_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

typedef struct SmContext SmContext;

/* Error codes. */
#define SM_OK 0
#define SM_INVALID_ENUM 1      /* an unknown mode, function or capability */
#define SM_INVALID_VALUE 2     /* a size, count or pointer out of range */
#define SM_INVALID_OPERATION 3 /* a call out of order (smEnd without smBegin, no context, ...) */
#define SM_SHADER_ERROR 4      /* no bound shader, a unit's capability exceeded, checked-mode mismatch */
#define SM_IO_ERROR 5          /* an EXR file could not be written or read */
#define SM_INTERNAL_ERROR 6    /* a bug in smash */
#define SM_INVALID_NAME 7      /* an attribute, texture or file name unknown, taken or unusable */
/* clang-format off */
#define SM_INVALID_TYPE 8      /* shader operands of the wrong width, kind or type (the C++ DSL's
                                  compile errors, at run time in the shader API) */
/* clang-format on */

/* Primitive modes (GL's values). */
#define SM_TRIANGLES 0x0004
#define SM_TRIANGLE_STRIP 0x0005
#define SM_TRIANGLE_FAN 0x0006

/* smClear masks. */
#define SM_DEPTH_BUFFER_BIT 0x0100
#define SM_COLOR_BUFFER_BIT 0x4000

/* Depth functions. */
#define SM_NEVER 0x0200
#define SM_LESS 0x0201
#define SM_EQUAL 0x0202
#define SM_LEQUAL 0x0203
#define SM_GREATER 0x0204
#define SM_NOTEQUAL 0x0205
#define SM_GEQUAL 0x0206
#define SM_ALWAYS 0x0207

/* smEnable / smDisable, smCullFace, smFrontFace. */
#define SM_CULL_FACE 0x0B44
#define SM_DEPTH_TEST 0x0B71
#define SM_BLEND 0x0BE2
#define SM_SCISSOR_TEST 0x0C11
#define SM_ALPHA_TEST 0x0BC0 /* with smAlphaFunc */
#define SM_FRONT 0x0404
#define SM_BACK 0x0405
#define SM_FRONT_AND_BACK 0x0408
#define SM_CW 0x0900
#define SM_CCW 0x0901

/* Blend equations (smBlendEquation; GL's values). */
#define SM_FUNC_ADD 0x8006
#define SM_MIN 0x8007
#define SM_MAX 0x8008
#define SM_FUNC_SUBTRACT 0x800A
#define SM_FUNC_REVERSE_SUBTRACT 0x800B

/* Blend factors (smBlendFunc; GL's values). */
#define SM_ZERO 0
#define SM_ONE 1
#define SM_SRC_COLOR 0x0300
#define SM_ONE_MINUS_SRC_COLOR 0x0301
#define SM_SRC_ALPHA 0x0302
#define SM_ONE_MINUS_SRC_ALPHA 0x0303
#define SM_DST_ALPHA 0x0304
#define SM_ONE_MINUS_DST_ALPHA 0x0305
#define SM_DST_COLOR 0x0306
#define SM_ONE_MINUS_DST_COLOR 0x0307
#define SM_SRC_ALPHA_SATURATE 0x0308
#define SM_CONSTANT_COLOR 0x8001
#define SM_ONE_MINUS_CONSTANT_COLOR 0x8002
#define SM_CONSTANT_ALPHA 0x8003
#define SM_ONE_MINUS_CONSTANT_ALPHA 0x8004

/* smCreateContext flags. */
#define SM_CONTEXT_CHECKED 0x1 /* the paper's "test mode"; also SMASH_CHECKED=1 in the environment */
#define SM_CONTEXT_MSAA_4X 0x2 /* 4 samples per pixel (ContextOptions::samples = 4) */
#define SM_CONTEXT_MSAA_8X 0x4 /* 8 samples per pixel; with SM_CONTEXT_MSAA_4X: SM_INVALID_VALUE */

/* smWriteEXR flags. */
#define SM_EXR_HALF 0x0  /* RGBA as 16-bit half floats (default) */
#define SM_EXR_FLOAT 0x1 /* RGBA as 32-bit floats */
/* clang-format off */
#define SM_EXR_DEPTH 0x2 /* add the depth as a 32-bit channel: smWriteEXR's is the window depth in [0, 1],
                            named windowDepth; smWriteEXRCamera's is Z, the distance along the view axis */
/* clang-format on */

/* Work done and work skipped, summed since the context was made or smResetStats. */
typedef struct SmStats {
    uint64_t draws;
    uint64_t vertices_shaded;
    uint64_t vertex_words_skipped; /* outputs no fragment shader reads: not computed */
    uint64_t triangles_in;
    uint64_t triangles_nonfinite;     /* NaN or infinite position: dropped */
    uint64_t triangles_offscreen;     /* entirely outside the view volume or the viewport */
    uint64_t triangles_zero_area;     /* zero area after snapping to the sub-pixel grid */
    uint64_t triangles_culled;        /* back- (or front-) facing with culling on */
    uint64_t triangles_no_samples;    /* inside the viewport but covering no pixel centre */
    uint64_t triangles_clipped;       /* crossed the near/far plane or the guard band */
    uint64_t triangles_from_clipping; /* the pieces clipping produced */
    uint64_t triangles_binned;
    uint64_t bin_entries; /* (triangle, tile) pairs */
    uint64_t tiles_visited;
    uint64_t tiles_empty;         /* no triangle touched them (or the scissor excludes them): not visited */
    uint64_t tile_clears_skipped; /* tiles that still held the clear values: not cleared again */
    uint64_t triangles_hidden;    /* the depth buffer nearer than the triangle over its whole
                                     box in a tile: not rasterized there (counted per tile) */
    uint64_t blocks_tested;       /* 4x4 blocks whose coverage was computed */
    uint64_t blocks_shaded;       /* blocks with a lane left after coverage and early z */
    uint64_t fragments_covered;
    uint64_t fragments_early_z_rejected; /* failed the depth test before shading: not shaded */
    uint64_t fragments_overdrawn;        /* passed early z, then covered by a later fragment of the
                                            same tile before shading: not shaded */
    uint64_t fragments_shaded;           /* active lanes the fragment kernel ran */
    uint64_t lanes_shaded;               /* kernel lanes including masked ones (16 per block) */
    uint64_t fragment_kernel_calls;
    uint64_t fragments_depth_failed; /* failed the compositor's depth test after shading */
    uint64_t fragments_written;
    uint64_t interpolations;         /* (fragment, word) pairs interpolated */
    uint64_t interpolations_skipped; /* (fragment, word) pairs the fragment shader never reads */
    uint64_t lanes_loop_limited;     /* vertices and fragments a shader loop forced out at its
                                        iteration limit (set_loop_limit): their outputs are
                                        what the loop held when stopped */
    uint64_t octaves_skipped;        /* (fragment, octave) pairs of fractal/turbulence faded out
                                        in every lane of their SIMD step: noise not evaluated */
    uint64_t blocks_all_samples;     /* multisampled: 4x4 blocks every sample of which the
                                        triangle covers (no coverage per sample computed) */
    uint64_t samples_written;        /* multisampled: samples the compositor wrote */
    uint64_t triangles_below_floor;  /* of triangles_hidden, those skipped before set-up: the
                                        depth buffer nearer over the regions of the tile their
                                        box covers than the depth floor binning gave them */
} SmStats;

int smCreateContext(int width, int height, int threads, unsigned flags, SmContext** context);
int smDestroyContext(SmContext* context);
int smMakeCurrent(SmContext* context);
SmContext* smGetCurrentContext(void);
const char* smGetErrorString(void);

int smBegin(unsigned mode);
int smEnd(void);
int smParam1f(float x);
int smParam2f(float x, float y);
int smParam3f(float x, float y, float z);
int smParam4f(float x, float y, float z, float w);
int smParam1fv(const float* v);
int smParam2fv(const float* v);
int smParam3fv(const float* v);
int smParam4fv(const float* v);
int smVector3fv(const float* v);
int smNormal3fv(const float* v);
int smTexCoord2fv(const float* v);
int smColor3fv(const float* v);
int smColor4fv(const float* v);
int smVertex3f(float x, float y, float z);
int smVertex3fv(const float* v);
int smVertex4f(float x, float y, float z, float w);
int smVertex4fv(const float* v);

/* Vertex arrays: input `index` of the bound vertex shader (declaration order, the position last)
 * reads `size` floats per vertex from `pointer`, `stride` bytes apart (0: tightly packed), for
 * `count` vertices. A draw that reaches past an array's last vertex (an index >= count, or
 * first + count past it) fails with SM_INVALID_VALUE before reading any, and the error string
 * names the draw, the index's position in the list and the array's length. */
int smParamArray(unsigned index, int size, size_t stride, size_t count, const float* pointer);
/* The same for an array of unknown length (the paper's call): a draw is then only refused
 * (SM_INVALID_VALUE) when it reaches more than 2^24 vertices. Prefer smParamArray. */
int smParamPointer(unsigned index, int size, size_t stride, const float* pointer);
int smDrawArrays(unsigned mode, int first, int count);
int smDrawElements(unsigned mode, int count, const uint32_t* indices);

int smClearColor(float r, float g, float b, float a);
int smClearDepth(float depth);
int smClear(unsigned mask);
int smViewport(int x, int y, int width, int height);
int smDepthRange(float near_value, float far_value);
int smDepthFunc(unsigned func);
int smDepthMask(int write);
int smEnable(unsigned capability);
int smDisable(unsigned capability);
int smCullFace(unsigned face);
int smFrontFace(unsigned winding);
int smFinish(void);

/* The compositor, as GL's (smEnable(SM_BLEND), smEnable(SM_SCISSOR_TEST); defaults SM_FUNC_ADD,
 * SM_ONE, SM_ZERO, constant 0, every channel written). Colour is premultiplied by alpha (the
 * OpenEXR convention): "over" is smBlendFunc(SM_ONE, SM_ONE_MINUS_SRC_ALPHA). Nothing is clamped;
 * a pixel's fragments blend in drawing order for any thread count. An unknown equation or factor
 * is SM_INVALID_ENUM; a negative scissor size, or one or a corner beyond 2^30, SM_INVALID_VALUE.
 * smClear clears only the scissor rectangle (while the test is on) and the masked channels. */
int smBlendEquation(unsigned mode);
int smBlendEquationSeparate(unsigned mode_rgb, unsigned mode_alpha);
int smBlendFunc(unsigned src, unsigned dst);
int smBlendFuncSeparate(unsigned src_rgb, unsigned dst_rgb, unsigned src_alpha, unsigned dst_alpha);
int smBlendColor(float r, float g, float b, float a);
int smColorMask(int r, int g, int b, int a);
/* The alpha test (smEnable(SM_ALPHA_TEST); GL's glAlphaFunc, default SM_GEQUAL 0.5 here, as glTF's
 * alphaCutoff): a fragment whose alpha is below ref, or NaN, is discarded before the depth test.
 * Only SM_GEQUAL is supported (any other function is SM_INVALID_ENUM); a NaN ref SM_INVALID_VALUE. */
int smAlphaFunc(unsigned func, float ref);
int smScissor(int x, int y, int width, int height);

/* Read-back, width*height values, row 0 at the bottom (GL's window origin). */
int smReadColor(float* rgba);
int smReadDepth(float* depth);
/* Writes the framebuffer as OpenEXR, atomically (a temporary file, then a rename); the description
   goes to the standard comments attribute. */
int smWriteEXR(const char* path, unsigned flags, const char* description);
/* The same, for a frame seen through world_to_camera (the view matrix) and projection (eye to clip),
   both column-major as in GL: the depth is written as Z, the distance from the camera along its
   view axis (+inf where nothing was drawn), and the matrices as worldToCamera and worldToNDC. */
int smWriteEXRCamera(const char* path, unsigned flags, const char* description, const float world_to_camera[16],
                     const float projection[16]);

int smGetStats(SmStats* stats);
int smResetStats(void);

#ifdef __cplusplus
}
#endif

#include "smash/sm_shader.h"

#endif /* SMASH_SM_H */
