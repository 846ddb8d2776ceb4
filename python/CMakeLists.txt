# The Python module `mop` (pybind11 + numpy): built when pybind11 and Debian's python3 are found.
# Build tree: PYTHONPATH=<build>/python; installed to MOP_PYTHON_INSTALL_DIR.
if(NOT DEFINED Python_EXECUTABLE AND EXISTS /usr/bin/python3)
  # Debian's interpreter (with python3-numpy, python3-pytest), not a pyenv one earlier on PATH.
  set(Python_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python 3 COMPONENTS Interpreter Development.Module)
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT Python_FOUND OR NOT pybind11_FOUND)
  message(STATUS "mop: Python module not built (pybind11 or Python development files missing; "
                 "scripts/setup.sh installs python3-pybind11)")
  return()
endif()
message(STATUS "mop: Python module for ${Python_EXECUTABLE} (pybind11 ${pybind11_VERSION})")

set(MOP_PYTHON_DIR ${CMAKE_CURRENT_BINARY_DIR}/mop)
pybind11_add_module(mop_python MODULE NO_EXTRAS  # no LTO (pybind11 default): a shorter link
  src/module.cpp src/convert.cpp src/bind_io.cpp src/bind_scene.cpp src/bind_features.cpp
  src/bind_classify.cpp src/bind_segment.cpp src/bind_active.cpp src/bind_sim.cpp)
set_target_properties(mop_python PROPERTIES OUTPUT_NAME _mop
  LIBRARY_OUTPUT_DIRECTORY ${MOP_PYTHON_DIR})
target_link_libraries(mop_python PRIVATE mop::io mop::scene mop::features mop::classify
  mop::segment mop::active mop::sim mop::fusion)
mop_strict_warnings(mop_python)
# libsvm: the shared library, first among the module's DT_NEEDED entries, so that the dynamic
# linker finds its svm_* before the older copy libpcl_ml.so exports (src/learn/CMakeLists.txt).
set_target_properties(mop_python PROPERTIES MOP_LIBSVM_SHARED ON)
target_link_options(mop_python BEFORE PRIVATE -Wl,--no-as-needed ${LIBSVM_SHARED_LIBRARY}
                    -Wl,--as-needed)

# The pure-Python part of the package, next to the extension.
file(GLOB MOP_PY_FILES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mop/*.py)
foreach(f IN LISTS MOP_PY_FILES)
  get_filename_component(n ${f} NAME)
  configure_file(${f} ${MOP_PYTHON_DIR}/${n} COPYONLY)
endforeach()

set(MOP_PYTHON_INSTALL_DIR
  "${CMAKE_INSTALL_LIBDIR}/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages"
  CACHE STRING "where `cmake --install` puts the Python package mop (relative to the prefix)")
install(TARGETS mop_python LIBRARY DESTINATION ${MOP_PYTHON_INSTALL_DIR}/mop)
install(FILES ${MOP_PY_FILES} DESTINATION ${MOP_PYTHON_INSTALL_DIR}/mop)

if(MOP_BUILD_TESTS)
  execute_process(COMMAND ${Python_EXECUTABLE} -c "import pytest, numpy"
                  RESULT_VARIABLE _mop_pytest OUTPUT_QUIET ERROR_QUIET)
  if(_mop_pytest EQUAL 0)
    add_test(NAME python.pytest
      COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests)
    mop_test_timeout(_mop_timeout_900 900)
    set_tests_properties(python.pytest PROPERTIES
      ENVIRONMENT "${MOP_SANITIZER_PRELOAD};PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR};MOP_SHARED_DIR=${PROJECT_SOURCE_DIR}/../shared;MOP_CLI=$<TARGET_FILE:mop>;MOP_TEST_TMP=${PROJECT_BINARY_DIR}/test_tmp"
      TIMEOUT ${_mop_timeout_900})
    # The example of docs/python.md, small: trains on simulated scenes, labels real clouds.
    add_test(NAME python.example
      COMMAND ${Python_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/train_sim_label_real.py
              --data ${PROJECT_SOURCE_DIR}/../shared/data --out ${PROJECT_BINARY_DIR}/test_tmp/py-example
              --scenes 3)
    mop_test_timeout(_mop_timeout_600 600)
    set_tests_properties(python.example PROPERTIES
      ENVIRONMENT "${MOP_SANITIZER_PRELOAD};PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}"
      PASS_REGULAR_EXPRESSION "real candidates labelled right: [0-9]+ of [0-9]+"
      SKIP_RETURN_CODE 77 TIMEOUT ${_mop_timeout_600})
  else()
    message(STATUS "mop: Python tests not registered (python3-pytest or numpy missing)")
  endif()
endif()
