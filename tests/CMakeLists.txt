find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per folder under test; every *_test.cpp in the folder belongs to it.
function(smash_test_binary folder)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target smash_${folder}_tests)
  add_executable(${target} ${sources})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
  target_link_libraries(${target} PRIVATE smash::smash GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE SMASH_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
  # The suite's kernels persist in the build tree, not in the user's cache.
  # Labelled by folder, so that a build of some binaries (setup.sh sanitize) runs just theirs.
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 LABELS ${folder}
                                  ENVIRONMENT SMASH_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache)
endfunction()

smash_test_binary(ir)
smash_test_binary(frontend)
# The BRDF factorisation is compiled into the frontend tests, so they build without the examples.
target_sources(smash_frontend_tests PRIVATE ${PROJECT_SOURCE_DIR}/examples/brdf_factor.cpp)
smash_test_binary(jit)
# A cold process of its own for the kernel cache tests (several fill one directory at once).
add_executable(smash_cache_child jit/cache_child.cpp)
target_link_libraries(smash_cache_child PRIVATE smash::jit)
target_compile_definitions(smash_jit_tests PRIVATE SMASH_CACHE_CHILD="$<TARGET_FILE:smash_cache_child>"
                                                   SMASH_CACHE_TOOL="$<TARGET_FILE:smash-cache>")
add_dependencies(smash_jit_tests smash_cache_child smash-cache)
smash_test_binary(pipeline)
# The rasterizer's baseline copy (x86-64 without AVX), which AVX2 and AVX-512 machines never pick.
add_test(NAME Pipeline.BaselineRasterizer COMMAND smash_pipeline_tests)
set_tests_properties(Pipeline.BaselineRasterizer PROPERTIES ENVIRONMENT "SMASH_RASTER_ISA=base;SMASH_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache" TIMEOUT 300
                     LABELS pipeline-base)

# DSL mistakes that must not compile, each with its readable message.
file(GLOB compile_error_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/frontend/compile_errors/*.cpp)
set(includes "-I${PROJECT_SOURCE_DIR}/ir/include -I${PROJECT_SOURCE_DIR}/frontend/include -I${PROJECT_SOURCE_DIR}/jit/include")
foreach(source ${compile_error_sources})
  get_filename_component(name ${source} NAME_WE)
  add_test(NAME CompileError.${name}
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${source} -DCOMPILER=${CMAKE_CXX_COMPILER} "-DINCLUDES=${includes}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_error.cmake)
endforeach()

# Install into the build tree, then build and run a consumer with find_package(smash CONFIG).
set(prefix ${CMAKE_BINARY_DIR}/install-test)
add_test(NAME Install.FindPackage
         COMMAND ${CMAKE_COMMAND} -E env sh -c
                 "${CMAKE_COMMAND} --install ${CMAKE_BINARY_DIR} --prefix ${prefix} >/dev/null && \
                  ${CMAKE_COMMAND} -S ${CMAKE_CURRENT_SOURCE_DIR}/install -B ${CMAKE_BINARY_DIR}/consumer -DCMAKE_PREFIX_PATH=${prefix} >/dev/null && \
                  ${CMAKE_COMMAND} --build ${CMAKE_BINARY_DIR}/consumer >/dev/null && ${CMAKE_BINARY_DIR}/consumer/consumer")
set_tests_properties(Install.FindPackage PROPERTIES LABELS install)

# The example scenes against their double-precision references (needs the examples).
if(TARGET smash_scenes)
  smash_test_binary(scenes)
  if(TARGET smash_scenes_tests)
    target_link_libraries(smash_scenes_tests PRIVATE smash_scenes)
    target_sources(smash_scenes_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/scenes/reference.cpp
                                              ${CMAKE_CURRENT_SOURCE_DIR}/scenes/paper_shaders.cpp)
  endif()
endif()
# glTF and OBJ assets (assets/): loading and bad input, and asset frames against the
# double-precision reference (needs the examples' scene library).
if(TARGET smash_scenes)
  smash_test_binary(assets)
  if(TARGET smash_assets_tests)
    target_link_libraries(smash_assets_tests PRIVATE smash_assets smash_scenes)
    target_sources(smash_assets_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/scenes/reference.cpp
                                              ${CMAKE_CURRENT_SOURCE_DIR}/scenes/paper_shaders.cpp
                                              ${CMAKE_CURRENT_SOURCE_DIR}/assets/pbr_reference.cpp)
    target_include_directories(smash_assets_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
  endif()
endif()
