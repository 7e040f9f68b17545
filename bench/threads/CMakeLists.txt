# threads: where a second thread's time goes on the peer scene's frames (README.md).
add_executable(threads threads.cpp)
target_link_libraries(threads PRIVATE smash_peer_smash smash_peer smash::smash)
