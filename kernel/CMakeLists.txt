# smash_kernel: the layer above the frontend and the JIT. ShaderKernel, SmShader::compile,
# compile_all and shader files (which carry native kernels); every kernel smash makes is compiled
# by its compile_kernels. The frontend below it links the IR alone.
add_library(smash_kernel STATIC shader_kernel.cpp shader_file.cpp)
add_library(smash::kernel ALIAS smash_kernel)
target_include_directories(smash_kernel PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                               $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(smash_kernel PUBLIC smash_frontend smash_jit)
set_target_properties(smash_kernel PROPERTIES EXPORT_NAME kernel)
