# limits: the machine's limit for the PEER_SCENE frames beside smash's frame (README.md). The loops'
# two copies are compiled for their instruction sets (the program picks one at run time by CPU);
# -ffp-contract=fast lets them fuse multiplies and adds as a hand-written loop would.
add_executable(limits limits.cpp inputs.cpp kernels_avx512.cpp kernels_avx2.cpp)
target_link_libraries(limits PRIVATE smash_peer_smash smash_peer smash::smash)
target_compile_options(limits PRIVATE -O3)
set_source_files_properties(kernels_avx512.cpp PROPERTIES COMPILE_OPTIONS
                            "-march=x86-64-v4;-mavx512vbmi;-ffp-contract=fast;-Wno-maybe-uninitialized")
# (GCC 12's AVX-512 intrinsics start from _mm512_undefined_ps() and warn of it.)
set_source_files_properties(kernels_avx2.cpp PROPERTIES COMPILE_OPTIONS "-march=x86-64-v3;-ffp-contract=fast")
