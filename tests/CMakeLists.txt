find_package(GTest REQUIRED)
include(GoogleTest)

# The shared heavy instantiations, compiled once (instances/), where the build has them.
function(modalkin_link_instances target)
  if(TARGET modalkin_instances)
    target_link_libraries(${target} PRIVATE modalkin_instances)
  endif()
endfunction()

# One binary per concept, each test listed by name in ctest and labelled with its layer (LABEL; `ctest
# -L dynamics` runs one layer's: docs/build_times.md lists them). HEADER_ONLY: compiled as a user's
# unit, without the shared instantiations (the allocation tests configure Eigen before anything
# includes it, so they compile every function they count themselves).
function(modalkin_test name)
  cmake_parse_arguments(PARSE_ARGV 1 arg "HEADER_ONLY" "LABEL" "")
  if(NOT arg_LABEL)
    message(FATAL_ERROR "modalkin_test(${name}): no LABEL")
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE modalkin::modalkin modalkin_warnings GTest::gtest_main ${arg_UNPARSED_ARGUMENTS})
  if(NOT arg_HEADER_ONLY)
    modalkin_link_instances(${name})
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${arg_LABEL})
endfunction()

modalkin_test(test_section_models LABEL models)
modalkin_test(test_arm LABEL arm)
modalkin_test(test_msf LABEL models)
modalkin_test(test_euler_zxz LABEL shape)
modalkin_test(test_jacobian LABEL kinematics)
modalkin_test(test_ik_position LABEL ik)
modalkin_test(test_continuity LABEL kinematics)
modalkin_test(test_no_allocation HEADER_ONLY LABEL contract)
modalkin_test(test_no_allocation_kinds HEADER_ONLY LABEL contract)
modalkin_test(test_no_allocation_dynamics HEADER_ONLY LABEL contract)
modalkin_test(test_batch LABEL batch)
modalkin_test(test_dynamics_physics LABEL dynamics)
modalkin_test(test_integrators LABEL dynamics)
modalkin_test(test_limit_impacts LABEL dynamics)
modalkin_test(test_tendon_drive LABEL dynamics)
modalkin_test(test_shape_sensing LABEL sensing)
modalkin_test(test_calibration LABEL calibration)
if(MODALKIN_WITH_ARM_FILE)
  modalkin_test(test_arm_file modalkin::arm_file LABEL io)
  target_compile_definitions(test_arm_file PRIVATE MODALKIN_ARMS_DIR="${PROJECT_SOURCE_DIR}/arms")
  # docs/arm_file.md's C++ program, built and run (a user's unit) on the page's own schema example.
  file(READ ${PROJECT_SOURCE_DIR}/docs/arm_file.md arm_file_page)
  string(REGEX MATCH "<!-- arm-file-example:begin -->\n```cpp\n(.*)```\n<!-- arm-file-example:end -->" _
               "${arm_file_page}")
  set(arm_file_program "${CMAKE_MATCH_1}")
  string(REGEX MATCH "## The schema, version 1\n\n```json\n([^`]*)```" _ "${arm_file_page}")
  if(NOT arm_file_program OR NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "docs/arm_file.md: no program between the arm-file-example markers, or no schema example")
  endif()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/arm_file_example.cpp "${arm_file_program}")
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/arm_file_example_files)
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/arm_file_example_files/my_arm.json "${CMAKE_MATCH_1}")
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/arm_file.md)
  add_executable(arm_file_example ${CMAKE_CURRENT_BINARY_DIR}/arm_file_example.cpp)
  target_link_libraries(arm_file_example PRIVATE modalkin::arm_file modalkin_warnings)
  add_test(NAME arm_file_example COMMAND arm_file_example WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/arm_file_example_files)
  set_tests_properties(arm_file_example PROPERTIES LABELS docs)
endif()
if(MODALKIN_REFERENCE_TESTS)  # CMakeLists.txt says why the sanitizers' build leaves these out
  modalkin_test(test_section_kinds LABEL kinds)
  modalkin_test(test_dynamics LABEL dynamics)
  modalkin_test(test_dynamics_derivatives LABEL dynamics)
  modalkin_test(test_dynamics_outside LABEL dynamics)
  if(MODALKIN_WITH_NLOPT)
    modalkin_test(test_statics modalkin::nlopt LABEL dynamics)
  endif()
