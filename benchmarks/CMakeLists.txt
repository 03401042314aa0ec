# evaluateNormal and NormalField::build timed separately, over prepared inputs; loadMesh on the
# inputs whose cost must stay linear.
add_executable(bsnormal_benchmarks evaluate_benchmark.cpp build_benchmark.cpp load_benchmark.cpp benchmark_meshes.cpp)
target_link_libraries(bsnormal_benchmarks PRIVATE bsnormal_suite bsnormal::bsnormal benchmark::benchmark_main)
