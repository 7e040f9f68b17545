# alternate: two settings of smash on the peer scene's frames, alternated in one process (README.md).
add_executable(alternate alternate.cpp)
target_link_libraries(alternate PRIVATE smash_peer_smash smash_peer smash::smash)
