# A consumer of the installed (or exported build-tree) package, as a user's project would be.
cmake_minimum_required(VERSION 3.25)
project(bsnormal_consumer LANGUAGES CXX)
find_package(bsnormal 0.1 CONFIG REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE bsnormal::bsnormal)
