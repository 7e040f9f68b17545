/* The low-level shader API (the SMASH paper's section 2): shaders defined by C calls, in the style of
 * EXT_vertex_shader, building the same IR the C++ DSL builds. Included by <smash/sm.h>; see
 * docs/c-api.md. Every function returns SM_OK or an error code (smGetErrorString() gives this
 * thread's message). Shaders, variables and values are unsigned handles from one counter, so a
 * handle of the wrong sort is recognised; attributes and textures are named. */
#ifndef SMASH_SM_SHADER_H
#define SMASH_SM_SHADER_H

#include <stddef.h>
#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Storage kinds (smDeclare). Inputs are read from the packet and outputs written to it in
 * declaration order; registers are temporaries. */
#define SM_INPUT 0x5001
#define SM_OUTPUT 0x5002
#define SM_REGISTER 0x5003

/* Semantics: how matrices act on a value (a Point translates, a Normal is a row vector) and what
 * arithmetic means (Point - Point is a Vector), as the C++ types. SM_PARAM2US: two 16-bit values
 * in one packet word (components must be 2; inputs and outputs only). */
#define SM_PARAM 0x5101
#define SM_POINT 0x5102
#define SM_VECTOR 0x5103
#define SM_NORMAL 0x5104
#define SM_COLOR 0x5105
#define SM_TEXCOORD 0x5106
#define SM_PARAM2US 0x5107

/* Opcodes (smOp*). Operand counts in brackets; "broadcast": a 1-component operand is widened to
 * the other operands' width, as the C++ operators do. */
#define SM_OP_NEG 0x5201       /* [1] -a */
#define SM_OP_ADD 0x5202       /* [2] a + b, broadcast; Point + Point is refused */
#define SM_OP_SUB 0x5203       /* [2] a - b, broadcast; Point - Point is a Vector */
#define SM_OP_MUL 0x5204       /* [2] componentwise, broadcast */
#define SM_OP_DIV 0x5205       /* [2] componentwise, broadcast */
#define SM_OP_ABS 0x5206       /* [1] */
#define SM_OP_FLOOR 0x5207     /* [1] */
#define SM_OP_FRAC 0x5208      /* [1] a - floor(a), in [0, 1) */
#define SM_OP_MIN 0x5209       /* [2] broadcast */
#define SM_OP_MAX 0x520A       /* [2] broadcast */
#define SM_OP_CLAMP 0x520B     /* [3] clamp(x, lo, hi), broadcast */
#define SM_OP_LERP 0x520C      /* [3] lerp(a, b, t) = a + t*(b - a), broadcast */
#define SM_OP_SQRT 0x520D      /* [1] */
#define SM_OP_RSQRT 0x520E     /* [1] */
#define SM_OP_EXP 0x520F       /* [1] */
#define SM_OP_EXP2 0x5210      /* [1] */
#define SM_OP_LOG 0x5211       /* [1] */
#define SM_OP_LOG2 0x5212      /* [1] */
#define SM_OP_SIN 0x5213       /* [1] */
#define SM_OP_COS 0x5214       /* [1] */
#define SM_OP_POW 0x5215       /* [2] broadcast */
#define SM_OP_DOT 0x5216       /* [2] equal widths; a 1-component Param (C++: a | b) */
#define SM_OP_CROSS 0x5217     /* [2] 3-component operands; a Vector (C++: a & b) */
#define SM_OP_LENGTH 0x5218    /* [1] a 1-component Param */
#define SM_OP_NORMALIZE 0x5219 /* [1] the zero vector stays zero */
#define SM_OP_NOISE 0x521A     /* [1] Perlin's improved noise of a 1-4 component point: a Param */
#define SM_OP_LT 0x521B        /* [2] a < b per component, broadcast: a condition */
#define SM_OP_LE 0x521C        /* [2] */
#define SM_OP_GT 0x521D        /* [2] */
#define SM_OP_GE 0x521E        /* [2] */
#define SM_OP_EQ 0x521F        /* [2] */
#define SM_OP_NE 0x5220        /* [2] */
#define SM_OP_AND 0x5221       /* [2] conditions of one width (both always evaluated) */
#define SM_OP_OR 0x5222        /* [2] */
#define SM_OP_NOT 0x5223       /* [1] a condition */
#define SM_OP_SELECT 0x5224    /* [3] select(c, a, b): a where c holds, else b (C++ cond()) */
#define SM_OP_PROJNORM 0x5225  /* [1] (x/w, y/w, z/w, 1) of a Point4; (x, y, z, 1) of a Point3 */
#define SM_OP_TAN 0x5226       /* [1] */

