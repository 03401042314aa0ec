# The tests: api/ through the public headers only, internal/ of the preprocessing steps and the
# kernels, support/ their helpers, package/ a consumer of the installed package. The tools' own
# tests are in tools/tests, the example tracer's in examples/render/tests.
include(Catch)

# Public-API tests, linked to the library as a user links it (static or shared).
add_executable(bsnormal_tests
    support/main.cpp
    api/normal_field_properties_test.cpp
    api/normal_field_bad_input_test.cpp
    api/normal_field_hard_cases_test.cpp
    api/normal_field_invariance_test.cpp
    api/normal_field_formulas_test.cpp
    api/normal_field_ownership_test.cpp
    api/load_mesh_test.cpp
    api/real_meshes_test.cpp
    api/normal_field_folds_test.cpp
    api/normal_field_cubic_test.cpp
    api/normal_field_derivatives_test.cpp
    api/normal_field_seams_test.cpp
    api/concurrency_test.cpp
    api/parallel_build_test.cpp
    api/reflection_test.cpp)
target_include_directories(bsnormal_tests PRIVATE support)
target_link_libraries(bsnormal_tests PRIVATE bsnormal_suite bsnormal::bsnormal Catch2::Catch2 Threads::Threads)
# The repository's test meshes (data/meshes; sources and terms in data/README.md).
target_compile_definitions(bsnormal_tests PRIVATE BSNORMAL_TEST_MESHES="${PROJECT_SOURCE_DIR}/data/meshes"
    BSNORMAL_SUZANNE="${PROJECT_SOURCE_DIR}/examples/render/models/suzanne.obj")
catch_discover_tests(bsnormal_tests EXTRA_ARGS -w NoTests)  # a name that matches no case fails

# The allocation count replaces operator new and delete for a whole program, which a sanitizer
# that owns them (ThreadSanitizer) forbids: its own program, outside the TSan stage.
add_executable(bsnormal_allocation_tests support/main.cpp api/allocation_test.cpp)
target_include_directories(bsnormal_allocation_tests PRIVATE support)
target_link_libraries(bsnormal_allocation_tests PRIVATE bsnormal_suite bsnormal::bsnormal Catch2::Catch2)
catch_discover_tests(bsnormal_allocation_tests EXTRA_ARGS -w NoTests)

# Tests of the steps themselves: the internal headers, and the library's objects linked directly,
# so that they run against a shared-library build too.
add_executable(bsnormal_internal_tests
    support/main.cpp
    internal/topology_test.cpp
    internal/edge_details_test.cpp
    internal/kernels_test.cpp
    internal/buffer_test.cpp
    internal/parallel_test.cpp
    internal/locality_test.cpp
    internal/cubic_controls_test.cpp)
target_include_directories(bsnormal_internal_tests PRIVATE support ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bsnormal_internal_tests PRIVATE bsnormal_suite bsnormal_objects Catch2::Catch2)
target_compile_definitions(bsnormal_internal_tests PRIVATE
    BSNORMAL_TEST_REALASSETS="${PROJECT_SOURCE_DIR}/data/realasset")
catch_discover_tests(bsnormal_internal_tests TEST_PREFIX "internal." EXTRA_ARGS -w NoTests)

# The CMake package, consumed from the build tree and from an install tree (when this project
# installs); the consumer asks for this project's version, so a version file that refused it
# would fail here.
if(NOT BSNORMAL_INSTALL)
    return()
endif()
set(consumer_options -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
    -DBSNORMAL_VERSION=${BSNORMAL_MINOR_VERSION})
add_test(NAME package.build_tree
    COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
        ${CMAKE_CURRENT_SOURCE_DIR}/package ${CMAKE_CURRENT_BINARY_DIR}/package-build-tree
        --build-generator ${CMAKE_GENERATOR}
        --build-options ${consumer_options} -Dbsnormal_DIR=${PROJECT_BINARY_DIR}
        --test-command consumer)
add_test(NAME package.install
    COMMAND ${CMAKE_COMMAND} --install ${PROJECT_BINARY_DIR} --prefix ${CMAKE_CURRENT_BINARY_DIR}/package-prefix)
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP bsnormal_installed)
add_test(NAME package.install_tree
    COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
        ${CMAKE_CURRENT_SOURCE_DIR}/package ${CMAKE_CURRENT_BINARY_DIR}/package-install-tree
        --build-generator ${CMAKE_GENERATOR}
        --build-options ${consumer_options} -DCMAKE_PREFIX_PATH=${CMAKE_CURRENT_BINARY_DIR}/package-prefix
        --test-command consumer)
set_tests_properties(package.install_tree PROPERTIES FIXTURES_REQUIRED bsnormal_installed)
