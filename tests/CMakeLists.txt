find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per folder under test; every *_test.cpp in the folder belongs to it. It links
# the libraries after the folder (smash::smash if none are named).
function(smash_test_binary folder)
  set(libraries ${ARGN})
  if(NOT libraries)
    set(libraries smash::smash)
  endif()
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  set(target smash_${folder}_tests)
  add_executable(${target} ${sources})
  target_include_directories(${target} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/examples)
  target_link_libraries(${target} PRIVATE ${libraries} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE SMASH_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
  # The suite's kernels persist in the build tree, not in the user's cache.
  # Labelled by folder, so that a build of some binaries (setup.sh sanitize) runs just theirs.
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60
                       PROPERTIES TIMEOUT 300 LABELS ${folder}
                                  ENVIRONMENT SMASH_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache)
endfunction()

smash_test_binary(ir smash::ir)
target_compile_definitions(smash_ir_tests PRIVATE SMASH_PROJECT_VERSION="${PROJECT_VERSION}")
# The passes' own headers (ir/passes/*.hpp), each tested on its own.
target_include_directories(smash_ir_tests PRIVATE ${PROJECT_SOURCE_DIR}/ir)
# Capture alone: the frontend tests link the frontend and the IR, no JIT (and so no LLVM).
smash_test_binary(frontend smash::frontend)
# The BRDF factorisation is compiled into the frontend tests, so they build without the examples.
target_sources(smash_frontend_tests PRIVATE ${PROJECT_SOURCE_DIR}/examples/brdf_factor.cpp)
# Captured shaders compiled (kernel/) and run against the interpreter.
smash_test_binary(kernel)
smash_test_binary(jit)
# A cold process of its own for the kernel cache tests (several fill one directory at once).
add_executable(smash_cache_child jit/cache_child.cpp)
target_link_libraries(smash_cache_child PRIVATE smash::jit)
target_compile_definitions(smash_jit_tests PRIVATE SMASH_CACHE_CHILD="$<TARGET_FILE:smash_cache_child>"
                                                   SMASH_CACHE_TOOL="$<TARGET_FILE:smash-cache>")
add_dependencies(smash_jit_tests smash_cache_child smash-cache)
# The loader test links kernel objects with jit/loader.hpp directly, and a C object compiled
# position-independent (the relocation kinds LLVM's kernels do not use).
target_include_directories(smash_jit_tests PRIVATE ${PROJECT_SOURCE_DIR}/jit)
add_library(smash_loader_object OBJECT jit/loader_object.c)
# No sanitizer or profiling calls: the loader gives objects only what kernels may call.
target_compile_options(smash_loader_object PRIVATE -fPIC -mcmodel=small -O2 -fno-builtin -fno-asynchronous-unwind-tables
                                                   -fno-sanitize=all -fno-stack-protector)
