# The paper's simulations as programs (scripts/reproduce.sh runs them in full, plot_figures.py draws
# their figures).
foreach(name forward_motions tracking workspace msf_accuracy)
  modalkin_example(${name})
endforeach()
if(MODALKIN_WITH_NLOPT)
  foreach(name orientation_tracking inspection whole_arm_manipulation error_accumulation figure19_frames)
    modalkin_example(${name} modalkin::nlopt)
  endforeach()
endif()

if(MODALKIN_BUILD_TESTS)
  # The figures from the short runs: every PNG is written and is not blank.
  # Through tests/with_venv.py: skipped, with the reason, where no Python has matplotlib.
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  add_test(NAME example_figures
    COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/with_venv.py --needs matplotlib,numpy --
            ${CMAKE_CURRENT_SOURCE_DIR}/plot_figures.py ${CMAKE_BINARY_DIR}/example_output --check)
  set_tests_properties(example_figures PROPERTIES FIXTURES_REQUIRED example_output SKIP_RETURN_CODE 77 LABELS examples)
endif()
