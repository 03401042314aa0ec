# libFuzzer targets (clang only): the mesh readers on arbitrary bytes, and NormalField::build plus
# evaluation on meshes decoded from arbitrary bytes. They link their own copy of the library,
# instrumented for coverage and built with AddressSanitizer and UndefinedBehaviorSanitizer, so a
# finding is any crash, any sanitizer report or any broken promise the targets check.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "BSNORMAL_BUILD_FUZZERS needs clang (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()
set(sanitizers -fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer)
add_library(bsnormal_fuzzed STATIC ${BSNORMAL_SOURCES})
target_include_directories(bsnormal_fuzzed PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(bsnormal_fuzzed PUBLIC bsnormal_headers)
target_compile_definitions(bsnormal_fuzzed PUBLIC BSNORMAL_STATIC_DEFINE)
target_compile_options(bsnormal_fuzzed PRIVATE -fsanitize=fuzzer-no-link ${sanitizers})

foreach(target fuzz_load_mesh fuzz_build_field)
    add_executable(${target} ${target}.cpp)
    # src/ for the readers' internals, the suite for its unit-normal check (metrics.hpp).
    target_include_directories(${target} PRIVATE ${PROJECT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/tools/suite)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer ${sanitizers})
    target_link_options(${target} PRIVATE -fsanitize=fuzzer ${sanitizers})
    target_link_libraries(${target} PRIVATE bsnormal_fuzzed)

    # Replay: every seed and every kept crasher once. Run: every target for a short while,
    # writing what it finds into the build tree, not into the committed corpus.
    set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
    set(found ${CMAKE_CURRENT_BINARY_DIR}/found/${target})
    file(MAKE_DIRECTORY ${found})
    set(options -rss_limit_mb=2048 -timeout=10 -artifact_prefix=${CMAKE_CURRENT_BINARY_DIR}/${target}-)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict)
        list(APPEND options -dict=${CMAKE_CURRENT_SOURCE_DIR}/${target}.dict)
    endif()
    add_test(NAME ${target}.replay COMMAND ${target} ${options} -runs=0 ${corpus})
    add_test(NAME ${target}.run COMMAND ${target} ${options} -seed=${BSNORMAL_FUZZ_SEED} -max_total_time=${BSNORMAL_FUZZ_SECONDS} ${found} ${corpus})
endforeach()
