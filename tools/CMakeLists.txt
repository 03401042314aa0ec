# Measuring tools, not installed. Each library here is linked beside the form of bsnormal its
# program uses (the static or shared library, or the internal tests' objects).

# The analytic suite: test surfaces with exact normals, the metrics, hit samplers (GLM only), and
# the real assets' truth (closest points on the dense meshes; calls the library, which the program
# links).
add_library(bsnormal_suite STATIC suite/surfaces.cpp suite/metrics.cpp suite/closest_point.cpp suite/real_assets.cpp)
target_include_directories(bsnormal_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/suite)
target_link_libraries(bsnormal_suite PUBLIC bsnormal_headers)

# The prototype normal fields of docs/prototypes.md (double precision, measuring only): for
# bsn-prototypes and the tools' tests.
add_library(bsnormal_prototypes STATIC prototypes/prototypes.cpp)
target_include_directories(bsnormal_prototypes PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/prototypes)
target_link_libraries(bsnormal_prototypes PUBLIC bsnormal_headers)

# The subdivision baseline (OpenMesh's Loop): for bsn-report and bsn-render.
if(BSNORMAL_WITH_TOOLS OR BSNORMAL_WITH_RENDER)
    add_library(bsnormal_loop STATIC loop/loop_subdivision.cpp)
    target_include_directories(bsnormal_loop PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/loop)
    target_link_libraries(bsnormal_loop PUBLIC bsnormal_headers PRIVATE OpenMeshCore)
endif()

if(BSNORMAL_WITH_TOOLS)
    # The report's measuring tool (scripts/report.sh runs it). It prints which kernels run, an
    # internal of src/eval/, so it links the library's objects, which a shared library would hide.
    add_executable(bsn-report report/main.cpp)
    target_include_directories(bsn-report PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(bsn-report PRIVATE bsnormal_suite bsnormal_loop bsnormal_objects)

    # The real assets' measuring tool (data/realasset/, scripts/report-realasset.sh): its own CSV
    # columns and inputs (files, not analytic surfaces), and the public library alone.
    add_executable(bsn-realasset realasset/main.cpp)
    target_link_libraries(bsn-realasset PRIVATE bsnormal_suite bsnormal::bsnormal)

    # What Options::seams changes on meshes with seams (docs/method.md, section 2, "Seams"):
    # it compares with the library's own seam topology (src/build/2_topology.hpp), so the objects.
    add_executable(bsn-seams seams/main.cpp)
    target_include_directories(bsn-seams PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(bsn-seams PRIVATE bsnormal_suite bsnormal_objects)

    # Makes coarse assets from dense meshes by data/realasset/README.md's recipe (OpenMesh's
    # decimater; data/holdout/README.md has its command lines).
    add_executable(bsn-decimate decimate/main.cpp)
    target_link_libraries(bsn-decimate PRIVATE bsnormal_suite bsnormal::bsnormal OpenMeshTools OpenMeshCore)

    # The prototypes on the real assets (docs/prototypes.md, scripts/report-prototypes.sh).
    add_executable(bsn-prototypes prototypes/main.cpp)
    target_link_libraries(bsn-prototypes PRIVATE bsnormal_prototypes bsnormal_suite bsnormal::bsnormal)
endif()

if(BSNORMAL_WITH_TESTS)
    # The tools' own tests: the truth, the metrics, the samplers, the real assets' truth (reading
    # data/) and the Loop baseline.
    add_executable(bsnormal_tools_tests tests/main.cpp tests/suite_test.cpp tests/metrics_test.cpp
                                        tests/irregular_continuity_test.cpp tests/real_assets_test.cpp
                                        tests/prototypes_test.cpp)
    target_link_libraries(bsnormal_tools_tests PRIVATE bsnormal_prototypes bsnormal_suite bsnormal::bsnormal Catch2::Catch2)
    target_compile_definitions(bsnormal_tools_tests PRIVATE BSNORMAL_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
    if(TARGET bsnormal_loop)
        target_sources(bsnormal_tools_tests PRIVATE tests/loop_subdivision_test.cpp)
        target_link_libraries(bsnormal_tools_tests PRIVATE bsnormal_loop)
    endif()
    include(Catch)
    catch_discover_tests(bsnormal_tools_tests TEST_PREFIX "tools." EXTRA_ARGS -w NoTests)
endif()
