find_package(OpenEXR CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)

# The packet pipeline. It reaches the JIT only through ShaderKernel (kernel/; no LLVM here).
add_library(smash_pipeline STATIC
  packet.cpp unit.cpp framebuffer.cpp stats.cpp thread_pool.cpp checked.cpp
  context.cpp link.cpp draw.cpp vertex_stage.cpp setup.cpp raster.cpp compositor.cpp sm_api.cpp sm_shader.cpp sm_shader_values.cpp
  sm_objects.cpp exr.cpp image.cpp)
# The rasterizer (raster/), one translation unit per instruction-set copy, so that the copies
# compile in parallel: the AVX-512 and AVX2 ones where GCC builds for x86-64 (the condition of
# raster/copies.hpp), the baseline everywhere.
set(smash_raster_copies raster/isa_base.cpp)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  list(APPEND smash_raster_copies raster/isa_v4.cpp raster/isa_v3.cpp)
endif()
target_sources(smash_pipeline PRIVATE ${smash_raster_copies})
add_library(smash::pipeline ALIAS smash_pipeline)
target_include_directories(smash_pipeline PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                                 $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
# The rasterizer's chapters (raster/) include the pipeline's internal headers by name.
target_include_directories(smash_pipeline PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smash_pipeline PUBLIC smash_kernel PRIVATE OpenEXR::OpenEXR Threads::Threads PNG::PNG)
set_target_properties(smash_pipeline PROPERTIES EXPORT_NAME pipeline)
# No FMA contraction: the raster maths rounds the same in every instruction-set copy (raster/isa.hpp).
target_compile_options(smash_pipeline PRIVATE -ffp-contract=off)
# GCC's note that vectors pass differently with and without AVX-512 concerns no call that is made:
# the rasterizer's helpers taking them are always inlined.
set_source_files_properties(${smash_raster_copies} PROPERTIES COMPILE_OPTIONS -Wno-psabi)
