# The project's analytic surfaces and the speed-against-error suite (not installed).
add_library(bsnormal_suite STATIC surfaces.cpp metrics.cpp)
target_include_directories(bsnormal_suite PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(bsnormal_suite PUBLIC bsnormal::bsnormal)
target_compile_features(bsnormal_suite PUBLIC cxx_std_20)
