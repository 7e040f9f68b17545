# LLVM's version file only accepts a full major.minor request, so find it by path and check the major.
find_package(LLVM REQUIRED CONFIG HINTS /usr/lib/llvm-19/lib/cmake/llvm NO_DEFAULT_PATH)
if(NOT LLVM_VERSION_MAJOR EQUAL 19)
  message(FATAL_ERROR "smash needs LLVM 19 (apt-get install llvm-19-dev), found ${LLVM_PACKAGE_VERSION}")
endif()
find_library(SLEEF_LIBRARY sleef REQUIRED)

# A shared library so that LLVM stays a private dependency: users of smash never link LLVM.
add_library(smash_jit SHARED engine.cpp lower.cpp math.cpp texture.cpp kernel.cpp disk_cache.cpp)
add_library(smash::jit ALIAS smash_jit)
target_include_directories(smash_jit PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                            $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(smash_jit SYSTEM PRIVATE ${LLVM_INCLUDE_DIRS})
target_compile_definitions(smash_jit PRIVATE ${LLVM_DEFINITIONS})
target_link_libraries(smash_jit PUBLIC smash_ir PRIVATE LLVM ${SLEEF_LIBRARY} ${CMAKE_DL_LIBS})
# The version in the kernel cache's identity, beside the library's build id.
target_compile_definitions(smash_jit PRIVATE SMASH_VERSION="${PROJECT_VERSION}")
set_target_properties(smash_jit PROPERTIES EXPORT_NAME jit)