/* Matrix attribute shapes (smCreateMatrixAttribute) and the forms a shader reads them in. */
#define SM_AFFINE_3X4 0x5301 /* last row 0 0 0 1: keeps a 3-component value 3-component */
#define SM_PROJECTIVE_4X4 0x5302
#define SM_MATRIX_4X4 0x5303
#define SM_MATRIX_PLAIN 0x5311
#define SM_MATRIX_TRANSPOSE 0x5312
#define SM_MATRIX_INVERSE 0x5313
#define SM_MATRIX_INVERSE_TRANSPOSE 0x5314
#define SM_MATRIX_ADJOINT 0x5315
#define SM_MATRIX_ADJOINT_TRANSPOSE 0x5316

/* Textures: kinds and sampler state (fixed at creation: kernels are specialised on it). */
#define SM_TEXTURE_1D 0x5401
#define SM_TEXTURE_2D 0x5402
#define SM_TEXTURE_3D 0x5403
#define SM_TEXTURE_CUBE 0x5404
#define SM_REPEAT 0x5411
#define SM_CLAMP 0x5412
#define SM_MIRROR 0x5413
#define SM_NEAREST 0x5421
#define SM_LINEAR 0x5422
#define SM_MIP_NONE 0x5431
#define SM_MIP_NEAREST 0x5432
#define SM_MIP_LINEAR 0x5433
#define SM_TEXELS_FLOAT32 0x5441
#define SM_TEXELS_UNORM8 0x5442 /* stored as 8-bit RGBA: values round to v / 255 */

typedef struct SmTextureSampler {
    unsigned wrap[3]; /* per axis: SM_REPEAT, SM_CLAMP or SM_MIRROR */
    unsigned filter;  /* SM_NEAREST or SM_LINEAR */
    unsigned mip;     /* SM_MIP_NONE, SM_MIP_NEAREST or SM_MIP_LINEAR (trilinear) */
    unsigned format;  /* SM_TEXELS_FLOAT32 or SM_TEXELS_UNORM8 */
} SmTextureSampler;

/* ---- Shaders. One shader is captured per thread at a time. */
/* Starts a shader for pipeline depth `depth` (0: vertex unit, 1: fragment unit); name may be NULL. */
int smBeginShader(int depth, const char* name, unsigned* shader);
/* Ends it: parses the statements, optimises, verifies. Unclosed control tokens are refused and the
 * shader stays open (close them and call again); a parse error ends the capture with no program. */
int smEndShader(void);
/* Frees a shader handle (the shader being captured: abandons the capture). Bound copies stay bound. */
int smDeleteShader(unsigned shader);
/* Binds a shader at its depth, as SmBindShader: every attribute and texture it uses must load. */
int smBindShader(unsigned shader);
/* Shader files (docs/shader-files.md), as SmShader::save / SmShader::load. SM_IO_ERROR: the file
 * cannot be written or read, or is not a valid shader file; SM_INVALID_NAME: an attribute or
 * texture it binds is unnamed (save), or missing, ambiguous or of another size or sampler here. */
int smSaveShader(unsigned shader, const char* path);
int smLoadShader(const char* path, unsigned* shader);
/* The optimised IR's text (SmShader::dump), NUL-terminated; *length (if given) gets its length
 * without the NUL, also when `size` is too small (then nothing is written: SM_INVALID_VALUE). */
int smGetShaderText(unsigned shader, char* buffer, size_t size, size_t* length);

/* ---- Declarations, in packet order. `name` may be NULL. */
int smDeclare(unsigned storage, unsigned semantic, int components, const char* name, unsigned* variable);

/* ---- Values. A variable handle used as an operand reads the variable at that call (its value
 * then), as using a C++ variable does. */
