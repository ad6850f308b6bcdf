find_package(GTest REQUIRED)
include(GoogleTest)

# One GoogleTest executable per tests/cpp/test_*.cpp, so that each stage's tests build alone.
file(GLOB DOMUS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/test_*.cpp)
file(GLOB DOMUS_TEST_SUPPORT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/support/*.cpp)
if(DOMUS_TEST_SUPPORT)
  add_library(domus_test_support STATIC ${DOMUS_TEST_SUPPORT})
  target_include_directories(domus_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
  target_link_libraries(domus_test_support PUBLIC domus_core GTest::gtest)
  target_compile_definitions(domus_test_support PRIVATE DOMUS_CLI="$<TARGET_FILE:domus>")
  add_dependencies(domus_test_support domus)
endif()
foreach(src ${DOMUS_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/cpp)
  target_link_libraries(${name} PRIVATE domus_core GTest::gtest GTest::gtest_main
    nlohmann_json::nlohmann_json)
  if(DOMUS_TEST_SUPPORT)
    target_link_libraries(${name} PRIVATE domus_test_support)
  endif()
  if(name MATCHES "^test_kb")  # the embedded knowledge base (libdomus_kb)
    target_link_libraries(${name} PRIVATE domus_kb)
  endif()
  target_compile_definitions(${name} PRIVATE
    DOMUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    DOMUS_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
    DOMUS_CLI="$<TARGET_FILE:domus>")
  add_dependencies(${name} domus)  # tests run the built command
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()

# plunit suites: each tests/prolog/*.plt is one ctest test.
file(GLOB DOMUS_PLT CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/prolog/*.plt)
foreach(plt ${DOMUS_PLT})
  get_filename_component(name ${plt} NAME_WE)
  add_test(NAME plunit.${name}
           COMMAND ${CMAKE_SOURCE_DIR}/scripts/run-plunit ${plt}
           WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  set_tests_properties(plunit.${name} PROPERTIES TIMEOUT 300
    ENVIRONMENT "DOMUS_LIB_DIR=${CMAKE_BINARY_DIR}/lib;DOMUS_SANITIZE=$<BOOL:${DOMUS_SANITIZE}>;DOMUS_CLI=$<TARGET_FILE:domus>")
endforeach()

# The planner example (examples/put_glass.cpp) on a bundled frame, and the installed library
# (cmake --install, then find_package(domus) and pkg-config from a fresh project).
add_test(NAME example.put_glass COMMAND put_glass ${CMAKE_SOURCE_DIR}/data/pcl/office1.pcd)
set_tests_properties(example.put_glass PROPERTIES TIMEOUT 120
  PASS_REGULAR_EXPRESSION "plan: put the glass on dining_table_1 \\(best of [0-9]+ surfaces\\)\n.*move_to +base .*\n +2\\. place +glass at \\(-?[0-9.]+, -?[0-9.]+, 0\\.8[0-9]+\\)\n +3\\. release")
if(NOT DOMUS_SANITIZE)
  add_test(NAME example.installed
           COMMAND ${CMAKE_SOURCE_DIR}/examples/check-install ${CMAKE_BINARY_DIR} ${CMAKE_SOURCE_DIR}/data/pcl/office1.pcd)
  set_tests_properties(example.installed PROPERTIES TIMEOUT 600)
endif()
