# The Python package's compiled part, modalkin._modalkin (nanobind). pyproject.toml has scikit-build-core
# build it through the top-level project (`pip install .`); its pure-Python part is python/modalkin.
find_package(Python 3.10 REQUIRED COMPONENTS Interpreter Development.Module)
execute_process(COMMAND "${Python_EXECUTABLE}" -m nanobind --cmake_dir
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE nanobind_ROOT RESULT_VARIABLE nanobind_missing)
if(nanobind_missing)
  message(FATAL_ERROR "modalkin: MODALKIN_BUILD_PYTHON needs nanobind in ${Python_EXECUTABLE} "
                      "(pip install -r python/requirements-build.txt, or pip install . which brings it)")
endif()
# The nanobind of this configure's Python: a build isolation's nanobind lives in a temporary folder that a
# later build of the same tree (scripts/setup.sh's incremental ones) no longer has.
unset(nanobind_DIR CACHE)
find_package(nanobind CONFIG REQUIRED PATHS ${nanobind_ROOT} NO_DEFAULT_PATH)

# python/src is laid out by layer as include/modalkin is. Each section kind's arms (arm/kinds/, every
# model) and dynamics (dynamics/kinds/) are a unit of their own, so that they compile in parallel; the
# runtime-sized arms on the exact model and msf11 come compiled from modalkin_instances_runtime
# (instances/), which the tests share.
nanobind_add_module(_modalkin NOMINSIZE NB_SUPPRESS_WARNINGS
  src/module.cpp
  src/core/arrays.cpp src/core/thread_pool.cpp src/core/model_list.cpp src/core/bind_types.cpp
  src/arm/bind_arm.cpp src/arm/bind_geometry.cpp
  src/arm/kinds/extensors.cpp src/arm/kinds/extensible_bending.cpp src/arm/kinds/inextensible_bending.cpp
  src/arm/kinds/tendon_pairs.cpp src/arm/kinds/routed_tendon_pairs.cpp src/arm/kinds/segmented_extensors.cpp
  src/ik/bind_solvers.cpp
  src/dynamics/bind_dynamics.cpp
  src/dynamics/kinds/extensors.cpp src/dynamics/kinds/extensible_bending.cpp src/dynamics/kinds/inextensible_bending.cpp
  src/dynamics/kinds/tendon_pairs.cpp src/dynamics/kinds/segmented_extensors.cpp
  src/sensing/bind_sensing.cpp
  src/calibration/bind_calibration.cpp src/calibration/calibrate_kinds.cpp
  src/io/bind_arm_file.cpp)
target_include_directories(_modalkin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src)
if(TARGET modalkin_instances_runtime)
  target_link_libraries(_modalkin PRIVATE modalkin_instances_runtime)
endif()
# numpy's C headers for arrays.cpp alone (numpy arrays in and out without the buffer protocol): the numpy
# of this configure's Python, as for nanobind (pyproject.toml's build requirements have it).
execute_process(COMMAND "${Python_EXECUTABLE}" -c "import numpy; print(numpy.get_include())"
                OUTPUT_STRIP_TRAILING_WHITESPACE OUTPUT_VARIABLE numpy_include RESULT_VARIABLE numpy_missing)
if(numpy_missing)
  message(FATAL_ERROR "modalkin: MODALKIN_BUILD_PYTHON needs numpy in ${Python_EXECUTABLE} "
                      "(pip install . brings it; scripts/requirements-figures.txt pins it)")
endif()
set_source_files_properties(src/core/arrays.cpp PROPERTIES INCLUDE_DIRECTORIES "${numpy_include}")
target_link_libraries(_modalkin PRIVATE modalkin::nlopt modalkin::arm_file modalkin_warnings modalkin_native)  # native: MODALKIN_NATIVE
target_compile_features(_modalkin PRIVATE cxx_std_17)

# The type stubs, generated from the built module (so they cannot drift from it), and py.typed. The
# module is built into a copy of the package, so that stubgen imports it as modalkin._modalkin.
set(package_dir ${CMAKE_CURRENT_BINARY_DIR}/package)
set_target_properties(_modalkin PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${package_dir}/modalkin)
configure_file(modalkin/__init__.py ${package_dir}/modalkin/__init__.py COPYONLY)
nanobind_add_stub(_modalkin_stub MODULE modalkin._modalkin OUTPUT _modalkin.pyi MARKER_FILE py.typed
                  PYTHON_PATH ${package_dir} DEPENDS _modalkin)

# The sources' fingerprint (modalkin._build.SOURCE_HASH): the tests refuse a module built from others.
file(GLOB_RECURSE fingerprint_sources CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/include/*.hpp
     ${PROJECT_SOURCE_DIR}/instances/* ${CMAKE_CURRENT_SOURCE_DIR}/src/* ${CMAKE_CURRENT_SOURCE_DIR}/modalkin/*.py)
add_custom_command(OUTPUT ${package_dir}/modalkin/_build.py
  COMMAND ${CMAKE_COMMAND} -DROOT=${PROJECT_SOURCE_DIR} -DOUTPUT=${package_dir}/modalkin/_build.py
          -P ${CMAKE_CURRENT_SOURCE_DIR}/fingerprint.cmake
  DEPENDS ${fingerprint_sources} ${CMAKE_CURRENT_SOURCE_DIR}/CMakeLists.txt ${CMAKE_CURRENT_SOURCE_DIR}/fingerprint.cmake
  COMMENT "modalkin: the sources' fingerprint")
add_custom_target(_modalkin_fingerprint ALL DEPENDS ${package_dir}/modalkin/_build.py)

install(TARGETS _modalkin LIBRARY DESTINATION modalkin COMPONENT python)
install(FILES ${PROJECT_SOURCE_DIR}/arms/paper_prototype.json ${PROJECT_SOURCE_DIR}/arms/ceiling_tendon_arm.json DESTINATION modalkin/arms COMPONENT python)
install(FILES ${package_dir}/modalkin/_build.py DESTINATION modalkin COMPONENT python)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/_modalkin.pyi ${CMAKE_CURRENT_BINARY_DIR}/py.typed DESTINATION modalkin COMPONENT python)
