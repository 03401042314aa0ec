# bsn-render: a small Whitted ray tracer (Embree 3, PNG through stb) that shades with bsnormal
# through its public API, and the seed paper's comparisons (docs/render.md).
# Embree, Threads and stb's headers (STB_INCLUDE_DIR; libstb-dev has no CMake package, the
# implementation is compiled in image.cpp) are found by the top-level CMakeLists.txt.

# The built-in scenes are the files in scenes/, compiled in: one definition, readable as examples.
file(READ scenes/default.scene DEFAULT_SCENE)
file(READ scenes/stage.scene STAGE_SCENE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS scenes/default.scene scenes/stage.scene)
# The scenes' mesh files (models/) are read at run time: from the install tree, else from here.
set(SOURCE_DATA_DIR ${CMAKE_CURRENT_SOURCE_DIR})
set(INSTALLED_DATA_DIR ${CMAKE_INSTALL_DATADIR}/bsnormal/render)
configure_file(builtin_scenes.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp @ONLY)

# Everything but main(), so that the tests can reach it.
add_library(bsn_render_core STATIC
    method.cpp
    scene.cpp
    seams.cpp
    scene_mesh.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp
    geometry.cpp
    camera.cpp
    shading.cpp
    progress.cpp
    tracer.cpp
    terminator_band.cpp
    font.cpp
    image.cpp
    peak_memory.cpp
    cli.cpp)
