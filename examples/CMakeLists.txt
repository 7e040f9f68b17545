# Examples use only the public API (<smash/smash.hpp>) and link smash::smash.
add_executable(smash-demo smash_demo.cpp)
target_link_libraries(smash-demo PRIVATE smash::smash)

add_executable(smash-embed-example embed.cpp)
target_link_libraries(smash-embed-example PRIVATE smash::smash)
if(SMASH_BUILD_TESTS)
  add_test(NAME Examples.Embed COMMAND smash-embed-example)
  add_test(NAME Examples.Demo COMMAND smash-demo)
endif()

# The low-level C shader API from a program compiled as C (C99, pedantic: the headers are C).
add_executable(smash-c-shader c_shader.c)
set_target_properties(smash-c-shader PROPERTIES C_STANDARD 99 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(smash-c-shader PRIVATE -pedantic-errors)
target_link_libraries(smash-c-shader PRIVATE smash::smash m)
if(SMASH_BUILD_TESTS)
  add_test(NAME Examples.CShader
           COMMAND sh -c "rm -f '${CMAKE_CURRENT_BINARY_DIR}/c_shader.exr' && \
                    $<TARGET_FILE:smash-c-shader> '${CMAKE_CURRENT_BINARY_DIR}/c_shader.exr' && \
                    test -s '${CMAKE_CURRENT_BINARY_DIR}/c_shader.exr'")
endif()

# The peer scene through the packet pipeline, to OpenEXR.
find_package(CLI11 REQUIRED)  # Debian's libcli11-dev: the tools' command lines
add_executable(smash-render-sphere render_sphere.cpp)
target_link_libraries(smash-render-sphere PRIVATE smash::smash CLI11::CLI11)
target_include_directories(smash-render-sphere PRIVATE ${PROJECT_SOURCE_DIR}/tools)  # cli.hpp
if(SMASH_BUILD_TESTS)
  add_test(NAME Examples.RenderSphere
           COMMAND ${CMAKE_COMMAND} -E env sh -c
                   "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/render-sphere-test' && mkdir -p '${CMAKE_CURRENT_BINARY_DIR}/render-sphere-test' && \
                    $<TARGET_FILE:smash-render-sphere> '${CMAKE_CURRENT_BINARY_DIR}/render-sphere-test/sphere.exr' 320 180 2 && \
                    test -s '${CMAKE_CURRENT_BINARY_DIR}/render-sphere-test/sphere.exr'")
endif()

# The homomorphic factorisation behind the brdf scene (plain C++, no smash dependency).
add_library(smash_brdf_factor STATIC brdf_factor.cpp)
target_include_directories(smash_brdf_factor PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(smash_brdf_factor PUBLIC cxx_std_20)

# The example scenes (one file each under scenes/) and smash-render, which renders them to
# OpenEXR frames + optional PNG previews. The scene tests link the same library.
file(GLOB scene_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/scenes/*.cpp)
add_library(smash_scenes STATIC ${scene_sources})
target_include_directories(smash_scenes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(smash_scenes PUBLIC smash::smash smash_brdf_factor)
target_link_libraries(smash_scenes PUBLIC smash_assets)  # scenes/asset.cpp: glTF and OBJ files
add_executable(smash-render smash_render.cpp)
target_link_libraries(smash-render PRIVATE smash_scenes CLI11::CLI11)
target_include_directories(smash-render PRIVATE ${PROJECT_SOURCE_DIR}/tools)  # cli.hpp
# What a user runs: installed to bin/, finding the shared libraries in lib/.
install(TARGETS smash-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
set_target_properties(smash-render PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
# A host that schedules with oneTBB: smash's tiles as tasks of its arena (ContextOptions::executor),
# frames bit-identical to smash's own threads. Built where Debian's libtbb-dev is installed.
find_package(TBB QUIET)
if(TBB_FOUND)
  add_executable(smash-tbb-render tbb_render.cpp)
  target_link_libraries(smash-tbb-render PRIVATE smash_scenes TBB::tbb CLI11::CLI11)
  target_include_directories(smash-tbb-render PRIVATE ${PROJECT_SOURCE_DIR}/tools)  # cli.hpp
  if(SMASH_BUILD_TESTS)
    add_test(NAME Examples.TbbRender COMMAND smash-tbb-render marble 320 180 3)
  endif()
else()
  message(STATUS "oneTBB not found (libtbb-dev): smash-tbb-render is not built")
endif()
if(SMASH_BUILD_TESTS)
  add_test(NAME Examples.SmashRender
           COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/smash-render-test' && \
                    $<TARGET_FILE:smash-render> phong --width 160 --height 90 --frames 2 --preview --out '${CMAKE_CURRENT_BINARY_DIR}/smash-render-test' && \
                    test -s '${CMAKE_CURRENT_BINARY_DIR}/smash-render-test/phong_0001.png'")
  foreach(scene wood brdf showcase glass)
    add_test(NAME Examples.SmashRender.${scene}
             COMMAND sh -c "rm -rf '${CMAKE_CURRENT_BINARY_DIR}/smash-render-${scene}' && \
                      $<TARGET_FILE:smash-render> ${scene} --width 160 --height 120 --preview --out '${CMAKE_CURRENT_BINARY_DIR}/smash-render-${scene}' && \
                      test -s '${CMAKE_CURRENT_BINARY_DIR}/smash-render-${scene}/${scene}_0000.png'")
  endforeach()
  # A disk a few hundred bytes short of the frame (a file size limit 1 to 512 bytes under the
  # frame's size, SIGXFSZ ignored so that writes fail with EFBIG): exit 1 with the cause and
  # nothing in the folder. The old writer left the last bytes in a buffer whose failed flush
  # OpenEXR's destructor swallowed: exit 0 and a truncated frame.
  add_test(NAME Examples.SmashRenderFullDisk
           COMMAND sh -c "d='${CMAKE_CURRENT_BINARY_DIR}/smash-render-full' && r='$<TARGET_FILE:smash-render>' && \
                    rm -rf \"$d\" && mkdir -p \"$d\" && \
                    \"$r\" phong --width 320 --height 240 --out \"$d/probe.exr\" >/dev/null && \
                    size=$(wc -c < \"$d/probe.exr\") && rm \"$d/probe.exr\" && \
                    trap '' XFSZ && ulimit -f $(( (size - 1) / 512 )) && \
                    out=$(\"$r\" phong --width 320 --height 240 --out \"$d/x.exr\" 2>&1); \
                    rc=$? && echo \"$out\" && test $rc -eq 1 && echo \"$out\" | grep -q 'cannot write EXR' && \
                    test -z \"$(ls -A \"$d\")\"")
  add_test(NAME Examples.SmashRenderBadTier COMMAND smash-render phong --tier bogus)
  set_tests_properties(Examples.SmashRenderBadTier PROPERTIES WILL_FAIL TRUE)
  add_test(NAME Examples.SmashRenderBadEye COMMAND smash-render phong --eye 1,2)
  set_tests_properties(Examples.SmashRenderBadEye PROPERTIES WILL_FAIL TRUE)
  # Cameras that cannot see: a bad command line (exit 2) that says what is wrong with the camera,
  # or, where the frame is merely empty, a warning and a count (exit 0).
  function(smash_render_expect name rc pattern)
    string(JOIN " " args ${ARGN})
    add_test(NAME Examples.SmashRender${name}
             COMMAND sh -c "out=$($<TARGET_FILE:smash-render> phong --width 64 --height 48 \
                              --out '${CMAKE_CURRENT_BINARY_DIR}/smash-render-${name}' ${args} 2>&1); rc=$?; \
                            echo \"$out\"; test $rc -eq ${rc} && echo \"$out\" | grep -q -- '${pattern}'")
  endfunction()
  smash_render_expect(FovRoundsToZero 2 "rounds to 0 degrees in single precision" --fov 1e-50)
  smash_render_expect(FovRoundsTo180 2 "rounds to 180 degrees in single precision" --fov 179.999999999)
  smash_render_expect(EyeOnUpAxis 2 "eye 0,5,0 is directly above the target 0,0,0" --eye 0,5,0)
  smash_render_expect(EyeBelowOnUpAxis 2 "looks straight along its up axis" --eye 0,-2,0 --target 0,1e-9,0)
  smash_render_expect(SeesNothing 0 "warning: 2 of 2 frame(s) empty" --eye 0,0,3 --target 0,0,10 --frames 2)
  smash_render_expect(SeesNothingSaysWhy 0 "frame 1 is empty: the camera (eye 0,0,3, target 0,0,10" --eye 0,0,3
                      --target 0,0,10 --frames 2)
  smash_render_expect(SummaryCountsLoopLimits 0 "0 lanes stopped at a loop limit" --stats)
  # Checked mode (the paper's test mode) over every scene's draws: the showcase's five shaders
  # leave each other's vertex arrays set, which GL allows.
  add_test(NAME Examples.SmashRenderCheckedShowcase
           COMMAND ${CMAKE_COMMAND} -E env SMASH_CHECKED=1 $<TARGET_FILE:smash-render> showcase --width 96 --height 64
                   -q -o ${CMAKE_CURRENT_BINARY_DIR}/smash-render-checked.exr)
  add_test(NAME Examples.RenderSphereHelp COMMAND sh -c "cd '${CMAKE_CURRENT_BINARY_DIR}' && rm -f ./--help && \
           $<TARGET_FILE:smash-render-sphere> --help | grep -q Usage: && test ! -e ./--help && \
           ! $<TARGET_FILE:smash-render-sphere> x.exr abc 10 2>/dev/null")
  smash_render_expect(NearAfterFar 2 "near plane (5) is not before its far plane (1)" --near 5 --far 1)
  smash_render_expect(NearClipsEverything 0 "check --eye, --target, --fov, --near and --far" --near 3.8)
  smash_render_expect(BadTonemap 2 "is not a curve (none, reinhard or aces)" --tonemap filmic)
  smash_render_expect(BadExposure 2 "--exposure: 0 is not a positive" --exposure 0)
  # --quiet: the last line alone (what smash-farm reads), on a two-frame sequence.
  add_test(NAME Examples.SmashRenderQuiet
           COMMAND sh -c "out=$($<TARGET_FILE:smash-render> phong --width 64 --height 48 --frames 2 -q \
                            -o '${CMAKE_CURRENT_BINARY_DIR}/smash-render-quiet/' 2>&1) && echo \"$out\" && \
                          test \"$(echo \"$out\" | wc -l)\" -eq 1 && echo \"$out\" | grep -q '^smash-render: frames 0-1 of 0-1: 2 rendered'")
endif()
