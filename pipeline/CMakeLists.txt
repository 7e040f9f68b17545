find_package(OpenEXR CONFIG REQUIRED)
find_package(Threads REQUIRED)
find_package(PNG REQUIRED)

# The OpenEXR plugin's stamp, which write_exr / read_exr (exr.cpp) and the plugin (exr_openexr.cpp)
# compare before the first call through: the version, the compiler, a hash of the headers whose
# types cross between them and one of the build's configuration (its type, flags and sanitizers).
# A plugin of another version, an older interface or a build configured otherwise (a sanitized
# one beside a plain one) is refused with an Error, never called; builds configured alike make
# the same stamp (reproducible builds), and their plugins are interchangeable.
string(TOUPPER "${CMAKE_BUILD_TYPE}" build_type)
string(SHA256 build_configuration
       "${CMAKE_BUILD_TYPE}|${CMAKE_CXX_FLAGS}|${CMAKE_CXX_FLAGS_${build_type}}|${SMASH_SANITIZE}|${CMAKE_SYSTEM_PROCESSOR}")
string(SUBSTRING ${build_configuration} 0 16 build_configuration)
set(exr_interface ${CMAKE_CURRENT_SOURCE_DIR}/exr_plugin.hpp ${CMAKE_CURRENT_SOURCE_DIR}/include/smash/pipeline/exr.hpp)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${exr_interface})
set(exr_interface_text "")
foreach(header ${exr_interface})
  file(READ ${header} text)
  string(APPEND exr_interface_text "${text}")
endforeach()
string(SHA256 exr_interface_hash "${exr_interface_text}")
string(SUBSTRING ${exr_interface_hash} 0 16 exr_interface_hash)
set(SMASH_EXR_PLUGIN_STAMP
    "smash ${PROJECT_VERSION} ${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} interface ${exr_interface_hash} build ${build_configuration}")

# The packet pipeline. It reaches the JIT only through ShaderKernel (kernel/; no LLVM here).
add_library(smash_pipeline STATIC
  packet.cpp unit.cpp framebuffer.cpp stats.cpp thread_pool.cpp checked.cpp
  context.cpp link.cpp draw.cpp vertex_stage.cpp raster.cpp compositor.cpp sm_api.cpp sm_shader.cpp sm_shader_values.cpp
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
target_link_libraries(smash_pipeline PUBLIC smash_kernel PRIVATE Threads::Threads PNG::PNG)
set_target_properties(smash_pipeline PROPERTIES EXPORT_NAME pipeline)
# No FMA contraction: the raster maths rounds the same in every instruction-set copy (raster/isa.hpp).
target_compile_options(smash_pipeline PRIVATE -ffp-contract=off)
# GCC's note that vectors pass differently with and without AVX-512 concerns no call that is made:
# the rasterizer's helpers taking them are always inlined.
set_source_files_properties(${smash_raster_copies} PROPERTIES COMPILE_OPTIONS -Wno-psabi)

# smash_exr: the OpenEXR plugin, a module that write_exr / read_exr (exr.cpp) load with dlopen on
# their first call, so that a program that never reads or writes an EXR never maps OpenEXR (whose
# four libraries cost a process about 3 ms of its start). OpenEXR stays private to it: a program
# linking smash_pipeline does not link OpenEXR. It is looked for beside libsmash_ir, where it is
# built and installed.
add_library(smash_exr MODULE exr_openexr.cpp)
target_include_directories(smash_exr PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(smash_exr PRIVATE smash_ir OpenEXR::OpenEXR)
# No FMA contraction, as in smash_pipeline: the window depth to eye distance rounds the same everywhere.
target_compile_options(smash_exr PRIVATE -ffp-contract=off)
get_target_property(smash_ir_dir smash_ir BINARY_DIR)
set_target_properties(smash_exr PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${smash_ir_dir})
set_source_files_properties(exr.cpp exr_openexr.cpp PROPERTIES COMPILE_DEFINITIONS
                            "SMASH_EXR_PLUGIN_STAMP=\"${SMASH_EXR_PLUGIN_STAMP}\";SMASH_EXR_PLUGIN_FILE=\"$<TARGET_FILE_NAME:smash_exr>\"")
# Built whenever smash_pipeline is: every program that links it finds the plugin in the build tree.
add_dependencies(smash_pipeline smash_exr)
install(TARGETS smash_exr LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
