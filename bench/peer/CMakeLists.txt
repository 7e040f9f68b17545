# The peer comparison (docs/peer-scene.md). The scene and the double-precision reference are
# always built (smash's side of the comparison uses them); the llvmpipe renderer and
# peer_llvmpipe only where OSMesa is installed, the Vulkan one and peer_vulkan only where Vulkan
# and glslang are.
find_package(glm REQUIRED)
find_package(Threads REQUIRED)

find_package(CLI11 REQUIRED)  # the programs' command lines (peer_cli.hpp)

add_library(smash_peer STATIC peer_scene.cpp reference.cpp image.cpp)
# tools/ for cli.hpp, which peer_cli.hpp builds on.
target_include_directories(smash_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/tools)
target_link_libraries(smash_peer PUBLIC glm::glm Threads::Threads CLI11::CLI11)

find_path(OSMESA_INCLUDE_DIR GL/osmesa.h)
find_library(OSMESA_LIBRARY OSMesa)
if(OSMESA_INCLUDE_DIR AND OSMESA_LIBRARY)
  # Consumers see SMASH_PEER_HAS_LLVMPIPE and may include llvmpipe.hpp.
  add_library(smash_peer_llvmpipe STATIC llvmpipe.cpp)
  target_include_directories(smash_peer_llvmpipe PRIVATE ${OSMESA_INCLUDE_DIR})
  target_compile_definitions(smash_peer_llvmpipe PUBLIC SMASH_PEER_HAS_LLVMPIPE=1)
  target_link_libraries(smash_peer_llvmpipe PUBLIC smash_peer PRIVATE ${OSMESA_LIBRARY})

  add_executable(peer_llvmpipe main.cpp)
  target_link_libraries(peer_llvmpipe PRIVATE smash_peer_llvmpipe)
else()
  message(STATUS "bench/peer: OSMesa not found (GL/osmesa.h, libOSMesa; Debian: libosmesa6-dev), "
                 "peer_llvmpipe and the llvmpipe side of the peer comparison are skipped")
endif()

# The Vulkan peers (SwiftShader, lavapipe: whichever ICD peer_vulkan points the loader at), where the
# Vulkan headers and loader and glslangValidator are found (Debian: libvulkan-dev, glslang-tools).
# The scene's GLSL for Vulkan (vulkan/*) is compiled to SPIR-V here, into spirv/ beside peer_vulkan,
# which reads it at run time.
find_package(Vulkan QUIET COMPONENTS glslangValidator)
if(Vulkan_FOUND AND Vulkan_glslangValidator_FOUND)
  set(spirv_files)
  foreach(shader peer.vert phong.frag marble.frag)
    set(spv ${CMAKE_CURRENT_BINARY_DIR}/spirv/${shader}.spv)
    add_custom_command(
      OUTPUT ${spv}
      COMMAND ${CMAKE_COMMAND} -E make_directory ${CMAKE_CURRENT_BINARY_DIR}/spirv
      COMMAND ${Vulkan_GLSLANG_VALIDATOR_EXECUTABLE} --quiet -V --target-env vulkan1.0 -o ${spv}
              ${CMAKE_CURRENT_SOURCE_DIR}/vulkan/${shader}
      DEPENDS vulkan/${shader} vulkan/scene.glsl
      COMMENT "bench/peer: glslangValidator vulkan/${shader}"
      VERBATIM)
    list(APPEND spirv_files ${spv})
  endforeach()
  add_custom_target(peer_vulkan_spirv DEPENDS ${spirv_files})

  add_library(smash_peer_vulkan STATIC vulkan.cpp)
  target_link_libraries(smash_peer_vulkan PUBLIC smash_peer PRIVATE Vulkan::Vulkan)
  # Vulkan's create-info structs are started as `{.sType = ...}` (the rest zero) and filled member by
  # member.
  target_compile_options(smash_peer_vulkan PRIVATE -Wno-missing-field-initializers)
  add_executable(peer_vulkan vulkan_main.cpp)
  target_link_libraries(peer_vulkan PRIVATE smash_peer_vulkan)
  add_dependencies(peer_vulkan peer_vulkan_spirv)
else()
  message(STATUS "bench/peer: Vulkan headers and loader or glslangValidator not found (Debian: libvulkan-dev, "
                 "glslang-tools), peer_vulkan (SwiftShader, lavapipe) is skipped")
endif()

# smash's side: the scene's shaders in the DSL, drawn through smash::pipeline. `peer` links smash
# (its own LLVM) and never OSMesa: it runs peer_llvmpipe, when built, as a separate process.
if(TARGET smash::smash)
  add_library(smash_peer_smash STATIC smash_peer.cpp)
  target_link_libraries(smash_peer_smash PUBLIC smash_peer smash::smash)

  add_executable(peer peer.cpp)
  target_link_libraries(peer PRIVATE smash_peer_smash smash_peer smash::smash)

  # time_vs_error: frame time against error vs the double reference per scene, renderer and tier
  # (a CSV; plot_time_vs_error.py draws its charts); runs peer_llvmpipe, when built, as a child
  # process like peer.
  add_executable(time_vs_error time_vs_error.cpp)
  target_link_libraries(time_vs_error PRIVATE smash_peer_smash smash_peer smash::smash)
endif()
