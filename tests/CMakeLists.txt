find_package(Catch2 2 CONFIG REQUIRED)
find_package(Threads REQUIRED)
include(Catch)

# Public-API tests: only what a user can see.
add_executable(bsnormal_tests
    main.cpp
    normal_field_properties_test.cpp
    normal_field_bad_input_test.cpp
    normal_field_hard_cases_test.cpp
    normal_field_invariance_test.cpp
    load_mesh_test.cpp
    real_meshes_test.cpp
    concurrency_test.cpp
    suite_test.cpp)
target_link_libraries(bsnormal_tests PRIVATE bsnormal::bsnormal bsnormal_suite Catch2::Catch2 Threads::Threads)
catch_discover_tests(bsnormal_tests)

# The shared test meshes live beside the repository (<root>/../shared). The tests that read them
# fail when the folder is missing; they never skip.
set(BSNORMAL_TEST_MESHES ${PROJECT_SOURCE_DIR}/../shared/data/meshes)
cmake_path(NORMAL_PATH BSNORMAL_TEST_MESHES)
if(NOT IS_DIRECTORY ${BSNORMAL_TEST_MESHES})
    message(WARNING "test meshes not found at ${BSNORMAL_TEST_MESHES}: the tests that read them will fail")
endif()
target_compile_definitions(bsnormal_tests PRIVATE BSNORMAL_TEST_MESHES="${BSNORMAL_TEST_MESHES}")

# Tests of the preprocessing steps themselves (need the internal headers and a static library).
if(NOT BUILD_SHARED_LIBS)
    add_executable(bsnormal_internal_tests
        main.cpp
        topology_test.cpp
        edge_stencils_test.cpp
        evaluate_kernels_test.cpp)
    target_include_directories(bsnormal_internal_tests PRIVATE ${PROJECT_SOURCE_DIR}/src)
    target_link_libraries(bsnormal_internal_tests PRIVATE bsnormal::bsnormal bsnormal_suite Catch2::Catch2)
    catch_discover_tests(bsnormal_internal_tests)
endif()

# The CMake package, consumed from the build tree and from an install tree.
set(consumer_options -DCMAKE_BUILD_TYPE=Release -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER})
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
