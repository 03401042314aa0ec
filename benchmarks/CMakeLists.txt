# evaluateNormal and NormalField::build timed separately, over prepared inputs; loadMesh on the
# inputs whose cost must stay linear.
add_executable(bsnormal_benchmarks evaluate_benchmark.cpp build_benchmark.cpp load_benchmark.cpp benchmark_meshes.cpp)
target_link_libraries(bsnormal_benchmarks PRIVATE bsnormal_suite bsnormal::bsnormal benchmark::benchmark_main)

# The build at scale (issue 13, scripts/report-scale.sh): its own program, because it replaces
# operator new to count the build's peak heap, and because its runs take minutes. Embree's BVH
# build is timed beside it when Embree 3 is installed, and the Loop-subdivided armadillo is
# measured when the tools (OpenMesh) are built.
add_executable(bsnormal_scale_benchmarks scale_benchmark.cpp benchmark_meshes.cpp)
target_link_libraries(bsnormal_scale_benchmarks PRIVATE bsnormal_suite bsnormal::bsnormal benchmark::benchmark)
target_compile_definitions(bsnormal_scale_benchmarks PRIVATE BSNORMAL_BENCH_MESHES="${PROJECT_SOURCE_DIR}/data/meshes")
if(NOT embree_FOUND)
    find_package(embree 3 CONFIG QUIET)
endif()
if(embree_FOUND)
    target_link_libraries(bsnormal_scale_benchmarks PRIVATE embree)
    target_compile_definitions(bsnormal_scale_benchmarks PRIVATE BSNORMAL_BENCH_EMBREE)
else()
    message(STATUS "bsnormal: the scale benchmarks run without Embree's BVH build (Embree 3 not found)")
endif()
if(TARGET bsnormal_loop)
    target_link_libraries(bsnormal_scale_benchmarks PRIVATE bsnormal_loop)
    target_compile_definitions(bsnormal_scale_benchmarks PRIVATE BSNORMAL_BENCH_LOOP)
endif()
