# Install modalkin into scratch prefixes, then configure, build and run consumers against them:
#  1. installed with NLopt, consumer asks for COMPONENTS nlopt and uses the pose solver;
#  2. the same install with NLopt hidden from the consumer (CMAKE_IGNORE_PATH): the core still loads;
#  3. the same, asking for COMPONENTS nlopt: configuring fails, naming the missing component;
#  4. installed with MODALKIN_WITH_NLOPT=OFF: the core loads, COMPONENTS nlopt fails saying so.
# NLOPT_DIRS: the directories that hold nlopt.h and libnlopt here.
file(REMOVE_RECURSE ${WORK_DIR})
function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed: ${ARGV}\n${out}\n${err}")
  endif()
endfunction()
function(install_modalkin name)
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR} -B ${WORK_DIR}/lib_${name} -G ${GENERATOR} -DMODALKIN_BUILD_TESTS=OFF
      -DMODALKIN_BUILD_BENCHMARKS=OFF -DMODALKIN_BUILD_EXAMPLES=OFF -DCMAKE_INSTALL_PREFIX=${WORK_DIR}/prefix_${name} ${ARGN})
  run(${CMAKE_COMMAND} --install ${WORK_DIR}/lib_${name})
endfunction()
function(consume name prefix)
  run(${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/app_${name} -G ${GENERATOR}
      -DCMAKE_PREFIX_PATH=${WORK_DIR}/${prefix} -DCMAKE_BUILD_TYPE=Release ${ARGN})
  run(${CMAKE_COMMAND} --build ${WORK_DIR}/app_${name})
  run(${WORK_DIR}/app_${name}/consumer)
  message(STATUS "consumer ${name} built and ran against ${prefix}")
endfunction()
function(expect_configure_failure name prefix expected)
  execute_process(COMMAND ${CMAKE_COMMAND} -S ${SOURCE_DIR}/tests/consumer -B ${WORK_DIR}/app_${name} -G ${GENERATOR}
                          -DCMAKE_PREFIX_PATH=${WORK_DIR}/${prefix} ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  string(FIND "${out}${err}" "${expected}" at)
  if(rc EQUAL 0 OR at EQUAL -1)
    message(FATAL_ERROR "consumer ${name}: expected a configure failure saying '${expected}', got rc ${rc}:\n${out}\n${err}")
  endif()
  message(STATUS "consumer ${name} failed to configure, as it should: '${expected}'")
endfunction()

string(REPLACE "," ";" hidden "${NLOPT_DIRS}")
install_modalkin(with_nlopt)
consume(pose_solver prefix_with_nlopt)
consume(core_without_nlopt prefix_with_nlopt -DWITH_POSE_SOLVER=OFF "-DCMAKE_IGNORE_PATH=${hidden}")
expect_configure_failure(asks_nlopt_without_it prefix_with_nlopt "NLopt's C library was not found"
                         "-DCMAKE_IGNORE_PATH=${hidden}")
install_modalkin(no_nlopt -DMODALKIN_WITH_NLOPT=OFF)
consume(core_of_no_nlopt_install prefix_no_nlopt -DWITH_POSE_SOLVER=OFF)
expect_configure_failure(asks_nlopt_of_no_nlopt_install prefix_no_nlopt "installed without it")
