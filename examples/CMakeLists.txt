# The paper's simulations as programs: each writes CSV into the folder it is given and checks its own
# result (exit code). `--short` runs a reduced version, as the tests do.
set(examples quickstart forward_motions tracking workspace resolved_rate msf_accuracy shape_conversion)
set(nlopt_examples orientation_tracking inspection whole_arm_manipulation error_accumulation figure19_frames
    tendon_arm)
if(NOT MODALKIN_WITH_NLOPT)
  set(nlopt_examples)
endif()
foreach(name IN LISTS examples nlopt_examples)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE modalkin::modalkin modalkin_warnings modalkin_native)
  if(name IN_LIST nlopt_examples)
    target_link_libraries(${name} PRIVATE modalkin::nlopt)
  endif()
  if(MODALKIN_BUILD_TESTS)
    add_test(NAME example_${name} COMMAND ${name} --short ${CMAKE_BINARY_DIR}/example_output)
    set_tests_properties(example_${name} PROPERTIES FIXTURES_SETUP example_output)
  endif()
endforeach()

if(MODALKIN_BUILD_TESTS)
  # The figures from the short runs: every PNG is written and is not blank.
  # Through tests/with_venv.py: skipped, with the reason, where no Python has matplotlib.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME example_figures
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/with_venv.py --needs matplotlib,numpy --
            ${CMAKE_CURRENT_SOURCE_DIR}/plot_figures.py ${CMAKE_BINARY_DIR}/example_output --check)
  set_tests_properties(example_figures PROPERTIES FIXTURES_REQUIRED example_output SKIP_RETURN_CODE 77)
endif()
