find_package(OpenEXR CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)

# The packet pipeline. It reaches the JIT only through ShaderKernel (kernel/; no LLVM here).
add_library(smash_pipeline STATIC
  packet.cpp unit.cpp framebuffer.cpp stats.cpp thread_pool.cpp checked.cpp
  context.cpp link.cpp draw.cpp vertex_stage.cpp setup.cpp raster.cpp compositor.cpp sm_api.cpp sm_shader.cpp sm_shader_values.cpp
  sm_objects.cpp exr.cpp image.cpp)
add_library(smash::pipeline ALIAS smash_pipeline)
target_include_directories(smash_pipeline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(smash_pipeline PUBLIC smash_kernel PRIVATE OpenEXR::OpenEXR Threads::Threads PNG::PNG)
set_target_properties(smash_pipeline PROPERTIES EXPORT_NAME pipeline)
# No FMA contraction: the raster maths rounds the same in every instruction-set copy (raster.cpp).
target_compile_options(smash_pipeline PRIVATE -ffp-contract=off)
# GCC's note that vectors pass differently with and without AVX-512 concerns no call that is made:
# the rasterizer's helpers taking them are always inlined.
set_source_files_properties(raster.cpp PROPERTIES COMPILE_OPTIONS -Wno-psabi)
