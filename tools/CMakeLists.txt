# Commands installed with smash.
add_executable(smash-cache smash_cache.cpp)
target_link_libraries(smash-cache PRIVATE smash::jit)
install(TARGETS smash-cache RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(smash-cache PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

# smash-farm: sequences as Slurm job arrays (or local processes), with retries and a final check
# of every frame. It reads frames back with the pipeline's EXR reader.
add_executable(smash-farm smash_farm.cpp farm/state.cpp farm/executors.cpp farm/task.cpp farm/report.cpp)
target_include_directories(smash-farm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smash-farm PRIVATE smash::smash)
install(TARGETS smash-farm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(smash-farm PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
