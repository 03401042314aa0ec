# bsn-render: a small Whitted ray tracer (Embree 3, PNG through stb) that shades with bsnormal
# through its public API, and the seed paper's comparisons (docs/render.md).
find_package(embree 3 CONFIG REQUIRED)   # libembree-dev; its config needs libtbb-dev
find_package(Threads REQUIRED)
# libstb-dev has no CMake package: headers only, the implementation is compiled in image.cpp.
find_path(STB_INCLUDE_DIR stb/stb_image_write.h REQUIRED)

# The built-in scenes are the files in scenes/, compiled in: one definition, readable as examples.
file(READ scenes/default.scene DEFAULT_SCENE)
file(READ scenes/stage.scene STAGE_SCENE)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS scenes/default.scene scenes/stage.scene)
configure_file(builtin_scenes.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp @ONLY)

# Everything but main(), so that the tests can reach it.
add_library(bsn_render_core STATIC
    method.cpp
    scene.cpp
    scene_mesh.cpp
    ${CMAKE_CURRENT_BINARY_DIR}/builtin_scenes.cpp
    geometry.cpp
    camera.cpp
    shading.cpp
    progress.cpp
    tracer.cpp
    font.cpp
    image.cpp
    peak_memory.cpp
    cli.cpp)
# One translation unit: the files share the heavy headers (GLM, Embree, the standard library), and
# the README promises the whole build and the render in under a minute on 2 cores.
set_target_properties(bsn_render_core PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 8)
target_include_directories(bsn_render_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_include_directories(bsn_render_core SYSTEM PRIVATE ${STB_INCLUDE_DIR})
target_link_libraries(bsn_render_core PUBLIC bsnormal::bsnormal bsnormal_suite embree Threads::Threads)
target_compile_features(bsn_render_core PUBLIC cxx_std_20)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bsn_render_core PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wno-sign-conversion)
endif()

add_executable(bsn-render main.cpp)
target_link_libraries(bsn-render PRIVATE bsn_render_core)
if(BSNORMAL_INSTALL)
    install(TARGETS bsn-render RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

if(BSNORMAL_BUILD_TESTS)
    find_package(Catch2 2 CONFIG REQUIRED)
    include(Catch)
    add_executable(bsn_render_tests
        tests/main.cpp
        tests/method_test.cpp
        tests/scene_test.cpp
        tests/shading_test.cpp
        tests/image_test.cpp
        tests/geometry_test.cpp
        tests/tracer_test.cpp
        tests/cli_test.cpp)
    target_include_directories(bsn_render_tests SYSTEM PRIVATE ${STB_INCLUDE_DIR})
    target_link_libraries(bsn_render_tests PRIVATE bsn_render_core Catch2::Catch2)
    catch_discover_tests(bsn_render_tests TEST_PREFIX "render.")

    # The program itself: a tiny picture of the default scene with each method.
    foreach(method flat phong bspline pn subdiv:1)
        string(REPLACE ":" "" name ${method})
        add_test(NAME render.bsn-render.${name}
            COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:bsn-render> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke-${name}.png
                    "-DARGS=--method;${method};--size;64x48"
                    -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/render_smoke.cmake)
    endforeach()
    add_test(NAME render.bsn-render.compare
        COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:bsn-render> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke-compare.png
                "-DARGS=--compare;flat,bspline;--terminator;both;--columns;2;--size;64x48;--model;icosphere"
                -DEXPECT_PICTURES=4 -DEXPECT_WIDTH=130 -DEXPECT_HEIGHT=98
                -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/render_smoke.cmake)
    add_test(NAME render.bsn-render.example_scene
        COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:bsn-render> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke-example.png
                "-DARGS=--scene;${CMAKE_CURRENT_SOURCE_DIR}/scenes/example.scene;--size;64x48"
                -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/render_smoke.cmake)
    # Errors: a clear message on stderr and a non-zero exit, no picture.
    add_test(NAME render.bsn-render.bad_scene_file
        COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:bsn-render> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke-bad.png
                "-DARGS=--scene;${CMAKE_CURRENT_SOURCE_DIR}/tests/bad.scene"
                "-DEXPECT_ERROR=bad.scene:3: light: unknown key 'colour'"
                -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/render_smoke.cmake)
    # Phase 1: mesh files wait for bsnormal::loadMesh; the message says so (this test changes then).
    add_test(NAME render.bsn-render.mesh_file_needs_loader
        COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:bsn-render> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke-bad.png
                "-DARGS=--mesh;suzanne.obj" "-DEXPECT_ERROR=suzanne.obj: mesh files need bsnormal::loadMesh (not merged yet)"
                -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/render_smoke.cmake)
    add_test(NAME render.bsn-render.bad_flag
        COMMAND ${CMAKE_COMMAND} -DPROGRAM=$<TARGET_FILE:bsn-render> -DOUT=${CMAKE_CURRENT_BINARY_DIR}/smoke-bad.png
                "-DARGS=--method;gouraud" "-DEXPECT_ERROR=unknown method 'gouraud'"
                -P ${CMAKE_CURRENT_SOURCE_DIR}/tests/render_smoke.cmake)
endif()
