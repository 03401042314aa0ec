# The project's analytic surfaces, the speed-against-error metrics and the subdivision baseline
# (not installed).
find_package(OpenMesh CONFIG REQUIRED)
add_library(bsnormal_suite STATIC surfaces.cpp metrics.cpp loop_subdivision.cpp)
target_include_directories(bsnormal_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsnormal_suite PUBLIC bsnormal::bsnormal PRIVATE OpenMeshCore)
target_compile_features(bsnormal_suite PUBLIC cxx_std_20)

# The report's measuring tool (scripts/report.sh runs it).
add_executable(bsn-report report_main.cpp)
target_link_libraries(bsn-report PRIVATE bsnormal_suite)
target_include_directories(bsn-report PRIVATE ${PROJECT_SOURCE_DIR}/src)
