# scaling: smash and llvmpipe on the phong sphere at growing triangle counts and framebuffer sizes
# (README.md). llvmpipe's side, scaling_llvmpipe, only where OSMesa is built (bench/peer).
add_executable(scaling scaling.cpp)
target_link_libraries(scaling PRIVATE smash_peer_smash smash_peer smash::smash)
if(TARGET smash_peer_llvmpipe)
  add_executable(scaling_llvmpipe scaling_llvmpipe.cpp)
  target_link_libraries(scaling_llvmpipe PRIVATE smash_peer_llvmpipe)
  add_dependencies(scaling scaling_llvmpipe)
endif()
