cmake_minimum_required(VERSION 3.25)
project(modalkin VERSION 0.1.0 DESCRIPTION "Modal kinematics for multisection continuum arms" LANGUAGES CXX)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

option(MODALKIN_BUILD_TESTS "Build the GoogleTest suite" ${PROJECT_IS_TOP_LEVEL})
option(MODALKIN_BUILD_BENCHMARKS "Build the Google Benchmark suite" ${PROJECT_IS_TOP_LEVEL})
option(MODALKIN_BUILD_EXAMPLES "Build the example programs" ${PROJECT_IS_TOP_LEVEL})
# The tests whose job is numbers against independent references (brute-force Lagrangians, AutoDiff,
# every kind against every other, the IK suites): the sanitizers' build leaves them out, since the
# code they reach is reached by the other tests too; with the examples they were two fifths of its
# compile time (docs/contract.md).
option(MODALKIN_REFERENCE_TESTS "Build the tests that check results against independent references" ON)
option(MODALKIN_WERROR "Treat warnings as errors (CI)" OFF)
option(MODALKIN_WITH_NLOPT "Provide modalkin::nlopt, the NLopt pose solver" ON)
option(MODALKIN_NATIVE "Compile the benchmarks and examples for this machine's CPU (-march=native)" OFF)
option(MODALKIN_WITH_ARM_FILE "Provide modalkin::arm_file, arm description files (needs nlohmann-json)" ON)
option(MODALKIN_BUILD_PYTHON "Build the Python extension (pip install . sets it; needs nanobind)" OFF)
# The tests, the examples and the Python module link the shared heavy instantiations compiled once
# (instances/, docs/build_times.md) instead of compiling them in every unit; the release preset,
# whose examples are timed, keeps them header-only, as a user's build is.
option(MODALKIN_PRECOMPILED_INSTANCES "Compile the shared heavy instantiations once (instances/)" ON)
option(MODALKIN_PRECOMPILED_RUNTIME_ARMS "The tests' shared instantiations include the runtime-sized arms" ON)

# ccache as the compiler launcher where it is installed (scripts/setup.sh installs it; its cache is
# outside the clone), unless the caller chose a launcher.
option(MODALKIN_CCACHE "Compile through ccache when it is installed" ON)
if(PROJECT_IS_TOP_LEVEL AND MODALKIN_CCACHE AND NOT CMAKE_CXX_COMPILER_LAUNCHER)
  find_program(MODALKIN_CCACHE_PROGRAM ccache)
  if(MODALKIN_CCACHE_PROGRAM)
    set(CMAKE_CXX_COMPILER_LAUNCHER ${MODALKIN_CCACHE_PROGRAM})
  endif()
endif()

if(PROJECT_IS_TOP_LEVEL AND NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Threads REQUIRED)  # modalkin/batch/workers.hpp: the batch functions' threads

# The library: headers only, Eigen (and the platform's threads, for the batch functions) only.
add_library(modalkin INTERFACE)
add_library(modalkin::modalkin ALIAS modalkin)
target_include_directories(modalkin INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(modalkin INTERFACE Eigen3::Eigen Threads::Threads)
target_compile_features(modalkin INTERFACE cxx_std_17)

# The pose solver needs NLopt. Its C API is used: it reports roundoff-limited and the other stops as
# return codes, where the C++ wrapper throws, and the solver must stay noexcept.
if(MODALKIN_WITH_NLOPT)
  include(cmake/FindNLoptC.cmake)
  if(NOT MODALKIN_NLOPT_FOUND)
    message(FATAL_ERROR "modalkin: NLopt's C library was not found (Debian: apt-get install libnlopt-dev); "
                        "configure with -DMODALKIN_WITH_NLOPT=OFF to build without the pose solver")
  endif()
  add_library(modalkin_nlopt INTERFACE)
  add_library(modalkin::nlopt ALIAS modalkin_nlopt)
  set_target_properties(modalkin_nlopt PROPERTIES EXPORT_NAME nlopt)
  target_link_libraries(modalkin_nlopt INTERFACE modalkin modalkin::NLoptC)
endif()

# Arm files (modalkin/io/arm_file.hpp) need a JSON library; only this target does.
if(MODALKIN_WITH_ARM_FILE)
  find_package(nlohmann_json 3.9 QUIET)
  if(NOT nlohmann_json_FOUND)
    message(FATAL_ERROR "modalkin: nlohmann-json was not found (Debian: apt-get install nlohmann-json3-dev); "
                        "configure with -DMODALKIN_WITH_ARM_FILE=OFF to build without arm files")
  endif()
  add_library(modalkin_arm_file INTERFACE)
  add_library(modalkin::arm_file ALIAS modalkin_arm_file)
  set_target_properties(modalkin_arm_file PROPERTIES EXPORT_NAME arm_file)
  target_link_libraries(modalkin_arm_file INTERFACE modalkin nlohmann_json::nlohmann_json)
endif()

# Warnings for everything built here (not part of the exported targets).
add_library(modalkin_warnings INTERFACE)
target_compile_options(modalkin_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${MODALKIN_WERROR}>:-Werror>)
# What a controller build would use on its target; the benchmark report states it. GCC's unit-growth
# budget is raised so that the flattened kinematics inline into their callers in a unit that holds
# many arm types, as they do in a unit with one (docs/implementation_notes.md).
add_library(modalkin_native INTERFACE)
target_compile_options(modalkin_native INTERFACE $<$<CXX_COMPILER_ID:GNU>:--param=inline-unit-growth=80>)
if(MODALKIN_NATIVE)
  target_compile_options(modalkin_native INTERFACE -march=native)
endif()

install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
set(config_dir ${CMAKE_INSTALL_DATADIR}/modalkin/cmake)  # arch-independent, like the headers
# One export set per component, so that a consumer without NLopt can still load the core.
install(TARGETS modalkin EXPORT modalkinTargets)
install(EXPORT modalkinTargets NAMESPACE modalkin:: DESTINATION ${config_dir})
if(MODALKIN_WITH_NLOPT)
  install(TARGETS modalkin_nlopt EXPORT modalkinNLoptTargets)
  install(EXPORT modalkinNLoptTargets NAMESPACE modalkin:: DESTINATION ${config_dir})
endif()
if(MODALKIN_WITH_ARM_FILE)
  install(TARGETS modalkin_arm_file EXPORT modalkinArmFileTargets)
  install(EXPORT modalkinArmFileTargets NAMESPACE modalkin:: DESTINATION ${config_dir})
endif()
configure_package_config_file(cmake/modalkinConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/modalkinConfig.cmake
  INSTALL_DESTINATION ${config_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/modalkinConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/modalkinConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/modalkinConfigVersion.cmake
  cmake/FindNLoptC.cmake DESTINATION ${config_dir})

if(MODALKIN_PRECOMPILED_INSTANCES AND (MODALKIN_BUILD_TESTS OR MODALKIN_BUILD_EXAMPLES OR MODALKIN_BUILD_PYTHON))
  add_subdirectory(instances)
endif()
if(MODALKIN_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(MODALKIN_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
if(MODALKIN_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(MODALKIN_BUILD_PYTHON)
  if(NOT MODALKIN_WITH_NLOPT OR NOT MODALKIN_WITH_ARM_FILE)
    message(FATAL_ERROR "modalkin: the Python extension needs the pose solver and arm files "
                        "(MODALKIN_WITH_NLOPT=ON, MODALKIN_WITH_ARM_FILE=ON)")
  endif()
  add_subdirectory(python)
endif()
