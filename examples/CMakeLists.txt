# Prints each method's normals on the seed paper's torus beside the exact ones (GLM only).
add_executable(bsn-print-normals print_normals.cpp)
target_link_libraries(bsn-print-normals PRIVATE bsnormal_suite bsnormal::bsnormal)

# bsn-render: the example ray tracer and the seed paper's comparisons (Embree, stb, OpenMesh).
if(BSNORMAL_WITH_RENDER)
    add_subdirectory(render)
endif()
