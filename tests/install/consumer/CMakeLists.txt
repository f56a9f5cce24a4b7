# Another project using an installed flexdyn (docs/cpp.md; built by tests/install):
#   cmake -S . -B build -DCMAKE_PREFIX_PATH=<the prefix flexdyn was installed into>
cmake_minimum_required(VERSION 3.20)
project(flexdyn_consumer LANGUAGES CXX)

find_package(flexdyn 0.1 REQUIRED)

option(CHECK_HEADERS "Compile every installed flexdyn header on its own instead" OFF)
if(NOT CHECK_HEADERS)
  add_executable(flexdyn_consumer main.cpp)
  target_link_libraries(flexdyn_consumer PRIVATE flexdyn::flexdyn)
  return()
endif()

# One source per installed header, including it twice: each must compile alone (no header of
# flexdyn's sources, no include it leaves to the includer) and be guarded against repetition.
get_target_property(include_dir flexdyn::flexdyn INTERFACE_INCLUDE_DIRECTORIES)
file(GLOB_RECURSE headers RELATIVE ${include_dir} ${include_dir}/flexdyn/*.hpp)
set(sources)
foreach(header IN LISTS headers)
  string(MAKE_C_IDENTIFIER ${header} name)
  set(source ${CMAKE_CURRENT_BINARY_DIR}/headers/${name}.cpp)
  file(CONFIGURE OUTPUT ${source} CONTENT "#include <${header}>\n#include <${header}>\n")
  list(APPEND sources ${source})
endforeach()
list(LENGTH sources count)
message(STATUS "Checking ${count} installed headers of ${include_dir}")
add_library(flexdyn_headers OBJECT ${sources})
target_link_libraries(flexdyn_headers PRIVATE flexdyn::flexdyn)
# Eigen precompiled rather than parsed for every header (about half of the time). A header that
# forgets to include Eigen goes unseen here; an include that the installed tree cannot resolve,
# what this check is for, does not.
target_precompile_headers(flexdyn_headers PRIVATE <Eigen/Core> <Eigen/Geometry> <Eigen/SparseCore>
                          <Eigen/SparseCholesky>)
