# The installed library as another project sees it (docs/cpp.md). install.prefix installs this
# build into a prefix of its own (it only reads the build tree, which ctest runs after); the
# tests that need it then build the project in consumer/ against that prefix alone:
# install.consumer loads, edits, runs and reads back a model and compares it with the installed
# program's results; install.headers compiles every installed header on its own.
set(work ${CMAKE_CURRENT_BINARY_DIR}/work)
set(script ${CMAKE_CURRENT_SOURCE_DIR}/install_test.cmake)
set(common -DBUILD_DIR=${PROJECT_BINARY_DIR} -DWORK_DIR=${work}
           -DCONSUMER_DIR=${CMAKE_CURRENT_SOURCE_DIR}/consumer
           -DCXX_COMPILER=${CMAKE_CXX_COMPILER} "-DGENERATOR=${CMAKE_GENERATOR}"
           -DLIBDIR=${CMAKE_INSTALL_LIBDIR})
add_test(NAME install.prefix COMMAND ${CMAKE_COMMAND} ${common} -DSTEP=prefix -P ${script})
add_test(NAME install.consumer
         COMMAND ${CMAKE_COMMAND} ${common} -DSTEP=consumer
                 -DMODEL=${PROJECT_SOURCE_DIR}/examples/bend45.yaml
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/cpp.md -P ${script})
add_test(NAME install.headers COMMAND ${CMAKE_COMMAND} ${common} -DSTEP=headers -P ${script})
set_tests_properties(install.prefix PROPERTIES LABELS install TIMEOUT 120
                                               FIXTURES_SETUP flexdyn_installed)
set_tests_properties(install.consumer install.headers PROPERTIES LABELS install TIMEOUT 300
                                                                 FIXTURES_REQUIRED flexdyn_installed)
