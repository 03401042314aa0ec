cmake_minimum_required(VERSION 3.25)
project(bsnormal
    VERSION 0.1.0
    DESCRIPTION "Smooth per-hit shading normals on coarse triangle meshes (uniform cubic B-spline edge detail)"
    LANGUAGES CXX)

# Everything but the library itself is on only when bsnormal is the top-level project.
option(BSNORMAL_BUILD_TESTS "Build the tests" ${PROJECT_IS_TOP_LEVEL})
option(BSNORMAL_BUILD_BENCHMARKS "Build the benchmarks (Google Benchmark)" ${PROJECT_IS_TOP_LEVEL})
option(BSNORMAL_BUILD_EXAMPLES "Build the examples" ${PROJECT_IS_TOP_LEVEL})
option(BSNORMAL_INSTALL "Generate the install target" ${PROJECT_IS_TOP_LEVEL})
option(BSNORMAL_BUILD_FUZZERS "Build the libFuzzer targets (clang; instruments the library)" OFF)
set(BSNORMAL_FUZZ_SECONDS 30 CACHE STRING "How long each fuzzer's ctest run lasts")

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(glm 0.9.9 CONFIG REQUIRED)

include(GenerateExportHeader)
include(GNUInstallDirs)

# The data flow of a build, in order (see docs/method.md); after validate, the optional loader
# (load_mesh, then one reader per format), which makes the Mesh a build starts from.
add_library(bsnormal
    src/error.cpp
    src/validate.cpp
    src/load_mesh.cpp
    src/read_obj.cpp
    src/read_ply.cpp
    src/read_off.cpp
    src/read_stl.cpp
    src/face_geometry.cpp
    src/topology.cpp
    src/creases.cpp
    src/vertex_normals.cpp
    src/edge_stencils.cpp
    src/face_records.cpp
    src/kernels.cpp
    src/normal_field.cpp)
add_library(bsnormal::bsnormal ALIAS bsnormal)
target_compile_features(bsnormal PUBLIC cxx_std_20)
set_target_properties(bsnormal PROPERTIES
    CXX_EXTENSIONS OFF
    CXX_VISIBILITY_PRESET hidden
    VISIBILITY_INLINES_HIDDEN ON
    VERSION ${PROJECT_VERSION}
    SOVERSION ${PROJECT_VERSION_MAJOR})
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
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
    target_compile_options(bsnormal PRIVATE -Wall -Wextra -Wpedantic -Wconversion -Wno-sign-conversion)
endif()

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
    install(FILES LICENSE README.md DESTINATION ${CMAKE_INSTALL_DOCDIR})
endif()

if(BSNORMAL_BUILD_TESTS OR BSNORMAL_BUILD_BENCHMARKS OR BSNORMAL_BUILD_EXAMPLES)
    add_subdirectory(suite)
endif()
if(BSNORMAL_BUILD_TESTS)
    enable_testing()
    add_subdirectory(tests)
endif()
if(BSNORMAL_BUILD_BENCHMARKS)
    add_subdirectory(benchmarks)
endif()
if(BSNORMAL_BUILD_EXAMPLES)
    add_subdirectory(examples)
endif()
if(BSNORMAL_BUILD_FUZZERS)
    enable_testing()
    add_subdirectory(fuzz)
endif()
