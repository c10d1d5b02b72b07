# Tutorials: each program writes CSV into the folder it is given and checks its own result (exit
# code); `--short` runs a reduced version, as the tests do. The paper's reproduction is in paper/.
function(modalkin_example name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/examples)
  target_link_libraries(${name} PRIVATE modalkin::modalkin modalkin_warnings modalkin_native ${ARGN})
  if(TARGET modalkin_instances)  # the shared instantiations (instances/), not in the timed release build
    target_link_libraries(${name} PRIVATE modalkin_instances)
  endif()
  if(MODALKIN_BUILD_TESTS)
    add_test(NAME example_${name} COMMAND ${name} --short ${CMAKE_BINARY_DIR}/example_output)
    set_tests_properties(example_${name} PROPERTIES FIXTURES_SETUP example_output LABELS examples)
  endif()
endfunction()

foreach(name quickstart resolved_rate shape_conversion batch dynamics cantilever)
  modalkin_example(${name})
endforeach()
if(MODALKIN_WITH_NLOPT)
  modalkin_example(tendon_arm modalkin::nlopt)
endif()

add_subdirectory(paper)
