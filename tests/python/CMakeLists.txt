# The Python module's tests: one CTest entry per pytest file, run by the interpreter the module
# was built for. pytest exits 5 when it collects nothing, so an entry whose file holds no test
# fails. -p no:cacheprovider and PYTHONDONTWRITEBYTECODE: nothing is written into the source tree.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import numpy, pytest, matplotlib"
  RESULT_VARIABLE _balloon_pytest_missing OUTPUT_QUIET ERROR_QUIET)
if(_balloon_pytest_missing)
  message(STATUS "Python tests not registered: ${Python3_EXECUTABLE} lacks numpy, pytest or matplotlib "
                 "(apt-get install python3-numpy python3-pytest python3-matplotlib)")
  return()
endif()
file(GLOB BALLOON_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.py)
foreach(test_file ${BALLOON_PYTHON_TESTS})
  get_filename_component(name ${test_file} NAME_WE)
  add_test(NAME python.${name}
    COMMAND ${Python3_EXECUTABLE} -m pytest -p no:cacheprovider -q -rs --rootdir=${CMAKE_CURRENT_SOURCE_DIR} ${test_file})
  set_tests_properties(python.${name} PROPERTIES ENVIRONMENT
    "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg;BALLOON_CLI=$<TARGET_FILE:balloon>;BALLOON_SOURCE_DIR=${PROJECT_SOURCE_DIR};BALLOON_BUILD_DIR=${CMAKE_BINARY_DIR};BALLOON_CMAKE=${CMAKE_COMMAND};BALLOON_PYTHON_INSTALL_DIR=${BALLOON_PYTHON_INSTALL_DIR}")
endforeach()
