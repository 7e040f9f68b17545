cmake_minimum_required(VERSION 3.25)
project(smash VERSION 0.1.0 LANGUAGES C CXX)

# smash: C++ shaders captured into SSA IR and JIT-compiled by LLVM ORC into SIMD kernels.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SMASH_BUILD_TESTS "Build the GoogleTest suites" ON)
option(SMASH_BUILD_BENCH "Build the benchmarks" ON)
option(SMASH_BUILD_EXAMPLES "Build the examples" ON)
set(SMASH_SANITIZE "" CACHE STRING "Sanitizers to build with: address, undefined, thread (comma separated)")

if(SMASH_SANITIZE)
  # -fno-sanitize-recover: every report ends the process, so that a test run fails on it.
  add_compile_options(-fsanitize=${SMASH_SANITIZE} -fno-sanitize-recover=all -fno-omit-frame-pointer)
  add_link_options(-fsanitize=${SMASH_SANITIZE})
endif()
add_compile_options(-Wall -Wextra -Wno-unused-parameter -Wno-restrict)  # -Wrestrict: GCC 12 false positives in std::string
# Warnings as errors: on in CI's release build (setup.sh test); off by default, so that a newer
# compiler's new warnings do not stop a user's build.
option(SMASH_WERROR "treat compiler warnings as errors" OFF)
if(SMASH_WERROR)
  add_compile_options(-Werror)
endif()

include(GNUInstallDirs)
# The one version (project(VERSION) above): <smash/version.hpp>'s macros, smash::version(), the
# shared libraries' file names, smash.pc and the package config version. Shared libraries are
# named libX.so.MAJOR.MINOR.PATCH with the SONAME libX.so.SOVERSION: while MAJOR is 0 any minor
# release may change the ABI, so SOVERSION is 0.MINOR; from 1.0 on it is MAJOR.
if(PROJECT_VERSION_MAJOR EQUAL 0)
  set(SMASH_SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
else()
  set(SMASH_SOVERSION ${PROJECT_VERSION_MAJOR})
endif()
set(SMASH_GENERATED_INCLUDE_DIR ${PROJECT_BINARY_DIR}/generated/include)
configure_file(cmake/version.hpp.in ${SMASH_GENERATED_INCLUDE_DIR}/smash/version.hpp @ONLY)
# Installed shared libraries find each other beside themselves.
set(CMAKE_INSTALL_RPATH "$ORIGIN")
if(SMASH_BUILD_TESTS)
  enable_testing()
endif()

add_subdirectory(ir)
add_subdirectory(frontend)
add_subdirectory(jit)
add_subdirectory(kernel)  # ShaderKernel and SmShader::compile: the layer above frontend and jit
add_subdirectory(pipeline)
add_subdirectory(assets)  # glTF and OBJ files for smash-render (not part of smash::smash)

# In a sanitizer build the libraries call into the sanitizers' runtimes, which a program loads
# (first, as ASan requires) only when it is linked with the same -fsanitize: their consumers,
# the installed package's too, get the option with them.
if(SMASH_SANITIZE)
  foreach(library smash_ir smash_frontend smash_jit smash_kernel smash_pipeline)
    target_link_options(${library} INTERFACE -fsanitize=${SMASH_SANITIZE})
  endforeach()
endif()

# The bundle a user links: smash::smash, with the umbrella header <smash/smash.hpp> (include/).
add_library(smash INTERFACE)
add_library(smash::smash ALIAS smash)
target_include_directories(smash INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(smash INTERFACE smash_pipeline smash_kernel smash_frontend smash_jit smash_ir)
set_target_properties(smash PROPERTIES EXPORT_NAME smash)

add_subdirectory(tools)
if(SMASH_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
# Before the tests: the asset tests render the generated 1M-triangle glTF.
if(SMASH_BUILD_BENCH AND TARGET smash_scenes)
  add_subdirectory(bench/assets)  # the 1M-triangle glTF generator and the asset load benchmark
endif()
if(SMASH_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(SMASH_BUILD_BENCH)
  add_subdirectory(bench)
endif()

# Install: libraries, public headers and a CMake package config (find_package(smash CONFIG)).
install(TARGETS smash smash_ir smash_frontend smash_jit smash_kernel smash_pipeline EXPORT smashTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ ir/include/ frontend/include/ jit/include/ kernel/include/ pipeline/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(FILES ${SMASH_GENERATED_INCLUDE_DIR}/smash/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/smash)
install(EXPORT smashTargets NAMESPACE smash:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/smash)
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/smashConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/smashConfig.cmake
                              INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/smash)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/smashConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/smashConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/smashConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/smash)

# pkg-config: `pkg-config --cflags --libs smash` (C++20 for the C++ headers; <smash/sm.h> is C).
# smash_frontend, smash_kernel and smash_pipeline are static, so their dependencies are listed for every link
# (not OpenEXR: the pipeline loads the OpenEXR plugin, libsmash_exr.so, which links it).
# The prefix is found from the file's own place (${pcfiledir}), so that an install with
# `cmake --install --prefix` elsewhere, or a moved tree, still gives the right paths.
if(SMASH_SANITIZE)
  set(SMASH_PC_SANITIZE " -fsanitize=${SMASH_SANITIZE}")
endif()
if(IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(SMASH_PC_PREFIX "${CMAKE_INSTALL_PREFIX}")
  set(SMASH_PC_LIBDIR "${CMAKE_INSTALL_LIBDIR}")
else()
  file(RELATIVE_PATH up /prefix/${CMAKE_INSTALL_LIBDIR}/pkgconfig /prefix)
  string(REGEX REPLACE "/$" "" up "${up}")
  set(SMASH_PC_PREFIX "\${pcfiledir}/${up}")
  set(SMASH_PC_LIBDIR "\${prefix}/${CMAKE_INSTALL_LIBDIR}")
endif()
if(IS_ABSOLUTE "${CMAKE_INSTALL_INCLUDEDIR}")
  set(SMASH_PC_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}")
else()
  set(SMASH_PC_INCLUDEDIR "\${prefix}/${CMAKE_INSTALL_INCLUDEDIR}")
endif()
configure_file(cmake/smash.pc.in ${CMAKE_CURRENT_BINARY_DIR}/smash.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/smash.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