endif()
# The batch kernels again, compiled for this CPU (its widest registers: AVX2, AVX-512), whatever the
# preset targets; the portable test_batch runs every lane width on baseline registers.
include(CheckCXXCompilerFlag)
check_cxx_compiler_flag(-march=native MODALKIN_CXX_HAS_MARCH_NATIVE)
# Not in the sanitizers' build: it would sanitize the same code as test_batch at twice its compile time.
string(FIND "${CMAKE_CXX_FLAGS}" "-fsanitize" MODALKIN_SANITIZER_FLAGS_AT)
if(MODALKIN_CXX_HAS_MARCH_NATIVE AND NOT MODALKIN_NATIVE AND MODALKIN_SANITIZER_FLAGS_AT EQUAL -1)
  add_executable(test_batch_native test_batch.cpp)
  target_link_libraries(test_batch_native PRIVATE modalkin::modalkin modalkin_warnings GTest::gtest_main)
  # GCC 12 warns inside its own avx512fintrin.h (__Y uninitialised, reached through Eigen): a false
  # positive that -Werror would make fatal.
  target_compile_options(test_batch_native PRIVATE -march=native -Wno-uninitialized -Wno-maybe-uninitialized)
  gtest_discover_tests(test_batch_native TEST_PREFIX native. DISCOVERY_TIMEOUT 60 PROPERTIES LABELS batch)
endif()

# The README's usage example, extracted at configure time, built and run.
file(READ ${PROJECT_SOURCE_DIR}/README.md readme)
file(READ ${PROJECT_SOURCE_DIR}/docs/your_arm.md your_arm)
string(REGEX MATCH "<!-- readme-example:begin -->\n```cpp\n(.*)```\n<!-- readme-example:end -->" _ "${readme}")
if(NOT CMAKE_MATCH_1)
  message(FATAL_ERROR "README.md: no usage example between the readme-example markers")
endif()
file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp "${CMAKE_MATCH_1}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/README.md
             ${PROJECT_SOURCE_DIR}/docs/your_arm.md)
add_executable(readme_example ${CMAKE_CURRENT_BINARY_DIR}/readme_example.cpp)
target_link_libraries(readme_example PRIVATE modalkin::modalkin modalkin_warnings)
add_test(NAME readme_example COMMAND readme_example)
set_tests_properties(readme_example PROPERTIES LABELS docs)
if(MODALKIN_WITH_NLOPT)
  # docs/your_arm.md's example, likewise (it uses the pose solver).
  string(REGEX MATCH "<!-- readme-custom-arm:begin -->\n```cpp\n(.*)```\n<!-- readme-custom-arm:end -->" _ "${your_arm}")
  if(NOT CMAKE_MATCH_1)
    message(FATAL_ERROR "docs/your_arm.md: no example between the readme-custom-arm markers")
  endif()
  file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/readme_custom_arm.cpp "${CMAKE_MATCH_1}")
  add_executable(readme_custom_arm ${CMAKE_CURRENT_BINARY_DIR}/readme_custom_arm.cpp)
  target_link_libraries(readme_custom_arm PRIVATE modalkin::nlopt modalkin_warnings)
  add_test(NAME readme_custom_arm COMMAND readme_custom_arm)
  set_tests_properties(readme_custom_arm PROPERTIES LABELS docs)
  modalkin_test(test_ik_pose modalkin::nlopt LABEL ik)
  modalkin_test(test_contract modalkin::nlopt LABEL contract)
  modalkin_test(test_custom_arm modalkin::nlopt LABEL arm)
  modalkin_test(test_paper_results modalkin::nlopt LABEL paper)
  target_include_directories(test_paper_results PRIVATE ${PROJECT_SOURCE_DIR}/examples/paper)  # the Figure 19 study
  modalkin_test(test_property modalkin::nlopt LABEL kinematics)
  modalkin_test(test_kind_ik modalkin::nlopt LABEL ik)
  modalkin_test(test_least_effort modalkin::nlopt LABEL ik)
  modalkin_test(test_routed_limits modalkin::nlopt LABEL ik)
  if(MODALKIN_BUILD_EXAMPLES)  # with the examples, which the sanitizers' preset leaves out
    # The C++ fragments of docs/, compiled and run (test_docs_fragments.cpp gives them the names their
    # pages' prose defines); a fragment's #include lines are the test file's.
    foreach(page batch calibration dynamics kinds_and_models sensing)
      file(READ ${PROJECT_SOURCE_DIR}/docs/${page}.md text)
      string(REGEX MATCH "```cpp\n([^`]*)```" _ "${text}")
      if(NOT CMAKE_MATCH_1)
        message(FATAL_ERROR "docs/${page}.md: no cpp block")
      endif()
      string(REGEX REPLACE "#include [^\n]*\n" "" fragment "${CMAKE_MATCH_1}")
      file(WRITE ${CMAKE_CURRENT_BINARY_DIR}/docs_fragments/${page}.inc "${fragment}")
      set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/docs/${page}.md)
    endforeach()
    modalkin_test(test_docs_fragments modalkin::nlopt LABEL docs)
    target_include_directories(test_docs_fragments PRIVATE ${CMAKE_CURRENT_BINARY_DIR})
    # The fragments name fields as statements (c.status;): no effect, and meant so.
    target_compile_options(test_docs_fragments PRIVATE -Wno-unused-value -Wno-unused-variable)
  endif()
  modalkin_test(test_ik_certainty modalkin::nlopt LABEL ik)
  # Cold-start IK on the seeded suites of every kind (bench/ik_suites.cpp, the report's table): every
  # target reached, none called unreachable; the pose solver's wall-time budget lifted so that the
  # counts do not depend on the machine's load.
  if(MODALKIN_REFERENCE_TESTS)
    add_executable(ik_suites_check ${PROJECT_SOURCE_DIR}/bench/ik_suites.cpp)
    target_include_directories(ik_suites_check PRIVATE ${PROJECT_SOURCE_DIR}/bench)
    target_link_libraries(ik_suites_check PRIVATE modalkin::nlopt modalkin_warnings)
    modalkin_link_instances(ik_suites_check)
    add_test(NAME ik_suites COMMAND ik_suites_check --targets 1000 --untimed --no-budget)
    set_tests_properties(ik_suites PROPERTIES LABELS ik)
  endif()
  find_package(Threads REQUIRED)
  modalkin_test(test_threads modalkin::nlopt Threads::Threads LABEL batch)
  modalkin_test(test_python_arm_allocation HEADER_ONLY modalkin::nlopt Threads::Threads LABEL contract)  # the Python arm's C++ side
  target_include_directories(test_python_arm_allocation PRIVATE ${PROJECT_SOURCE_DIR}/python/src)
