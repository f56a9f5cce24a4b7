# One test program per layer; every *_test.cpp of a folder joins its program.
function(flexdyn_layer_tests layer)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${layer}/*_test.cpp)
  if(NOT sources)
    return()
  endif()
  add_executable(flexdyn_${layer}_tests ${sources})
  target_link_libraries(flexdyn_${layer}_tests PRIVATE ${ARGN} GTest::gtest_main flexdyn_warnings)
  target_include_directories(flexdyn_${layer}_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_compile_definitions(flexdyn_${layer}_tests PRIVATE
    FLEXDYN_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FLEXDYN_BINARY="$<TARGET_FILE:flexdyn>")
  gtest_discover_tests(flexdyn_${layer}_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${layer})
endfunction()

flexdyn_layer_tests(rotations flexdyn_rotations)
flexdyn_layer_tests(model flexdyn_model)
flexdyn_layer_tests(elements flexdyn_elements)
flexdyn_layer_tests(joints flexdyn_joints)
flexdyn_layer_tests(system flexdyn_system)
flexdyn_layer_tests(solvers flexdyn_solvers)
flexdyn_layer_tests(io flexdyn_io)
flexdyn_layer_tests(app flexdyn_app_lib)
flexdyn_layer_tests(verification flexdyn_app_lib)
flexdyn_layer_tests(examples flexdyn_app_lib)
foreach(layer app verification examples)
  if(TARGET flexdyn_${layer}_tests)
    add_dependencies(flexdyn_${layer}_tests flexdyn)
  endif()
endforeach()
# Tests that take 30 s or more under the sanitizers carry the label `long` beside their layer's,
# so that the sanitizer job of .ci/run can leave them out (ctest -LE). The gtest cases among them
# are named in long_tests.cmake, which ctest reads after the discovered cases.
set_property(DIRECTORY APPEND
             PROPERTY TEST_INCLUDE_FILES ${CMAKE_CURRENT_SOURCE_DIR}/long_tests.cmake)

# ParaView files read back by an independent reader (Python's standard library), and the plot
# tool on small runs (skipped, exit 77, where python3-matplotlib is missing).
add_test(NAME io.vtk_readback
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/io/vtk_readback.py
                 --flexdyn $<TARGET_FILE:flexdyn>)
set_tests_properties(io.vtk_readback PROPERTIES LABELS io TIMEOUT 120)
# ... and by VTK itself, the library ParaView is built on (python3-vtk9; skipped, exit 77, without it).
add_test(NAME io.vtk_library_readback
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/io/vtk_library_readback.py
                 --flexdyn $<TARGET_FILE:flexdyn>)
set_tests_properties(io.vtk_library_readback PROPERTIES LABELS io SKIP_RETURN_CODE 77 TIMEOUT 120)
add_test(NAME tools.flexdyn_plot
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/plot_test.sh $<TARGET_FILE:flexdyn>
                 ${PROJECT_SOURCE_DIR}/tools/flexdyn-plot)
set_tests_properties(tools.flexdyn_plot PROPERTIES LABELS tools SKIP_RETURN_CODE 77 TIMEOUT 120)
# docs/verification.md and its figures regenerated from this build and compared with the committed
# ones (tools/verification_report --check; --tolerant accepts the last printed digits and pixels
# that another CPU's libm may change; exit 77 without python3-matplotlib).
add_test(NAME tools.verification_report
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/tools/verification_report --check --tolerant
                 --flexdyn $<TARGET_FILE:flexdyn>)
# Long: it runs every verification case through the program again (minutes under the sanitizers).
set_tests_properties(tools.verification_report
                     PROPERTIES LABELS "tools;long" SKIP_RETURN_CODE 77 TIMEOUT 900)

# Every C++ file formatted as .clang-format says (skipped, exit 77, without clang-format).
add_test(NAME style.clang_format
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/tools/format_test.sh ${PROJECT_SOURCE_DIR})
set_tests_properties(style.clang_format PROPERTIES LABELS style SKIP_RETURN_CODE 77 TIMEOUT 120)
