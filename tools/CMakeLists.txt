# Commands installed with smash; their command lines are read by CLI11 (Debian's libcli11-dev).
find_package(CLI11 REQUIRED)
add_executable(smash-cache smash_cache.cpp)
target_link_libraries(smash-cache PRIVATE smash::jit CLI11::CLI11)
install(TARGETS smash-cache RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(smash-cache PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# smash-farm: sequences as Slurm job arrays (or local processes), with retries and a final check
# of every frame. It reads frames back with the pipeline's EXR reader. It runs smash-render, which
# comes with the examples: without them (SMASH_BUILD_EXAMPLES=OFF, the sanitizer builds) neither
# is built or installed.
if(SMASH_BUILD_EXAMPLES)
  add_executable(smash-farm smash_farm.cpp farm/state.cpp farm/executors.cpp farm/task.cpp farm/report.cpp)
  target_include_directories(smash-farm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(smash-farm PRIVATE smash::smash CLI11::CLI11)
  install(TARGETS smash-farm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  set_target_properties(smash-farm PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
endif()
