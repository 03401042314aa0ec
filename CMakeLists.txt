cmake_minimum_required(VERSION 3.25)
# The version, here only: the package's version file, the shared library's SONAME, the consumer
# test and the docs follow it. Bump it with every change of public API, ABI or default behaviour
# (CHANGELOG.md); the version file promises SameMinorVersion compatibility.
project(bsnormal
    VERSION 0.2.0
    DESCRIPTION "Smooth per-hit shading normals on coarse triangle meshes (uniform cubic B-spline edge detail)"
    LANGUAGES CXX)

include(cmake/BsnormalParts.cmake)

# The library needs GLM alone. Everything else is an optional part (cmake/BsnormalParts.cmake):
# AUTO when bsnormal is the top-level project (built where what it needs is installed, skipped
# with one message where not), OFF under add_subdirectory; ON makes a missing package an error.
if(PROJECT_IS_TOP_LEVEL)
    set(part_default AUTO)
else()
    set(part_default OFF)
endif()
bsnormal_part(BSNORMAL_BUILD_TESTS "the tests (Catch2 v2)" ${part_default})
bsnormal_part(BSNORMAL_BUILD_BENCHMARKS "the benchmarks (Google Benchmark)" ${part_default})
bsnormal_part(BSNORMAL_BUILD_TOOLS "the analytic suite's report tool bsn-report and its Loop subdivision baseline (OpenMesh)" ${part_default})
bsnormal_part(BSNORMAL_BUILD_EXAMPLES "the examples: bsn-print-normals, and the ray tracer bsn-render (Embree 3 with TBB, stb, OpenMesh)" ${part_default})
option(BSNORMAL_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(BSNORMAL_BUILD_FUZZERS "Build the libFuzzer targets (clang; an instrumented copy of the library)" OFF)
option(BSNORMAL_WARNINGS_AS_ERRORS "Compile the library with warnings as errors" OFF)
set(BSNORMAL_FUZZ_SECONDS 30 CACHE STRING "How long each fuzzer's ctest run lasts")
set(BSNORMAL_FUZZ_SEED 1 CACHE STRING "libFuzzer seed of the fuzzers' ctest runs (fixed, so that a run can be repeated)")

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(glm 0.9.9 CONFIG REQUIRED)

include(GenerateExportHeader)
include(GNUInstallDirs)

# ---- The library -------------------------------------------------------------------------------
# One folder a concept (docs/layout.md): build/ the preprocessing steps in the order they run,
# eval/ the records and the per-hit kernels, io/ the mesh loader, common/ what several share; the
# facade normal_field.cpp ties build and evaluation together.
set(BSNORMAL_SOURCES
    src/error.cpp
    src/normal_field.cpp
    src/reflection.cpp
    src/topology.cpp
    src/common/buffer.cpp
    src/build/pipeline.cpp
    src/build/1_validate.cpp
    src/build/1b_locality.cpp
    src/build/2_topology.cpp
    src/build/3_face_geometry.cpp
    src/build/4_fans.cpp
    src/build/5_vertex_normals.cpp
    src/build/6_edge_details.cpp
    src/build/6b_cubic_controls.cpp
    src/build/7_face_records.cpp
    src/eval/kernels.cpp
    src/eval/derivatives.cpp
    src/texture_derivatives.cpp
    src/io/load_mesh.cpp
    src/io/messages.cpp
    src/io/weld.cpp
    src/io/read_obj.cpp
    src/io/read_ply.cpp
    src/io/read_off.cpp
    src/io/read_stl.cpp)
list(TRANSFORM BSNORMAL_SOURCES PREPEND ${PROJECT_SOURCE_DIR}/)
set(BSNORMAL_WARNINGS -Wall -Wextra -Wpedantic -Wconversion -Wno-sign-conversion)
if(BSNORMAL_WARNINGS_AS_ERRORS)
    list(APPEND BSNORMAL_WARNINGS -Werror)
endif()

# What compiling against the public headers needs: for the library's own parts and for helpers
# (bsnormal_suite) that are linked beside whichever form of the library a program uses.
add_library(bsnormal_headers INTERFACE)
target_include_directories(bsnormal_headers INTERFACE
    ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
target_link_libraries(bsnormal_headers INTERFACE glm::glm)
target_compile_features(bsnormal_headers INTERFACE cxx_std_20)
if(NOT BUILD_SHARED_LIBS)
    target_compile_definitions(bsnormal_headers INTERFACE BSNORMAL_STATIC_DEFINE)
endif()

# The library's objects, compiled once: the library is made of them, and the internal tests and
# bsn-report link them directly (a shared library hides its internals). Compile options and
# properties that a parent project sets on `bsnormal` therefore do not reach its sources; set them
# on `bsnormal_objects` (POSITION_INDEPENDENT_CODE follows CMAKE_POSITION_INDEPENDENT_CODE).
add_library(bsnormal_objects OBJECT ${BSNORMAL_SOURCES})
target_include_directories(bsnormal_objects PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bsnormal_objects PUBLIC bsnormal_headers)
set_target_properties(bsnormal_objects PROPERTIES
    CXX_EXTENSIONS OFF
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON)
if(BUILD_SHARED_LIBS)
    set_target_properties(bsnormal_objects PROPERTIES POSITION_INDEPENDENT_CODE ON)
    target_compile_definitions(bsnormal_objects PRIVATE bsnormal_EXPORTS)  # exporting, not importing
endif()
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bsnormal_objects PRIVATE ${BSNORMAL_WARNINGS})
endif()

add_library(bsnormal $<TARGET_OBJECTS:bsnormal_objects>)
add_library(bsnormal::bsnormal ALIAS bsnormal)
target_compile_features(bsnormal PUBLIC cxx_std_20)
string(REGEX MATCH "^[0-9]+\\.[0-9]+" BSNORMAL_MINOR_VERSION ${PROJECT_VERSION})
set_target_properties(bsnormal PROPERTIES
    VERSION ${PROJECT_VERSION}
    # SameMinorVersion: before 1.0 each minor version may change the ABI.
    SOVERSION ${BSNORMAL_MINOR_VERSION})
generate_export_header(bsnormal
    BASE_NAME bsnormal
    EXPORT_MACRO_NAME BSNORMAL_API
    EXPORT_FILE_NAME ${PROJECT_BINARY_DIR}/include/bsnormal/export.hpp)
if(NOT BUILD_SHARED_LIBS)
    target_compile_definitions(bsnormal PUBLIC BSNORMAL_STATIC_DEFINE)
endif()
target_include_directories(bsnormal
    PUBLIC
        $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
        $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
        $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(bsnormal PUBLIC glm::glm)

# Package: bsnormalConfig.cmake for both the install tree and the build tree.
include(CMakePackageConfigHelpers)
set(BSNORMAL_CMAKE_DIR ${CMAKE_INSTALL_LIBDIR}/cmake/bsnormal)
configure_package_config_file(cmake/bsnormalConfig.cmake.in
    ${PROJECT_BINARY_DIR}/bsnormalConfig.cmake
    INSTALL_DESTINATION ${BSNORMAL_CMAKE_DIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/bsnormalConfigVersion.cmake
    COMPATIBILITY SameMinorVersion)
export(TARGETS bsnormal NAMESPACE bsnormal:: FILE ${PROJECT_BINARY_DIR}/bsnormalTargets.cmake)

if(BSNORMAL_INSTALL)
    install(TARGETS bsnormal EXPORT bsnormalTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
    install(DIRECTORY include/bsnormal DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
    install(FILES ${PROJECT_BINARY_DIR}/include/bsnormal/export.hpp
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/bsnormal)
    install(EXPORT bsnormalTargets NAMESPACE bsnormal:: DESTINATION ${BSNORMAL_CMAKE_DIR})
    install(FILES
        ${PROJECT_BINARY_DIR}/bsnormalConfig.cmake
        ${PROJECT_BINARY_DIR}/bsnormalConfigVersion.cmake
        DESTINATION ${BSNORMAL_CMAKE_DIR})
    install(FILES LICENSE README.md CHANGELOG.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()

# ---- Optional parts: what each needs, found once here -------------------------------------------
bsnormal_part_wanted(BSNORMAL_BUILD_TESTS want_tests)
bsnormal_part_wanted(BSNORMAL_BUILD_BENCHMARKS want_benchmarks)
bsnormal_part_wanted(BSNORMAL_BUILD_TOOLS want_tools)
bsnormal_part_wanted(BSNORMAL_BUILD_EXAMPLES want_examples)

if(want_tests)
    find_package(Catch2 2 CONFIG QUIET)
    find_package(Threads QUIET)
    set(missing)
    bsnormal_part_needs(missing Catch2_FOUND "Catch2 v2 (Debian: catch2)")
    bsnormal_part_needs(missing Threads_FOUND "a threads library")
    bsnormal_part_resolve(BSNORMAL_BUILD_TESTS "the tests" BSNORMAL_WITH_TESTS MISSING ${missing})
endif()
if(want_benchmarks)
    find_package(benchmark CONFIG QUIET)
    set(missing)
    bsnormal_part_needs(missing benchmark_FOUND "Google Benchmark (Debian: libbenchmark-dev)")
    bsnormal_part_resolve(BSNORMAL_BUILD_BENCHMARKS "the benchmarks" BSNORMAL_WITH_BENCHMARKS MISSING ${missing})
endif()
if(want_tools OR want_examples)
    find_package(OpenMesh CONFIG QUIET)  # no version argument: Debian's package has no version file
endif()
if(want_tools)
    set(missing)
    bsnormal_part_needs(missing OpenMesh_FOUND "OpenMesh (Debian: libopenmesh-dev)")
    bsnormal_part_resolve(BSNORMAL_BUILD_TOOLS "bsn-report and the Loop baseline" BSNORMAL_WITH_TOOLS
        MISSING ${missing})
endif()
if(want_examples)
    set(BSNORMAL_WITH_PRINT_NORMALS TRUE)
    find_package(embree 3 CONFIG QUIET)  # its config needs TBB (libtbb-dev)
    find_path(STB_INCLUDE_DIR stb/stb_image_write.h)  # libstb-dev has no CMake package
    find_package(Threads QUIET)
    set(missing)
    bsnormal_part_needs(missing OpenMesh_FOUND "OpenMesh (Debian: libopenmesh-dev)")
    bsnormal_part_needs(missing embree_FOUND "Embree 3 (Debian: libembree-dev and libtbb-dev)")
    bsnormal_part_needs(missing STB_INCLUDE_DIR "stb (Debian: libstb-dev)")
    bsnormal_part_needs(missing Threads_FOUND "a threads library")
    bsnormal_part_resolve(BSNORMAL_BUILD_EXAMPLES "the example ray tracer bsn-render" BSNORMAL_WITH_RENDER
        MISSING ${missing})
endif()

# Before any folder that adds tests (tools/ and examples/ have tests of their own).
if(BSNORMAL_WITH_TESTS OR BSNORMAL_BUILD_FUZZERS)
    enable_testing()
endif()
# The analytic suite (GLM only) serves the tests, the benchmarks, the report and the examples.
if(BSNORMAL_WITH_TESTS OR BSNORMAL_WITH_BENCHMARKS OR BSNORMAL_WITH_TOOLS OR BSNORMAL_WITH_PRINT_NORMALS)
    add_subdirectory(tools)
endif()
if(BSNORMAL_WITH_TESTS)
    add_subdirectory(tests)
endif()
if(BSNORMAL_WITH_BENCHMARKS)
    add_subdirectory(benchmarks)
endif()
if(BSNORMAL_WITH_PRINT_NORMALS)
    add_subdirectory(examples)
endif()
if(BSNORMAL_BUILD_FUZZERS)
    add_subdirectory(fuzz)
endif()
