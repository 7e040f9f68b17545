# Commands installed with smash.
add_executable(smash-cache smash_cache.cpp)
target_link_libraries(smash-cache PRIVATE smash::jit)
install(TARGETS smash-cache RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(smash-cache PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
