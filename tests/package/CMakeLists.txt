# A consumer of the installed (or exported build-tree) package, as a user's project would be.
cmake_minimum_required(VERSION 3.25)
project(bsnormal_consumer LANGUAGES CXX)
# The version to ask for: the tests pass the project's own, so that a version file that refused
# it fails them; empty, any version.
set(BSNORMAL_VERSION "" CACHE STRING "bsnormal version to ask find_package for")
find_package(bsnormal ${BSNORMAL_VERSION} CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE bsnormal::bsnormal)
