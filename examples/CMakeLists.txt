add_executable(bsn-print-normals print_normals.cpp)
target_link_libraries(bsn-print-normals PRIVATE bsnormal::bsnormal bsnormal_suite)

# bsn-render: the example ray tracer and the seed paper's comparisons.
add_subdirectory(render)
