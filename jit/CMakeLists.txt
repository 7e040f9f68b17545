# LLVM's version file only accepts a full major.minor request, so find it by path and check the major.
find_package(LLVM REQUIRED CONFIG HINTS /usr/lib/llvm-19/lib/cmake/llvm NO_DEFAULT_PATH)
if(NOT LLVM_VERSION_MAJOR EQUAL 19)
  message(FATAL_ERROR "smash needs LLVM 19 (apt-get install llvm-19-dev), found ${LLVM_PACKAGE_VERSION}")
endif()
find_library(SLEEF_LIBRARY sleef REQUIRED)

# smash_jit: kernels, the process and disk caches, and smash's own linker for kernel objects. It does
# not link LLVM: a process whose kernels all come from the disk cache never loads it.
# The interpreter's copies (interpret_eval.hpp): the AVX-512 and AVX2 ones where GCC builds for x86-64
# (GCC target regions, as the rasterizer's copies), all with the IEEE operations exactly as written.
set(smash_interpret_copies interpret_base.cpp)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_SYSTEM_PROCESSOR MATCHES "^(x86_64|AMD64)$")
  list(APPEND smash_interpret_copies interpret_v4.cpp interpret_v3.cpp)
endif()
set_source_files_properties(${smash_interpret_copies} PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-math-errno;-Wno-psabi")
add_library(smash_jit SHARED kernel.cpp packets.cpp disk_cache.cpp loader.cpp debugger.cpp host.cpp backend.cpp build_id.cpp
                             interpret.cpp ${smash_interpret_copies})
add_library(smash::jit ALIAS smash_jit)
target_include_directories(smash_jit PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(smash_jit PUBLIC smash_ir PRIVATE ${SLEEF_LIBRARY} ${CMAKE_DL_LIBS})
# The version and LLVM version in the kernel cache's identity, beside the libraries' build ids; the
# backend's file name, looked for beside libsmash_jit.
target_compile_definitions(smash_jit PRIVATE SMASH_VERSION="${PROJECT_VERSION}" SMASH_LLVM_VERSION="${LLVM_PACKAGE_VERSION}"
                                             SMASH_JIT_BACKEND_FILE="$<TARGET_FILE_NAME:smash_jit_llvm>")
set_target_properties(smash_jit PROPERTIES EXPORT_NAME jit VERSION ${PROJECT_VERSION} SOVERSION ${SMASH_SOVERSION})

# smash_jit_llvm: the LLVM backend (lowering, optimisation, code generation), a plugin smash_jit loads
# with dlopen on the first kernel it has to compile. LLVM stays private to it.
add_library(smash_jit_llvm MODULE engine.cpp lower.cpp lower_control.cpp lower_value.cpp lower_octave.cpp math.cpp
                                  geometry.cpp packing.cpp fast_math.cpp texture.cpp quad_derivatives.cpp sampling.cpp
                                  noise.cpp)
target_include_directories(smash_jit_llvm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(smash_jit_llvm SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
target_compile_definitions(smash_jit_llvm PRIVATE ${LLVM_DEFINITIONS})
# LLVM's static component libraries, linked into the plugin with their symbols hidden and unused
# sections dropped: loading the shared libLLVM (about 100 MB of it relocated, and every component's
# static options registered) took 40-60 ms of a process's first compile; this plugin loads in a
# fraction of that. SMASH_LLVM_SHARED=ON links libLLVM.so instead (a faster link while developing).
option(SMASH_LLVM_SHARED "link the JIT backend plugin to the shared libLLVM instead of its static components" OFF)
if(SMASH_LLVM_SHARED)
  target_link_libraries(smash_jit_llvm PRIVATE smash_ir LLVM)
else()
  llvm_map_components_to_libnames(SMASH_LLVM_LIBS core passes x86codegen x86desc x86info)
  target_link_libraries(smash_jit_llvm PRIVATE smash_ir ${SMASH_LLVM_LIBS})
  target_link_options(smash_jit_llvm PRIVATE LINKER:--exclude-libs,ALL LINKER:--gc-sections LINKER:-Bsymbolic
                                           LINKER:-z,pack-relative-relocs)
endif()
# Beside libsmash_jit, where it is looked for; built whenever smash_jit is.
set_target_properties(smash_jit_llvm PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_dependencies(smash_jit smash_jit_llvm)
install(TARGETS smash_jit_llvm LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
