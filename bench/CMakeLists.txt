find_package(benchmark REQUIRED)

# Each benchmark answers one question; all print figures and never fail on time.
function(smash_benchmark name)
  add_executable(${name} ${name}.cpp ${ARGN})
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  target_link_libraries(${name} PRIVATE smash::smash benchmark::benchmark)
endfunction()

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kernel_throughput.cpp)
  smash_benchmark(kernel_throughput phong_baselines.cpp)
  # The hand-written SoA baseline is compiled for the host (-O3 -march=native): its best case.
  target_compile_options(kernel_throughput PRIVATE -O3 -march=native)
  # sqrt without errno, so that the baselines' loops can vectorise (the kernels set no errno either).
  set_source_files_properties(phong_baselines.cpp PROPERTIES COMPILE_OPTIONS -fno-math-errno)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/pipeline_throughput.cpp)
  smash_benchmark(pipeline_throughput)
  target_link_libraries(pipeline_throughput PRIVATE smash::pipeline)
endif()
smash_benchmark(control_flow)
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/math_accuracy.cpp)
  smash_benchmark(math_accuracy)
endif()
smash_benchmark(texture_throughput)
smash_benchmark(roofline)
# The peak-FLOP loop must use the host's widest FMA, as the kernels do.
target_compile_options(roofline PRIVATE -O3 -march=native)
# The peer scene (docs/peer-scene.md): smash against Mesa's llvmpipe (the llvmpipe side only where
# OSMesa is installed).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/peer/CMakeLists.txt)
  add_subdirectory(peer)
endif()
# Band-limited turbulence on the peer scene's marble: frame time on and off, RMSE against a
# supersampled double reference (needs peer's targets).
if(TARGET smash_peer_smash)
  add_executable(band_limit band_limit.cpp)
  target_link_libraries(band_limit PRIVATE smash_peer_smash smash_peer smash::smash)
endif()
# The machine's limit for the peer scene's frames beside smash's, and how frame cost grows with
# triangles and pixels (both need peer's targets; the loops of limits are x86-64 only).
if(TARGET smash_peer_smash AND CMAKE_SYSTEM_PROCESSOR MATCHES "x86_64|AMD64")
  add_subdirectory(limits)
endif()
if(TARGET smash_peer_smash)
  add_subdirectory(scaling)
  # One thread against two, and where the second thread's time goes (Linux CPU affinity).
  add_subdirectory(threads)
  # Two settings of smash alternated in one process (front faces first, MSAA).
  add_subdirectory(alternate)
endif()
# Process start to first pixel, smash against llvmpipe (needs peer's targets).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/startup/CMakeLists.txt)
  add_subdirectory(startup)
endif()
# The differential fuzzer's long run; shares tests/jit/fuzz.hpp with the suite.
smash_benchmark(fuzz)
