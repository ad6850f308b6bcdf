find_package(benchmark REQUIRED)
file(GLOB DOMUS_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(domus_bench ${DOMUS_BENCH_SOURCES})
target_include_directories(domus_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(domus_bench PRIVATE ${PCL_DEFINITIONS}
  DOMUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(domus_bench PRIVATE domus_core benchmark::benchmark ${PCL_LIBRARIES})
target_link_libraries(domus_bench PRIVATE domus_kb)  # bench_kb.cpp: the embedded knowledge base
set_target_properties(domus_bench PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
