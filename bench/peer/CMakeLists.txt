# The peer comparison (docs/peer-scene.md). The scene and the double-precision reference are
# always built (smash's side of the comparison uses them); the llvmpipe renderer and
# peer_llvmpipe only where OSMesa is installed.
find_package(glm REQUIRED)
find_package(Threads REQUIRED)

add_library(smash_peer STATIC peer_scene.cpp reference.cpp image.cpp)
target_include_directories(smash_peer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smash_peer PUBLIC glm::glm Threads::Threads)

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
