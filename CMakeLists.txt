cmake_minimum_required(VERSION 3.20)
project(flexdyn VERSION 0.1.0 LANGUAGES CXX)

# Release by default: the solver is numerically heavy and tests run verification cases.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# The libraries also go into the Python extension module (python/), a shared object.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(FLEXDYN_BUILD_TESTS "Build the test suite" ON)
option(FLEXDYN_BUILD_BENCH "Build the Google Benchmark programs in bench/" ON)
option(FLEXDYN_BUILD_FUZZ "Build the libFuzzer target for the model reader (needs clang)" OFF)
option(FLEXDYN_SANITIZE "Build with address and undefined-behaviour sanitizers (the CI job)" OFF)

add_library(flexdyn_warnings INTERFACE)
target_compile_options(flexdyn_warnings INTERFACE -Wall -Wextra -Wpedantic)
# GCC 12 reports a false -Wrestrict on "literal" + std::string (GCC bug 105329).
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(flexdyn_warnings INTERFACE -Wno-restrict)
endif()

# AddressSanitizer and UndefinedBehaviorSanitizer (gcc or clang). Every finding aborts the
# program (no recovery), so a test with a finding fails. A Debug build keeps the assertions
# (Eigen's index checks among them) and gets -O1, which the sanitizers advise for speed.
if(FLEXDYN_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=all
                      -fno-omit-frame-pointer $<$<CONFIG:Debug>:-O1>)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(muparser REQUIRED)
find_package(fmt REQUIRED)
find_package(CLI11 REQUIRED)
# SUNDIALS' own CMake package drags in MPI, PETSc and hypre; ARKODE needs none of them.
find_path(SUNDIALS_INCLUDE_DIR arkode/arkode_erkstep.h REQUIRED)
find_library(SUNDIALS_ARKODE_LIB sundials_arkode REQUIRED)
find_library(SUNDIALS_NVECSERIAL_LIB sundials_nvecserial REQUIRED)
find_library(SUNDIALS_SUNMATRIXDENSE_LIB sundials_sunmatrixdense REQUIRED)
find_library(SUNDIALS_SUNLINSOLDENSE_LIB sundials_sunlinsoldense REQUIRED)
find_library(SUNDIALS_SUNMATRIXBAND_LIB sundials_sunmatrixband REQUIRED)
find_library(SUNDIALS_SUNLINSOLBAND_LIB sundials_sunlinsolband REQUIRED)

# The program lands at build/flexdyn (MODEL_FORMAT.md).
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

add_subdirectory(src/rotations)
add_subdirectory(src/model)
add_subdirectory(src/elements)
add_subdirectory(src/joints)
add_subdirectory(src/system)
add_subdirectory(src/solvers)
add_subdirectory(src/io)
add_subdirectory(src/app)
if(EXISTS ${PROJECT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()

if(FLEXDYN_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  include(GoogleTest)
  add_subdirectory(tests)
endif()

if(FLEXDYN_BUILD_BENCH)
  find_package(benchmark QUIET)
  if(benchmark_FOUND AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
    add_subdirectory(bench)
  else()
    message(STATUS "Google Benchmark not found: bench/ is skipped")
  endif()
endif()

if(FLEXDYN_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

# Installation (docs/cpp.md): `cmake --install build --prefix P` puts the headers, the static
# libraries, the program and the CMake package under P (python/CMakeLists.txt adds the Python
# package), for another project's find_package(flexdyn) and flexdyn::flexdyn.
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
set(FLEXDYN_LIBRARIES flexdyn_rotations flexdyn_model flexdyn_elements flexdyn_joints
                      flexdyn_system flexdyn_solvers flexdyn_io flexdyn_app_lib)
set(FLEXDYN_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/flexdyn)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/include/flexdyn DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
        FILES_MATCHING PATTERN "*.hpp")
install(TARGETS ${FLEXDYN_LIBRARIES} flexdyn_library EXPORT flexdynTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS flexdyn RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(EXPORT flexdynTargets NAMESPACE flexdyn:: DESTINATION ${FLEXDYN_INSTALL_CMAKEDIR})
# The libraries linked by absolute path (SUNDIALS, KLU: found by find_library), which the
# package file checks for before a consumer gets as far as its link.
set(FLEXDYN_SYSTEM_LIBRARIES)
foreach(library IN LISTS FLEXDYN_LIBRARIES)
  get_target_property(linked ${library} LINK_LIBRARIES)
  foreach(item IN LISTS linked)
    if(IS_ABSOLUTE "${item}")
      list(APPEND FLEXDYN_SYSTEM_LIBRARIES "${item}")
    endif()
  endforeach()
endforeach()
list(REMOVE_DUPLICATES FLEXDYN_SYSTEM_LIBRARIES)
configure_package_config_file(cmake/flexdynConfig.cmake.in
                              ${PROJECT_BINARY_DIR}/flexdynConfig.cmake
                              INSTALL_DESTINATION ${FLEXDYN_INSTALL_CMAKEDIR})
# Before 1.0 a minor version may change the interface: 0.1.x serves a request for 0.1 only.
write_basic_package_version_file(${PROJECT_BINARY_DIR}/flexdynConfigVersion.cmake
                                 COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/flexdynConfig.cmake
              ${PROJECT_BINARY_DIR}/flexdynConfigVersion.cmake
        DESTINATION ${FLEXDYN_INSTALL_CMAKEDIR})
# The installed package seen from another project (tests/install); a sanitizer build's
# libraries need the sanitizers' runtime, which a consumer would not link.
if(FLEXDYN_BUILD_TESTS AND NOT FLEXDYN_SANITIZE)
  add_subdirectory(tests/install)
endif()
