# The heavy instantiations that many units share, compiled once (modalkin_instances.hpp says which).
# modalkin_instances_runtime: runtime-sized arms of every kind on the exact model and msf11 (the tests,
# the examples and the Python module share them); modalkin_instances: the fixed-size arms the tests
# use, and those. Linking either sets MODALKIN_PRECOMPILED and force-includes the extern declarations
# into every unit of the target that links it, so no source changes. Not installed: the installed
# package is the header-only library (docs/build_times.md has what this saves).
# Built only where a target links them (EXCLUDE_FROM_ALL): the Python module's build does not need the
# tests' fixed-size arms.
function(modalkin_instance_library name)
  add_library(${name} STATIC EXCLUDE_FROM_ALL ${ARGN})
  target_include_directories(${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(${name} PUBLIC MODALKIN_PRECOMPILED)
  target_compile_options(${name} INTERFACE "SHELL:-include ${CMAKE_CURRENT_SOURCE_DIR}/modalkin_instances.hpp")
  target_link_libraries(${name} PUBLIC modalkin::modalkin PRIVATE modalkin_warnings modalkin_native)
  if(MODALKIN_WITH_NLOPT)
    target_compile_definitions(${name} PUBLIC MODALKIN_INSTANCES_WITH_NLOPT)
    target_link_libraries(${name} PUBLIC modalkin::nlopt)
  endif()
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE ON)  # the Python module links it
endfunction()

modalkin_instance_library(modalkin_instances_runtime
  runtime_extensors.cpp runtime_extensible_bending.cpp runtime_inextensible_bending.cpp
  runtime_tendon_pairs.cpp runtime_segmented_extensors.cpp)
target_compile_definitions(modalkin_instances_runtime PUBLIC MODALKIN_INSTANCES_RUNTIME)
modalkin_instance_library(modalkin_instances prototype.cpp small_arms.cpp)
target_compile_definitions(modalkin_instances PUBLIC MODALKIN_INSTANCES_FIXED)
# The sanitizers' build leaves the runtime arms out (MODALKIN_PRECOMPILED_RUNTIME_ARMS=OFF in its
# preset): instrumented, their five units cost more than the few sanitized units sharing them saved
# (docs/build_times.md).
if(MODALKIN_PRECOMPILED_RUNTIME_ARMS)
  target_link_libraries(modalkin_instances PUBLIC modalkin_instances_runtime)
endif()
