# startup: process start to first pixel, smash against llvmpipe, each run a child process. Each
# renderer's child links only its own renderer (each brings its own LLVM), so that its library
# load is what a program of its own would pay.
if(NOT TARGET smash_peer_smash OR NOT TARGET smash_peer_llvmpipe)
  message(STATUS "bench/startup: needs bench/peer's smash and llvmpipe sides (OSMesa); skipped")
  return()
endif()

add_executable(startup_child_smash child_smash.cpp preinit.cpp)
target_link_libraries(startup_child_smash PRIVATE smash_peer_smash)

add_executable(startup_child_llvmpipe child_llvmpipe.cpp preinit.cpp)
target_link_libraries(startup_child_llvmpipe PRIVATE smash_peer_llvmpipe)

add_executable(startup_null child_null.cpp preinit.cpp)

# The parent links smash only to name the host (jit::host_width); it is never timed.
add_executable(startup startup.cpp summary.cpp)
target_link_libraries(startup PRIVATE smash_peer smash::smash)
add_dependencies(startup startup_child_smash startup_child_llvmpipe startup_null)

# An empty program linked with libLLVM.so alone: what loading LLVM costs any process.
find_package(LLVM CONFIG HINTS /usr/lib/llvm-19/lib/cmake/llvm NO_DEFAULT_PATH)
if(LLVM_FOUND)
  add_executable(startup_null_llvm child_null.cpp preinit.cpp)
  target_link_libraries(startup_null_llvm PRIVATE -Wl,--no-as-needed LLVM)
  add_dependencies(startup startup_null_llvm)
endif()