endif()

# The Python-based tests run through with_venv.py: the set-up's .venv when it has what they import,
# else skipped with the reason printed (exit code 77).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
set(MODALKIN_WITH_VENV ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/tests/with_venv.py CACHE INTERNAL "")

# The generated headers are what the generator writes today (the pinned SymPy).
add_test(NAME codegen_in_sync COMMAND ${MODALKIN_WITH_VENV} --needs sympy,mpmath --
                                      ${PROJECT_SOURCE_DIR}/codegen/generate.py --check)
set_tests_properties(codegen_in_sync PROPERTIES SKIP_RETURN_CODE 77 LABELS models)

# The layers of include/modalkin: no include arrow from a lower layer to a higher one, no header over
# 250 lines outside generated/, docs/architecture.md current (scripts/include_graph.py).
add_test(NAME include_layers COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/scripts/include_graph.py --check)
set_tests_properties(include_layers PROPERTIES LABELS style)
# The sources follow .clang-format.
add_test(NAME clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check_format.sh)
set_tests_properties(clang_format PROPERTIES LABELS style)

# The Python package (pip install ., which the set-up runs) against its own tests and against the C++
# results of python_reference. Not in the sanitizers' build, which runs no Python test (its preset
# leaves them out): python_reference would be compiled there for nothing.
if(MODALKIN_WITH_NLOPT AND MODALKIN_SANITIZER_FLAGS_AT EQUAL -1)
  add_executable(python_reference python_reference.cpp)
  target_link_libraries(python_reference PRIVATE modalkin::nlopt modalkin_warnings)
  modalkin_link_instances(python_reference)
  add_test(NAME python_package COMMAND ${MODALKIN_WITH_VENV} --needs modalkin,pytest,numpy --
                                       -m pytest -q -rs -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests
                                       --ignore=${PROJECT_SOURCE_DIR}/python/tests/test_viewer.py)
  set_tests_properties(python_package PROPERTIES SKIP_RETURN_CODE 77 LABELS python
                       ENVIRONMENT "MODALKIN_CPP_REFERENCE=$<TARGET_FILE:python_reference>")
endif()
# The viewer in headless Chromium, alone on the machine: its page is held to answering a typed force
# within 100 ms, which a software-rendered page sharing two cores with other tests cannot promise.
add_test(NAME python_viewer COMMAND ${MODALKIN_WITH_VENV} --needs modalkin,pytest,numpy,viser --
                                    -m pytest -q -rs -p no:cacheprovider ${PROJECT_SOURCE_DIR}/python/tests/test_viewer.py)
set_tests_properties(python_viewer PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE LABELS "python;viewer")

# A consumer project builds against the installed package with find_package(modalkin CONFIG REQUIRED).
# With and without the nlopt component (check_install.cmake says which cases).
if(MODALKIN_WITH_NLOPT)
  get_filename_component(nlopt_library_dir ${MODALKIN_NLOPT_LIBRARY} DIRECTORY)
  add_test(NAME install_and_find_package
    COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${PROJECT_SOURCE_DIR} -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/consumer_check
            -DGENERATOR=${CMAKE_GENERATOR} "-DNLOPT_DIRS=${MODALKIN_NLOPT_INCLUDE_DIR},${nlopt_library_dir}"
            -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/check_install.cmake)
  set_tests_properties(install_and_find_package PROPERTIES LABELS install)
endif()
