# The Python module (issue 16): balloon._balloon (pybind11) and the package python/balloon, for
# Debian's python3 (/usr/bin/python3, not whatever python3 is first on PATH).
#
# The build puts an importable package in ${CMAKE_BINARY_DIR}/python, so
#   PYTHONPATH=build/python /usr/bin/python3 -c 'import balloon'
# works without installing. `cmake --install` puts the package in BALLOON_PYTHON_INSTALL_DIR
# (component "python").

if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)  # Debian's, with python3-numpy and pybind11-dev
endif()
find_package(Python3 COMPONENTS Interpreter Development.Module)
if(Python3_FOUND)
  find_package(pybind11 2.10 CONFIG QUIET)
endif()
set(_balloon_python_default OFF)
if(Python3_FOUND AND pybind11_FOUND)
  set(_balloon_python_default ON)
endif()
option(BALLOON_BUILD_PYTHON "Build the Python module balloon (pybind11)" ${_balloon_python_default})
if(NOT BALLOON_BUILD_PYTHON)
  if(NOT Python3_FOUND)
    message(STATUS "Python module not built: no Python 3 interpreter with its development files "
                   "(apt-get install python3-dev; or pass -DPython3_EXECUTABLE=/usr/bin/python3)")
  elseif(NOT pybind11_FOUND)
    message(STATUS "Python module not built: pybind11 not found (apt-get install pybind11-dev)")
  else()
    message(STATUS "Python module not built: BALLOON_BUILD_PYTHON is OFF")
  endif()
  return()
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "BALLOON_BUILD_PYTHON is ON, but Python 3 development files (found: ${Python3_FOUND}) or "
                      "pybind11 (found: ${pybind11_FOUND}) are missing: apt-get install python3-dev pybind11-dev")
endif()
message(STATUS "Python module: for ${Python3_EXECUTABLE} (${Python3_VERSION}), pybind11 ${pybind11_VERSION}")

set(BALLOON_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/balloon)
# NO_EXTRAS: no link-time optimisation (the static libraries are not LTO objects) and no strip.
pybind11_add_module(balloon_python MODULE NO_EXTRAS module.cpp)
set_target_properties(balloon_python PROPERTIES
  OUTPUT_NAME _balloon
  LIBRARY_OUTPUT_DIRECTORY ${BALLOON_PYTHON_PACKAGE_DIR})
target_include_directories(balloon_python PRIVATE ${PROJECT_SOURCE_DIR}/src)
target_link_libraries(balloon_python PRIVATE balloon_io balloon_physics balloon_geometry balloon_core)
target_compile_options(balloon_python PRIVATE ${BALLOON_WARNINGS})

# The pure-Python part of the package, copied next to the module whenever it changes.
set(BALLOON_PYTHON_SOURCES ${PROJECT_SOURCE_DIR}/python/balloon/__init__.py)
set(_balloon_python_copies "")
foreach(source ${BALLOON_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${BALLOON_PYTHON_PACKAGE_DIR}/${name}
    COMMAND ${CMAKE_COMMAND} -E copy_if_different ${source} ${BALLOON_PYTHON_PACKAGE_DIR}/${name}
    DEPENDS ${source}
    COMMENT "Copying python/balloon/${name} into the build's package")
  list(APPEND _balloon_python_copies ${BALLOON_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(balloon_python_package ALL DEPENDS ${_balloon_python_copies})
add_dependencies(balloon_python balloon_python_package)

# Install: the module and the package's files only, into one directory that can be overridden.
# Debian's python3 reads <prefix>/lib/python3/dist-packages for the prefix /usr (not the multiarch
# lib/x86_64-linux-gnu), so that is the default; PYTHONPATH=<P>/lib/python3/dist-packages finds it
# under any other prefix P.
set(BALLOON_PYTHON_INSTALL_DIR "lib/python3/dist-packages/balloon" CACHE STRING
  "Where `cmake --install` puts the Python package balloon (relative to CMAKE_INSTALL_PREFIX, or absolute)")
if(BALLOON_INSTALL)
  install(TARGETS balloon_python LIBRARY DESTINATION ${BALLOON_PYTHON_INSTALL_DIR} COMPONENT python)
  install(FILES ${BALLOON_PYTHON_SOURCES} DESTINATION ${BALLOON_PYTHON_INSTALL_DIR} COMPONENT python)
endif()