set_target_properties(smash_loader_object PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_compile_definitions(smash_jit_tests PRIVATE SMASH_LOADER_OBJECT="$<TARGET_OBJECTS:smash_loader_object>")
add_dependencies(smash_jit_tests smash_loader_object)
smash_test_binary(pipeline)
# The OpenEXR plugin's tests (pipeline/exr_plugin_test.cpp): a fresh process per case, with the
# plugin's internal header for its test hook; a plugin of "another build" (the real source with
# another stamp) and libsmash_ir (a library without the entry) to refuse.
find_package(OpenEXR CONFIG REQUIRED)
add_executable(smash_exr_plugin_child pipeline/exr_plugin_child.cpp)
target_include_directories(smash_exr_plugin_child PRIVATE ${PROJECT_SOURCE_DIR}/pipeline)
target_link_libraries(smash_exr_plugin_child PRIVATE smash::smash)
add_library(smash_exr_other_build MODULE ${PROJECT_SOURCE_DIR}/pipeline/exr_openexr.cpp)
target_include_directories(smash_exr_other_build PRIVATE ${PROJECT_SOURCE_DIR}/pipeline/include)
target_link_libraries(smash_exr_other_build PRIVATE smash_ir OpenEXR::OpenEXR)
target_compile_definitions(smash_exr_other_build PRIVATE SMASH_EXR_PLUGIN_STAMP="another smash build for the tests")
target_compile_definitions(smash_pipeline_tests PRIVATE SMASH_EXR_PLUGIN_CHILD="$<TARGET_FILE:smash_exr_plugin_child>"
                                                        SMASH_EXR_OTHER_BUILD="$<TARGET_FILE:smash_exr_other_build>"
                                                        SMASH_IR_LIBRARY="$<TARGET_FILE:smash_ir>")
add_dependencies(smash_pipeline_tests smash_exr_plugin_child smash_exr_other_build)
# The rasterizer's baseline copy (x86-64 without AVX), which AVX2 and AVX-512 machines never pick.
add_test(NAME Pipeline.BaselineRasterizer COMMAND smash_pipeline_tests)
set_tests_properties(Pipeline.BaselineRasterizer PROPERTIES ENVIRONMENT "SMASH_RASTER_ISA=base;SMASH_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache" TIMEOUT 300
                     LABELS pipeline-base)

# DSL mistakes that must not compile, each with its readable message.
file(GLOB compile_error_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/frontend/compile_errors/*.cpp)
set(includes "-I${PROJECT_SOURCE_DIR}/ir/include -I${PROJECT_SOURCE_DIR}/frontend/include -I${SMASH_GENERATED_INCLUDE_DIR}")
foreach(source ${compile_error_sources})
  get_filename_component(name ${source} NAME_WE)
  add_test(NAME CompileError.${name}
           COMMAND ${CMAKE_COMMAND} -DSOURCE=${source} -DCOMPILER=${CMAKE_CXX_COMPILER} "-DINCLUDES=${includes}"
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/compile_error.cmake)
endforeach()

# Install into the build tree (Install.Prefix), then use it as a user would: a consumer built with
# find_package(smash CONFIG) and one built with pkg-config's flags, and the installed tools'
# --version, run from bin/, and the shared libraries' SONAMEs (tests/install/check.sh).
set(prefix ${CMAKE_BINARY_DIR}/install-test)
set(check sh ${CMAKE_CURRENT_SOURCE_DIR}/install/check.sh)
add_test(NAME Install.Prefix COMMAND ${check} install ${prefix} ${CMAKE_BINARY_DIR})
add_test(NAME Install.FindPackage
         COMMAND ${check} cmake ${prefix} ${PROJECT_VERSION} ${CMAKE_CURRENT_SOURCE_DIR}/install ${CMAKE_BINARY_DIR}/consumer)
add_test(NAME Install.PkgConfig
         COMMAND ${check} pkgconfig ${prefix} ${PROJECT_VERSION} ${CMAKE_CURRENT_SOURCE_DIR}/install
                 ${CMAKE_BINARY_DIR}/consumer-pkg-config ${CMAKE_CXX_COMPILER} ${CMAKE_INSTALL_LIBDIR})
set(installed_tools smash-cache)
if(TARGET smash-render)
  list(APPEND installed_tools smash-render)
endif()
if(TARGET smash-farm)
  list(APPEND installed_tools smash-farm)
endif()
add_test(NAME Install.Tools
         COMMAND ${check} tools ${prefix} ${PROJECT_VERSION} ${SMASH_SOVERSION} ${CMAKE_INSTALL_LIBDIR} ${installed_tools})
set_tests_properties(Install.Prefix PROPERTIES LABELS install FIXTURES_SETUP smash_installed
                     ENVIRONMENT CMAKE=${CMAKE_COMMAND})
set_tests_properties(Install.FindPackage Install.PkgConfig Install.Tools PROPERTIES LABELS install
                     FIXTURES_REQUIRED smash_installed ENVIRONMENT CMAKE=${CMAKE_COMMAND})

# Formatting: every C and C++ file as .clang-format says (tools/check-format.sh, clang-format 14;
# skipped, saying why, without it), and the check itself on files of its own.
add_test(NAME Format.Tree COMMAND bash ${PROJECT_SOURCE_DIR}/tools/check-format.sh)
add_test(NAME Format.CheckNamesAndFixesAFile
         COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/format/check_test.sh ${PROJECT_SOURCE_DIR}/tools/check-format.sh
                 ${CMAKE_BINARY_DIR}/format-test)
set_tests_properties(Format.Tree Format.CheckNamesAndFixesAFile PROPERTIES LABELS format SKIP_RETURN_CODE 77 TIMEOUT 300)

# Every tool's --version prints "TOOL MAJOR.MINOR.PATCH" (the version of project()), nothing else.
string(REPLACE "." "\\." version_pattern "${PROJECT_VERSION}")
foreach(tool smash-cache smash-farm smash-render smash-render-sphere)
  if(TARGET ${tool})
    add_test(NAME Version.${tool} COMMAND ${tool} --version)
    set_tests_properties(Version.${tool} PROPERTIES PASS_REGULAR_EXPRESSION "^${tool} ${version_pattern}\n$")
  endif()
endforeach()

# The example scenes against their double-precision references (needs the examples).
if(TARGET smash_scenes)
  smash_test_binary(scenes)
  if(TARGET smash_scenes_tests)
    target_link_libraries(smash_scenes_tests PRIVATE smash_scenes)
    target_sources(smash_scenes_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/scenes/reference.cpp
                                              ${CMAKE_CURRENT_SOURCE_DIR}/scenes/paper_shaders.cpp)
  endif()
endif()

# Frames of a farm of mixed nodes: every example scene from smash-render at 16 lanes with the
# AVX-512 rasterizer, 8 with the AVX2 one and 4 with the baseline one, byte for byte
# (tests/scenes/width_nodes.sh; widths the CPU lacks are left out).
if(TARGET smash-render)
  add_test(NAME Scenes.FramesOfMixedNodes
           COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/scenes/width_nodes.sh $<TARGET_FILE:smash-render>
                   ${CMAKE_BINARY_DIR}/width-nodes)
  # One capture date (capDate) for every run, so that the files may match byte for byte.
  set_tests_properties(Scenes.FramesOfMixedNodes PROPERTIES LABELS scenes SKIP_RETURN_CODE 77 TIMEOUT 600
                       ENVIRONMENT "SMASH_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache;SOURCE_DATE_EPOCH=1798761600")
endif()

# glTF and OBJ assets (assets/): loading and bad input, and asset frames against the
# double-precision reference (needs the examples' scene library).
if(TARGET smash_scenes)
  smash_test_binary(assets)
  if(TARGET smash_assets_tests)
    target_link_libraries(smash_assets_tests PRIVATE smash_assets smash_scenes)
    # GCC 12 misreads std::vector::insert of short initializer lists, inlined into the test-file
    # writers (tests/assets/files.hpp), as accesses out of bounds (-Warray-bounds, -Wstringop-overread,
    # -Wstringop-overflow, known GCC 12 false positives); the files they write are read back by the tests.
    target_compile_options(smash_assets_tests PRIVATE -Wno-array-bounds -Wno-stringop-overflow -Wno-stringop-overread)
    target_sources(smash_assets_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/scenes/reference.cpp
                                              ${CMAKE_CURRENT_SOURCE_DIR}/scenes/paper_shaders.cpp
                                              ${CMAKE_CURRENT_SOURCE_DIR}/assets/pbr_reference.cpp)
    target_include_directories(smash_assets_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/scenes)
    # render_cli_test.cpp runs smash-render (and the scale asset's generator, when the benchmarks are built).
    target_compile_definitions(smash_assets_tests PRIVATE SMASH_RENDER="$<TARGET_FILE:smash-render>"
                                                          SMASH_ASSET_TEST_DIR="${CMAKE_CURRENT_BINARY_DIR}/asset-test-files")
    add_dependencies(smash_assets_tests smash-render)
    if(TARGET asset_generate)
      target_compile_definitions(smash_assets_tests PRIVATE SMASH_ASSET_GENERATE="$<TARGET_FILE:asset_generate>")
      add_dependencies(smash_assets_tests asset_generate)
    endif()
  endif()
endif()

# Render farms (tests/farm/): the EXR header's extra attributes; smash-render's --frame-range,
# --task, --resume and --cache and smash-farm --local, without Slurm; and smash-farm on a one-node
# Slurm cluster that Farm.SlurmClusterStart starts on localhost (munged, slurmctld, slurmd, all
# under a temporary directory; skipped, saying why, only where Slurm cannot run: not root, or
# slurm-wlm and munge not installed) and Farm.SlurmClusterStop stops.
if(TARGET smash-render AND TARGET smash-farm)
  smash_test_binary(farm)
  add_executable(smash_exr_check farm/exr_check.cpp)
  target_link_libraries(smash_exr_check PRIVATE smash::smash)
  set(farm_dir ${CMAKE_BINARY_DIR}/farm-tests)
  set(farm_env SMASH_RENDER=$<TARGET_FILE:smash-render> SMASH_FARM=$<TARGET_FILE:smash-farm>
               EXR_CHECK=$<TARGET_FILE:smash_exr_check> SMASH_CACHE_DIR=${CMAKE_BINARY_DIR}/test-kernel-cache
               # frames compared byte for byte across runs carry one capture date
               SOURCE_DATE_EPOCH=1798761600)
  foreach(case FrameRange TaskStrided TaskFromSlurmEnvironment TasksMakeTheSequence Resume ResumeAfterKill9 Cache
               BadCommandLines LocalFarm FarmBadCommandLines)
    add_test(NAME Farm.${case} COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/farm/render_cases.sh ${case} ${farm_dir})
    set_tests_properties(Farm.${case} PROPERTIES LABELS farm TIMEOUT 120 ENVIRONMENT "${farm_env}")
  endforeach()
  set(cluster_state ${farm_dir}/slurm-cluster.state)
  add_test(NAME Farm.SlurmClusterStart COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/farm/cluster.sh start ${cluster_state})
  add_test(NAME Farm.SlurmClusterStop COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/farm/cluster.sh stop ${cluster_state})
  set_tests_properties(Farm.SlurmClusterStart PROPERTIES FIXTURES_SETUP slurm_cluster SKIP_RETURN_CODE 77 LABELS farm
                       TIMEOUT 60 RESOURCE_LOCK slurm_cluster)
  set_tests_properties(Farm.SlurmClusterStop PROPERTIES FIXTURES_CLEANUP slurm_cluster LABELS farm TIMEOUT 60
                       RESOURCE_LOCK slurm_cluster)
  foreach(case MatchesOneProcess KilledTaskResubmitted BadSceneReportedOnce)
    add_test(NAME Farm.Slurm.${case}
             COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/farm/slurm_cases.sh ${case} ${farm_dir} ${cluster_state})
    set_tests_properties(Farm.Slurm.${case} PROPERTIES FIXTURES_REQUIRED slurm_cluster RESOURCE_LOCK slurm_cluster
                         SKIP_RETURN_CODE 77 LABELS farm TIMEOUT 180 ENVIRONMENT "${farm_env}")
  endforeach()
endif()