int smConstant(unsigned semantic, int components, const float* values, unsigned* value);
int smConstant1f(float x, unsigned* value); /* a C++ number: a 1-component Param */
/* A tuple from parts whose components add up to 1..4 (C++: SmColor3f(a, b, c)). */
int smConstruct(unsigned semantic, int count, const unsigned* parts, unsigned* value);
/* Components of a value (C++: v(0, 2), v.x()); count 1..4, each 0..width-1. */
int smSwizzle(unsigned operand, int count, const int* components, unsigned* value);
int smOp(unsigned opcode, int count, const unsigned* operands, unsigned* value);
int smOp1(unsigned opcode, unsigned a, unsigned* value);
int smOp2(unsigned opcode, unsigned a, unsigned b, unsigned* value);
int smOp3(unsigned opcode, unsigned a, unsigned b, unsigned c, unsigned* value);
/* A tuple attribute's value (read from constant registers when the shader is bound). */
int smReadAttribute(const char* name, unsigned* value);
/* M * v with v a column (C++: m * v) and v * M with v a row (C++: v * m), M in `form`. An affine
 * matrix (plain or inverse) keeps a 3-component value 3-component; a 3-component Point gets
 * w = 1, other 3-component values w = 0; a Normal is refused on the right of a matrix (write
 * smTimesMatrix(n, m, SM_MATRIX_INVERSE)); a 3-component Normal or Vector on the left meets only
 * the upper 3x3 block. */
int smMatrixTimes(const char* matrix, unsigned form, unsigned vector, unsigned* value);
int smTimesMatrix(unsigned vector, const char* matrix, unsigned form, unsigned* value);
/* tex[coord] (C++: tex[u]): a Color of the texture's channels. In a fragment shader a MIP-mapped
 * texture picks its level from the coordinate's derivatives; elsewhere level 0. */
int smTexture(const char* texture, unsigned coord, unsigned* value);
/* tex(coord, level): at an explicit (1-component) MIP level, in any stage. */
int smTextureLevel(const char* texture, unsigned coord, unsigned level, unsigned* value);

/* ---- Statements. */
/* variable = value; a 1-component value broadcasts (C++: v = 0.5). */
int smAssign(unsigned variable, unsigned value);
/* Control tokens; conditions are 1-component comparisons (SM_OP_LT ...). A for loop is
 * smFor(cond) body smForStep() increment smEndFor(), with the init statements before smFor and
 * the condition computed just before it (C++ SmFOR(init, cond, inc) records the same);
 * smForStep may be left out when there is no increment. */
int smIf(unsigned condition);
int smElseIf(unsigned condition);
int smElse(void);
int smEndIf(void);
int smWhile(unsigned condition);
int smEndWhile(void);
int smDo(void);
int smUntil(unsigned condition);
int smFor(unsigned condition);
int smForStep(void);
int smEndFor(void);
int smBreak(void);
int smContinue(void);

/* ---- Attributes, by name, process-wide (shaders made later read them by name). */
/* A tuple of `components` (1..4) floats, initially zero. */
int smCreateAttribute(const char* name, unsigned semantic, int components);
/* A matrix, initially the identity. */
int smCreateMatrixAttribute(const char* name, unsigned shape);
/* `count` tuple attributes named name[0] .. name[count-1] (C++: SmAttributeArray). */
int smCreateAttributeArray(const char* name, unsigned semantic, int components, int count);
/* `count` floats: the tuple's components, or a matrix's 16 (12 for an affine one) row-major. */
int smSetAttributefv(const char* name, int count, const float* values);
int smGetAttributefv(const char* name, int count, float* values);
int smPushAttribute(const char* name);
int smPopAttribute(const char* name);
/* Destroys an attribute, or every item of an attribute array given its name. */
int smDestroyAttribute(const char* name);

/* ---- Textures, by name, process-wide. `sampler` NULL: repeat, linear, trilinear, float texels. */
int smCreateTexture(const char* name, unsigned kind, int channels, const SmTextureSampler* sampler);
/* Texels, `channels` per texel, x fastest: width (1D; height = depth = 1), width x height (2D),
 * width x height x depth (3D), six faces of width x width in +X -X +Y -Y +Z -Z order (cube;
 * height = width, depth = 6). Builds the MIP chain when the sampler uses one. */
int smTexImagef(const char* name, int width, int height, int depth, const float* texels);
int smTexImageub(const char* name, int width, int height, int depth, const uint8_t* texels); /* v / 255 */
int smTexImageh(const char* name, int width, int height, int depth, const uint16_t* texels); /* binary16 */
int smDestroyTexture(const char* name);

#ifdef __cplusplus
}
#endif

#endif /* SMASH_SM_SHADER_H */
