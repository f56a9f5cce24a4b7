file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(flexdyn_solvers STATIC ${sources})
target_include_directories(flexdyn_solvers PUBLIC ${PROJECT_SOURCE_DIR}/include)
target_link_libraries(flexdyn_solvers PUBLIC flexdyn_system PRIVATE flexdyn_warnings fmt::fmt ${SUNDIALS_ARKODE_LIB} ${SUNDIALS_NVECSERIAL_LIB}
                      ${SUNDIALS_SUNMATRIXDENSE_LIB} ${SUNDIALS_SUNLINSOLDENSE_LIB}
                      ${SUNDIALS_SUNMATRIXBAND_LIB} ${SUNDIALS_SUNLINSOLBAND_LIB})
target_include_directories(flexdyn_solvers PRIVATE ${SUNDIALS_INCLUDE_DIR})
