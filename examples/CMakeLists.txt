# The examples: programs a robot's planner would be, linked against libdomus_kb.
# Built by the main build (tests run them), or on their own against an installed Domus:
#   cmake -S examples -B build-examples -DCMAKE_PREFIX_PATH=<prefix> && cmake --build build-examples
cmake_minimum_required(VERSION 3.18)
project(domus_examples LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT TARGET domus::domus_kb)
  find_package(domus 0.1 REQUIRED)
endif()
add_executable(put_glass put_glass.cpp)
target_link_libraries(put_glass PRIVATE domus::domus_kb)
