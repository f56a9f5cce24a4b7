# The Python module flexdyn (docs/python.md): the extension flexdyn._flexdyn (pybind11) and the
# pure-Python files of python/flexdyn/, assembled into ${CMAKE_BINARY_DIR}/python/flexdyn so that
# PYTHONPATH=build/python imports the whole package; its pytest files run as ctest tests.

option(FLEXDYN_BUILD_PYTHON "Build the Python module flexdyn (pybind11-dev, for /usr/bin/python3)"
       ON)
if(NOT FLEXDYN_BUILD_PYTHON)
  message(STATUS "FLEXDYN_BUILD_PYTHON is OFF: the Python module and its tests are skipped")
  return()
endif()
if(FLEXDYN_SANITIZE)
  # An extension built with the sanitizers cannot load into an interpreter built without them.
  message(STATUS "FLEXDYN_SANITIZE: the Python module and its tests are skipped")
  return()
endif()

# Debian's Python, whose packages (numpy, pytest, pandas, dask) the module and its tests use,
# unless the user names another interpreter.
if(NOT DEFINED Python_EXECUTABLE AND NOT DEFINED PYTHON_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The Python the module is built for")
endif()
set(PYBIND11_FINDPYTHON ON)
find_package(pybind11 CONFIG QUIET)
if(NOT pybind11_FOUND)
  message(FATAL_ERROR "pybind11 not found: install pybind11-dev and python3-dev "
                      "(tools/setup.sh does), or configure with -DFLEXDYN_BUILD_PYTHON=OFF")
endif()

set(FLEXDYN_PYTHON_PACKAGE_DIR ${CMAKE_BINARY_DIR}/python/flexdyn)

file(GLOB FLEXDYN_PYTHON_BINDINGS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
pybind11_add_module(_flexdyn ${FLEXDYN_PYTHON_BINDINGS})
target_link_libraries(_flexdyn PRIVATE flexdyn_app_lib flexdyn_warnings)
set_target_properties(_flexdyn PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${FLEXDYN_PYTHON_PACKAGE_DIR})

# The pure-Python files, copied beside the extension whenever they change.
file(GLOB FLEXDYN_PYTHON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/flexdyn/*.py)
set(copied)
foreach(source ${FLEXDYN_PYTHON_SOURCES})
  get_filename_component(name ${source} NAME)
  add_custom_command(OUTPUT ${FLEXDYN_PYTHON_PACKAGE_DIR}/${name}
                     COMMAND ${CMAKE_COMMAND} -E copy ${source} ${FLEXDYN_PYTHON_PACKAGE_DIR}/${name}
                     DEPENDS ${source}
                     COMMENT "Copying python/flexdyn/${name}")
  list(APPEND copied ${FLEXDYN_PYTHON_PACKAGE_DIR}/${name})
endforeach()
add_custom_target(flexdyn_python_files ALL DEPENDS ${copied})
add_dependencies(_flexdyn flexdyn_python_files)

include(GNUInstallDirs)
set(FLEXDYN_PYTHON_INSTALL_DIR "${CMAKE_INSTALL_LIBDIR}/python3/dist-packages"
    CACHE STRING "Where `cmake --install` puts the package flexdyn (relative: to the prefix)")
install(TARGETS _flexdyn LIBRARY DESTINATION ${FLEXDYN_PYTHON_INSTALL_DIR}/flexdyn
        COMPONENT python)
install(FILES ${FLEXDYN_PYTHON_SOURCES} DESTINATION ${FLEXDYN_PYTHON_INSTALL_DIR}/flexdyn
        COMPONENT python)

# One test per python/tests/test_*.py, run by pytest on the built package. Nothing is written
# into the source tree: no bytecode, no pytest cache; the tests write only into tmp_path.
if(FLEXDYN_BUILD_TESTS)
  enable_testing()
  file(GLOB FLEXDYN_PYTHON_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(test_file ${FLEXDYN_PYTHON_TESTS})
    get_filename_component(name ${test_file} NAME_WE)
    string(REGEX REPLACE "^test_" "" name ${name})
    add_test(NAME python.${name}
             COMMAND ${Python_EXECUTABLE} -m pytest -q -p no:cacheprovider ${test_file}
             WORKING_DIRECTORY ${CMAKE_BINARY_DIR})
    set_tests_properties(python.${name} PROPERTIES
      LABELS python
      TIMEOUT 300
      ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;FLEXDYN_BUILD_DIR=${CMAKE_BINARY_DIR};FLEXDYN_SOURCE_DIR=${PROJECT_SOURCE_DIR};FLEXDYN_BINARY=$<TARGET_FILE:flexdyn>")
  endforeach()
endif()
