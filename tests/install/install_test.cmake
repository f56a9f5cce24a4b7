# The steps of the install tests (tests/install/CMakeLists.txt), run as
#   cmake -DSTEP=prefix|consumer|headers -DBUILD_DIR=... -DWORK_DIR=... -P install_test.cmake
# prefix:   `cmake --install BUILD_DIR` into WORK_DIR/prefix, and the files a consumer needs;
# consumer: consumer/ built against that prefix, run on MODEL and compared with the installed
#           program's results of the same edit (analysis.steps=12, as consumer/main.cpp sets);
#           DOC (docs/cpp.md) must show consumer/main.cpp as it is;
# headers:  consumer/ with CHECK_HEADERS: every installed header compiled alone.
# The build tree is only read (cmake --install writes nothing there but install_manifest.txt).

cmake_policy(VERSION 3.20)
set(prefix ${WORK_DIR}/prefix)

# Runs the command in ARGN; a failure stops the test, naming `what`.
function(run_step what)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    string(REPLACE ";" " " command "${ARGN}")
    message(FATAL_ERROR "${what} failed (${status}): ${command}")
  endif()
endfunction()

# Configures and builds consumer/ in WORK_DIR/<name> against the prefix (options in ARGN), and
# checks that it found the flexdyn of the prefix, not another one installed on the machine.
function(build_consumer name)
  set(dir ${WORK_DIR}/${name})
  file(REMOVE_RECURSE ${dir})
  run_step("configuring ${name}" ${CMAKE_COMMAND} -S ${CONSUMER_DIR} -B ${dir} -G ${GENERATOR}
           -DCMAKE_CXX_COMPILER=${CXX_COMPILER} -DCMAKE_PREFIX_PATH=${prefix} ${ARGN})
  file(STRINGS ${dir}/CMakeCache.txt found REGEX "^flexdyn_DIR:")
  string(REGEX REPLACE "^[^=]*=" "" found "${found}")
  file(REAL_PATH "${found}" found)
  file(REAL_PATH "${prefix}" real_prefix)
  string(FIND "${found}/" "${real_prefix}/" at)
  if(NOT at EQUAL 0)
    message(FATAL_ERROR "${name} found flexdyn in ${found}, not in ${prefix}")
  endif()
  run_step("building ${name}" ${CMAKE_COMMAND} --build ${dir} -j2)
endfunction()

if(STEP STREQUAL "prefix")
  file(REMOVE_RECURSE ${prefix})
  run_step("installing" ${CMAKE_COMMAND} --install ${BUILD_DIR} --prefix ${prefix})
  set(expected bin/flexdyn include/flexdyn/flexdyn.hpp include/flexdyn/io/result_table.hpp
      ${LIBDIR}/cmake/flexdyn/flexdynConfig.cmake ${LIBDIR}/cmake/flexdyn/flexdynConfigVersion.cmake
      ${LIBDIR}/cmake/flexdyn/flexdynTargets.cmake)
  foreach(library rotations model elements joints system solvers io app_lib)
    list(APPEND expected ${LIBDIR}/libflexdyn_${library}.a)
  endforeach()
  foreach(file IN LISTS expected)
    if(NOT EXISTS ${prefix}/${file})
      message(FATAL_ERROR "the install has no ${file}")
    endif()
  endforeach()
elseif(STEP STREQUAL "consumer")
  file(READ ${CONSUMER_DIR}/main.cpp program)
  file(READ ${DOC} doc)
  string(FIND "${doc}" "```cpp\n${program}```" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "${DOC} does not show ${CONSUMER_DIR}/main.cpp as it is")
  endif()
  build_consumer(consumer -DCMAKE_BUILD_TYPE=Release)
  set(out ${WORK_DIR}/results)
  file(REMOVE_RECURSE ${out})
  run_step("the installed program" ${prefix}/bin/flexdyn run ${MODEL} --set analysis.steps=12
           --out ${out}/program --quiet)
  run_step("the consumer" ${WORK_DIR}/consumer/flexdyn_consumer ${MODEL} ${out}/library
           ${out}/program/nodes.csv)
elseif(STEP STREQUAL "headers")
  build_consumer(headers -DCHECK_HEADERS=ON)
else()
  message(FATAL_ERROR "STEP must be prefix, consumer or headers, not '${STEP}'")
endif()
