cmake_minimum_required(VERSION 3.18)
project(domus VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

# Built by SWI-Prolog's pack_install (its build sets SWIPL_PACK_VERSION in the environment and
# passes as CMAKE_INSTALL_PREFIX the prefix it would install programs into, such as /usr/local):
# only the foreign library is built, no tests or benchmarks are run, and it is installed into
# the pack's own lib/<arch> (where prolog/domus.pl looks), nothing outside the pack.
if(DEFINED ENV{SWIPL_PACK_VERSION})
  set(DOMUS_PACK_BUILD ON)
else()
  set(DOMUS_PACK_BUILD OFF)
endif()
if(DOMUS_PACK_BUILD)
  set(DOMUS_DEFAULT_EXTRAS OFF)
else()
  set(DOMUS_DEFAULT_EXTRAS ON)
endif()
option(DOMUS_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DOMUS_BUILD_TESTS "Build the tests" ${DOMUS_DEFAULT_EXTRAS})
option(DOMUS_BUILD_BENCH "Build the benchmarks" ${DOMUS_DEFAULT_EXTRAS})
if(DOMUS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=all)
  add_link_options(-fsanitize=address,undefined)
endif()
add_compile_options(-Wall -Wextra)

# Debian 12: PCL's config drags in VTK, whose MPI target is broken; we need no visualisation.
set(CMAKE_DISABLE_FIND_PACKAGE_VTK ON)
find_package(PCL 1.10 REQUIRED COMPONENTS common io kdtree search features segmentation
             sample_consensus filters registration)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Boost 1.70 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(PNG REQUIRED)
# The simulator (issue 3): Embree 3 ray casting, assimp mesh import.
find_package(embree 3 REQUIRED)
find_package(assimp REQUIRED)
find_program(SWIPL_PROGRAM swipl REQUIRED)
find_path(SWIPL_INCLUDE_DIR SWI-cpp2.h PATHS /usr/lib/swi-prolog/include REQUIRED)

# ---------------------------------------------------------------- the C++ core (no Prolog)
file(GLOB DOMUS_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/foreign/src/core/*.cpp)
add_library(domus_core STATIC ${DOMUS_CORE_SOURCES})
target_include_directories(domus_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/foreign/include> $<INSTALL_INTERFACE:include>)
target_include_directories(domus_core SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(domus_core PRIVATE ${PCL_DEFINITIONS})
target_link_libraries(domus_core PUBLIC Eigen3::Eigen PRIVATE ${PCL_LIBRARIES}
  nlohmann_json::nlohmann_json PNG::PNG)
target_link_libraries(domus_core PRIVATE embree assimp::assimp)  # simulator (sim_*.cpp)

# ---------------------------------------------------------------- the domus command
file(GLOB DOMUS_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/foreign/src/cli/*.cpp)
if(NOT DOMUS_CLI_SOURCES)
  message(FATAL_ERROR "foreign/src/cli/ has no sources")
endif()
add_executable(domus ${DOMUS_CLI_SOURCES})
target_link_libraries(domus PRIVATE domus_core CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(domus PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# ---------------------------------------------------------------- the Prolog binding
# The only code that includes SWI-cpp2.h. Built as a foreign library loaded by prolog/domus.pl.
file(GLOB DOMUS_PL_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/foreign/src/binding/*.cpp)
if(NOT DOMUS_PL_SOURCES)
  message(FATAL_ERROR "foreign/src/binding/ has no sources")
endif()
add_library(domus_pl MODULE ${DOMUS_PL_SOURCES})
target_include_directories(domus_pl SYSTEM PRIVATE ${SWIPL_INCLUDE_DIR})
target_link_libraries(domus_pl PRIVATE domus_core)
set_target_properties(domus_pl PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# ---------------------------------------------------------------- embedded Prolog (domus_kb)
# libdomus_kb.so: the knowledge base for C++ programs (foreign/include/domus/kb.hpp). It starts
# SWI-Prolog through libswipl and loads prolog/domus.pl, which loads domus_pl.so; it does not
# link domus_core (only the Prolog module does), so no core symbol exists twice in a process.
execute_process(COMMAND ${SWIPL_PROGRAM} --dump-runtime-variables
                OUTPUT_VARIABLE SWIPL_RUNTIME_VARIABLES)
string(REGEX MATCH "PLBASE=\"([^\"]*)\"" _ "${SWIPL_RUNTIME_VARIABLES}")
set(SWIPL_HOME "${CMAKE_MATCH_1}")
string(REGEX MATCH "PLLIBSWIPL=\"([^\"]*)\"" _ "${SWIPL_RUNTIME_VARIABLES}")
get_filename_component(SWIPL_LIBSWIPL_DIR "${CMAKE_MATCH_1}" DIRECTORY)
find_library(SWIPL_LIBRARY NAMES swipl HINTS ${SWIPL_LIBSWIPL_DIR} /usr/lib/x86_64-linux-gnu REQUIRED)
file(GLOB DOMUS_KB_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/foreign/src/kb/*.cpp)
add_library(domus_kb SHARED ${DOMUS_KB_SOURCES})
target_include_directories(domus_kb PUBLIC
  $<BUILD_INTERFACE:${CMAKE_SOURCE_DIR}/foreign/include> $<INSTALL_INTERFACE:include>)
target_include_directories(domus_kb SYSTEM PRIVATE ${SWIPL_INCLUDE_DIR})
target_link_libraries(domus_kb PRIVATE ${SWIPL_LIBRARY})
# kb.hpp is C++17 (std::variant, inline variables): programs linking domus::domus_kb get it
target_compile_features(domus_kb PUBLIC cxx_std_17)
target_compile_definitions(domus_kb PRIVATE
  DOMUS_KB_SOURCE_PROLOG_DIR="${CMAKE_SOURCE_DIR}/prolog"
  DOMUS_KB_BUILD_LIB_DIR="${CMAKE_BINARY_DIR}/lib"
  DOMUS_KB_INSTALL_PROLOG_DIR="${CMAKE_INSTALL_PREFIX}/prolog"
  DOMUS_KB_SWIPL_HOME="${SWIPL_HOME}")
set_target_properties(domus_kb PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
add_dependencies(domus_kb domus_pl)  # loaded at run time by prolog/domus.pl
add_library(domus::domus_kb ALIAS domus_kb)
target_link_libraries(domus PRIVATE domus_kb)
set_target_properties(domus PROPERTIES INSTALL_RPATH "\$ORIGIN/../lib")
target_compile_definitions(domus PRIVATE DOMUS_SWIPL_PROGRAM="${SWIPL_PROGRAM}"
  DOMUS_REPL_SAMPLE_CLOUD="${CMAKE_SOURCE_DIR}/data/pcl/office1.pcd")
# The planner example(s), built against domus::domus_kb as an installed library would be.
add_subdirectory(examples)
set_target_properties(put_glass PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# ---------------------------------------------------------------- tests and benchmarks
if(DOMUS_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(DOMUS_BUILD_BENCH AND NOT DOMUS_SANITIZE)
  add_subdirectory(bench)
endif()

# Installed as a SWI-Prolog pack lays itself out: prolog/domus.pl finds the foreign library in
# <prefix>/lib/<arch> (the Prolog flag `arch`), next to <prefix>/prolog.
execute_process(COMMAND ${SWIPL_PROGRAM} -q -g "current_prolog_flag(arch,A),write(A)" -t halt
                OUTPUT_VARIABLE SWIPL_ARCH OUTPUT_STRIP_TRAILING_WHITESPACE)
if(DOMUS_PACK_BUILD)
  # the pack is this source tree: the library goes to its lib/<arch>, and only it is built
  set_target_properties(domus domus_kb put_glass PROPERTIES EXCLUDE_FROM_ALL TRUE)
  install(TARGETS domus_pl LIBRARY DESTINATION ${CMAKE_SOURCE_DIR}/lib/${SWIPL_ARCH})
  return()
endif()
install(TARGETS domus RUNTIME DESTINATION bin)
# libdomus_kb for C++ programs: find_package(domus) (lib/cmake/domus) and pkg-config (domus.pc).
include(CMakePackageConfigHelpers)
set(DOMUS_INSTALL_PROLOG_DIR prolog)
install(TARGETS domus_kb EXPORT domusTargets LIBRARY DESTINATION lib)
install(FILES foreign/include/domus/kb.hpp DESTINATION include/domus)
install(EXPORT domusTargets NAMESPACE domus:: DESTINATION lib/cmake/domus)
configure_package_config_file(cmake/domusConfig.cmake.in ${CMAKE_BINARY_DIR}/domusConfig.cmake
  INSTALL_DESTINATION lib/cmake/domus PATH_VARS DOMUS_INSTALL_PROLOG_DIR)
write_basic_package_version_file(${CMAKE_BINARY_DIR}/domusConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
configure_file(cmake/domus.pc.in ${CMAKE_BINARY_DIR}/domus.pc @ONLY)
install(FILES ${CMAKE_BINARY_DIR}/domusConfig.cmake ${CMAKE_BINARY_DIR}/domusConfigVersion.cmake
  DESTINATION lib/cmake/domus)
install(FILES ${CMAKE_BINARY_DIR}/domus.pc DESTINATION lib/pkgconfig)
install(TARGETS domus_pl LIBRARY DESTINATION lib/${SWIPL_ARCH})
install(DIRECTORY prolog/ DESTINATION prolog)
# Found next to prolog/ by domus_kb.pl (the ontology) and domus_models.pl (the furniture models).
install(DIRECTORY ontology/ DESTINATION ontology)
install(DIRECTORY models/ DESTINATION models)