# One translation unit: the files share the heavy headers (GLM, Embree, the standard library), and
# the README promises the whole build and the render in under a minute on 2 cores.
set_target_properties(bsn_render_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
target_include_directories(bsn_render_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(bsn_render_core SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(bsn_render_core PUBLIC bsnormal_suite bsnormal_loop bsnormal::bsnormal embree Threads::Threads)
target_compile_features(bsn_render_core PUBLIC cxx_std_20)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bsn_render_core PRIVATE ${BSNORMAL_WARNINGS})
endif()

add_executable(bsn-render main.cpp)
target_link_libraries(bsn-render PRIVATE bsn_render_core)
# The shadow terminator, measured against references (docs/render.md); not installed.
add_executable(bsn-terminator terminator.cpp)
target_link_libraries(bsn-terminator PRIVATE bsn_render_core)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bsn-terminator PRIVATE ${BSNORMAL_WARNINGS})
endif()
# Installed beside a shared libbsnormal, it finds it in the prefix's library folder.
set_target_properties(bsn-render PROPERTIES INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")
if(BSNORMAL_INSTALL)
    install(TARGETS bsn-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(DIRECTORY scenes models DESTINATION ${INSTALLED_DATA_DIR})
endif()

if(BSNORMAL_WITH_TESTS)
    include(Catch)
    add_executable(bsn_render_tests
        tests/main.cpp
        tests/method_test.cpp
        tests/scene_test.cpp
        tests/shading_test.cpp
        tests/image_test.cpp
        tests/geometry_test.cpp
        tests/tracer_test.cpp
        tests/cli_test.cpp
        tests/seams_test.cpp
        tests/scene_mesh_test.cpp
        tests/terminator_band_test.cpp)
    target_include_directories(bsn_render_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
    target_link_libraries(bsn_render_tests PRIVATE bsn_render_core Catch2::Catch2)
    catch_discover_tests(bsn_render_tests TEST_PREFIX "render." EXTRA_ARGS -w NoTests)

    # Decodes the smoke tests' pictures for render_smoke.cmake: size, colours, content, differences.
    add_executable(bsn_render_png_stats tests/png_stats.cpp)
    target_include_directories(bsn_render_png_stats SYSTEM PRIVATE ${STB_INCLUDE_DIR})
    target_compile_features(bsn_render_png_stats PRIVATE cxx_std_20)
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
        target_compile_options(bsn_render_png_stats PRIVATE ${BSNORMAL_WARNINGS})
    endif()

    # One run of bsn-render, checked by tests/render_smoke.cmake (its header lists the checks):
    #   bsn_render_test(NAME "ARG;ARG;..." [PROGRAM path] [DIFFERENT_FROM ARG ARG ...] [CHECKS -DEXPECT_...=value ...]
    #                   [FAILS_WITH regex])
    # DIFFERENT_FROM: the arguments of a second run whose picture must differ from the first's.
    # FAILS_WITH: the checks must fail with this message (a test of the checks themselves).
    function(bsn_render_test name args)
        cmake_parse_arguments(TEST "" "PROGRAM;FAILS_WITH" "DIFFERENT_FROM;CHECKS" ${ARGN})
        if(TEST_DIFFERENT_FROM)
            string(REPLACE ";" "\\;" different_from "${TEST_DIFFERENT_FROM}")  # one argument: a;b;c
            list(APPEND TEST_CHECKS "-DDIFFERENT_FROM=${different_from}")
        endif()
        if(NOT TEST_PROGRAM)
            set(TEST_PROGRAM $<TARGET_FILE:bsn-render>)
        endif()
        add_test(NAME render.bsn-render.${name}
            COMMAND ${CMAKE_COMMAND} -DPROGRAM=${TEST_PROGRAM} -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke-${name}.png
                    -DSTATS=$<TARGET_FILE:bsn_render_png_stats> "-DARGS=${args}" ${TEST_CHECKS}
                    -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/render_smoke.cmake)
        if(TEST_FAILS_WITH)
            set_tests_properties(render.bsn-render.${name} PROPERTIES PASS_REGULAR_EXPRESSION "${TEST_FAILS_WITH}")
        endif()
    endfunction()

    # The program itself: a tiny picture of the default scene with each method.
    foreach(method flat phong bspline pn subdiv:1)
        string(REPLACE ":" "" name ${method})
        bsn_render_test(${name} "--method;${method};--size;64x48")
    endforeach()
    # Smooth shading is not flat shading (the floor is flat in both), and B-spline normals are not
    # Phong's: measured 0.105 of the pixels differing, by 0.367 on average, hence the lower
    # thresholds 0.03 and 0.1.
    bsn_render_test(bspline_shades_unlike_flat "--method;bspline;--size;64x48" DIFFERENT_FROM --method flat --size 64x48)
    bsn_render_test(phong_shades_unlike_flat "--method;phong;--size;64x48" DIFFERENT_FROM --method flat --size 64x48)
    bsn_render_test(bspline_shades_unlike_phong "--method;bspline;--size;64x48" DIFFERENT_FROM --method phong --size 64x48
                    CHECKS -DMIN_DIFFERING=0.03 -DMIN_MEAN_DIFF=0.1)
    bsn_render_test(compare "--compare;flat,bspline;--terminator;both;--columns;2;--size;64x48;--model;icosphere"
                    CHECKS -DEXPECT_PICTURES=4 -DEXPECT_WIDTH=130 -DEXPECT_HEIGHT=98)
    # The diagnostic shadings and the close-up: pictures with content, unlike the paper's lighting
    # of the same view. A zebra picture at one sample a pixel has exactly three colours (a light
    # band, a dark band, the background; measured 3), hence MIN_COLOURS 3. Zebra B-spline against
    # Phong on the Monkey's close-up: measured 0.27 of the pixels differing, by 55 on average.
    bsn_render_test(zebra_close_up "--shading;zebra;--model;ball;--view;close;--size;64x48"
                    DIFFERENT_FROM --model ball --view close --size 64x48 CHECKS -DMIN_COLOURS=3)
    bsn_render_test(zebra_bspline_unlike_phong
                    "--shading;zebra;--method;bspline;--mesh;${CMAKE_CURRENT_SOURCE_DIR}/models/suzanne.obj;--up;y;--view;close;--size;64x48"
                    DIFFERENT_FROM --shading zebra --method phong --mesh ${CMAKE_CURRENT_SOURCE_DIR}/models/suzanne.obj --up y
                    --view close --size 64x48 CHECKS -DMIN_COLOURS=3)
    bsn_render_test(normals "--shading;normals;--size;64x48" DIFFERENT_FROM --size 64x48)
    bsn_render_test(turn "--mesh;${CMAKE_CURRENT_SOURCE_DIR}/models/suzanne.obj;--up;y;--turn;30;--size;64x48"
                    DIFFERENT_FROM --mesh ${CMAKE_CURRENT_SOURCE_DIR}/models/suzanne.obj --up y --size 64x48)
    # The bend of the mirror directions, on the grazing scene: on against off differs in 0.011 of
    # the pixels by 1.03 on average (measured), hence the thresholds 0.005 and 0.3; --bend-reflections
    # both renders each method twice.
    bsn_render_test(bend_reflections "--scene;${CMAKE_CURRENT_SOURCE_DIR}/scenes/grazing.scene;--method;bspline;--size;64x48"
                    DIFFERENT_FROM --scene ${CMAKE_CURRENT_SOURCE_DIR}/scenes/grazing.scene --method bspline --no-bend-reflections
                    --size 64x48 CHECKS -DMIN_DIFFERING=0.005 -DMIN_MEAN_DIFF=0.3)
    bsn_render_test(bend_reflections_both
                    "--scene;${CMAKE_CURRENT_SOURCE_DIR}/scenes/grazing.scene;--compare;phong,bspline;--bend-reflections;both;--columns;2;--size;64x48"
                    CHECKS -DEXPECT_PICTURES=4 -DEXPECT_WIDTH=130 -DEXPECT_HEIGHT=98)
    bsn_render_test(bad_shading "--shading;gouraud" CHECKS "-DEXPECT_ERROR=--shading: expected paper, zebra or normals")
    bsn_render_test(example_scene "--scene;${CMAKE_CURRENT_SOURCE_DIR}/scenes/example.scene;--size;64x48")
    # Mesh files: real ones from the repository's test meshes (y-up, per-corner normals, open),
    # with each of their options.
    bsn_render_test(mesh_file "--mesh;${PROJECT_SOURCE_DIR}/data/meshes/dolphins.obj;--up;y;--compare;bspline,subdiv:1;--size;64x48"
                    CHECKS -DEXPECT_PICTURES=2 -DEXPECT_WIDTH=130 -DEXPECT_HEIGHT=48)
    bsn_render_test(mesh_file_normals "--mesh;${CMAKE_CURRENT_SOURCE_DIR}/models/suzanne.obj;--normals;file;--crease;60;--method;pn;--size;64x48")
    # The installed program renders the default scene with the Monkey from the install tree's data.
    if(BSNORMAL_INSTALL)
        set(installed_prefix ${PROJECT_BINARY_DIR}/tests/package-prefix)
        bsn_render_test(installed "--method;bspline;--size;32x24" PROGRAM ${installed_prefix}/${CMAKE_INSTALL_BINDIR}/bsn-render
                        CHECKS -DEXPECT_FILE=${installed_prefix}/${INSTALLED_DATA_DIR}/models/suzanne.obj)
        set_tests_properties(render.bsn-render.installed PROPERTIES FIXTURES_REQUIRED bsnormal_installed)
    endif()
    # The picture checks bite: they fail an all-black picture, and a picture compared with itself.
    bsn_render_test(content_check_rejects_a_black_picture "--scene;${CMAKE_CURRENT_SOURCE_DIR}/tests/black.scene;--size;64x48"
                    FAILS_WITH "has[ \n]+no[ \n]+content:[ \n]+0\\.0000[ \n]+of[ \n]+its[ \n]+pixels")  # CMake wraps messages
    bsn_render_test(difference_check_rejects_the_same_picture "--method;flat;--size;64x48" DIFFERENT_FROM --method flat --size 64x48
                    FAILS_WITH "differs[ \n]+too[ \n]+little[ \n]+from[ \n]+the[ \n]+picture")
    # Errors: a clear message on stderr and a non-zero exit, no picture.
    bsn_render_test(bad_scene_file "--scene;${CMAKE_CURRENT_SOURCE_DIR}/tests/bad.scene"
                    CHECKS "-DEXPECT_ERROR=bad.scene:3: light: unknown key 'colour'")
    bsn_render_test(bad_mesh_file "--mesh;${CMAKE_CURRENT_SOURCE_DIR}/tests/bad.obj"
                    CHECKS "-DEXPECT_ERROR=bad.obj:4: vertex index 9 in face is out of range")
    bsn_render_test(missing_mesh_file "--mesh;no-such-mesh.obj" CHECKS "-DEXPECT_ERROR=no-such-mesh.obj")
    bsn_render_test(bad_flag "--method;gouraud" CHECKS "-DEXPECT_ERROR=unknown method 'gouraud'")
    # bsn-terminator runs and prints a line per model, method and offset (2 x 6 x 2).
    add_test(NAME render.bsn-terminator.runs
             COMMAND bsn-terminator --size 48x36 --out-dir ${CMAKE_CURRENT_BINARY_DIR}/terminator-smoke)
    set_tests_properties(render.bsn-terminator.runs PROPERTIES
        PASS_REGULAR_EXPRESSION "model=monkey method=subdiv:2 offset=on band_pixels=[1-9][0-9]* mean_error=[0-9.]+ largest_error=[0-9.]+.*wrote")
endif()
