find_package(GTest REQUIRED)
include(GoogleTest)

file(GLOB DOMUS_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/cpp/*.cpp)
add_executable(domus_tests ${DOMUS_TEST_SOURCES})
target_link_libraries(domus_tests PRIVATE domus_core GTest::gtest GTest::gtest_main
  nlohmann_json::nlohmann_json)
target_compile_definitions(domus_tests PRIVATE
  DOMUS_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  DOMUS_SHARED_DIR="${CMAKE_SOURCE_DIR}/../shared"
  DOMUS_CLI="$<TARGET_FILE:domus>")
add_dependencies(domus_tests domus)
gtest_discover_tests(domus_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)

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
