/* A relocatable object for tests/jit/loader_test.cpp, compiled by the C compiler with -fPIC and the
 * small code model: the relocation kinds LLVM's large-code-model kernels do not use. Its table is
 * reached PC-relative (R_X86_64_PC32), memcpy is called through the PLT (R_X86_64_PLT32: the
 * loader's call stub) and memset's address is read from the GOT (R_X86_64_REX_GOTPCRELX). */
#include <stddef.h>
#include <string.h>

static const float table[8] = {1.5f, -2.25f, 3.0f, 1e-30f, 65504.0f, -0.0f, 7.75f, 0.125f};

float loader_test_copy(float* dst, size_t n, int i) {
    memcpy(dst, table, (n < 8 ? n : 8) * sizeof(float));
    return table[i & 7];
}

void* loader_test_memset_address(void) { return (void*)&memset; }
