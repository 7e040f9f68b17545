add_library(smash_ir SHARED
  version.cpp env.cpp error.cpp atomic_file.cpp plugin.cpp sha256.cpp serialize.cpp program.cpp printer.cpp verify.cpp interpreter.cpp texture_reference.cpp
  link.cpp
  passes/fold_constants.cpp passes/simplify.cpp passes/eliminate_common_subexpressions.cpp
  passes/eliminate_dead_code.cpp passes/optimize.cpp passes/noise_to_texture.cpp passes/specialize_uniforms.cpp
  passes/analytic_derivatives.cpp passes/band_limit_octaves.cpp passes/specialize_constants.cpp passes/drop_outputs.cpp)
add_library(smash::ir ALIAS smash_ir)
target_include_directories(smash_ir PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
                                           $<BUILD_INTERFACE:${SMASH_GENERATED_INCLUDE_DIR}>
                                           $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(smash_ir PROPERTIES EXPORT_NAME ir VERSION ${PROJECT_VERSION} SOVERSION ${SMASH_SOVERSION})
# SHA-256 for the kernel cache's keys and the shader files' checksums: libmd (libmd-dev), whose
# 50 KB load at start-up is what OpenSSL's libcrypto would cost 4 ms of (ir/sha256.cpp).
find_library(SMASH_LIBMD md REQUIRED)
find_path(SMASH_LIBMD_INCLUDE sha2.h REQUIRED)
target_include_directories(smash_ir PRIVATE ${SMASH_LIBMD_INCLUDE})
target_link_libraries(smash_ir PRIVATE ${SMASH_LIBMD} ${CMAKE_DL_LIBS})
