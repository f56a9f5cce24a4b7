file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
# The implicit integrator's sparse direct solver: SUNDIALS' KLU linear solver and SuiteSparse's
# KLU (Debian: libsundials-dev, libsuitesparse-dev).
find_library(SUNDIALS_SUNMATRIXSPARSE_LIB sundials_sunmatrixsparse REQUIRED)
find_library(SUNDIALS_SUNLINSOLKLU_LIB sundials_sunlinsolklu REQUIRED)
find_library(KLU_LIB klu REQUIRED)
find_path(KLU_INCLUDE_DIR klu.h PATH_SUFFIXES suitesparse REQUIRED)
# Spectra (Debian: libspectra-dev), header-only: Krylov eigensolvers of the modal analysis.
find_path(SPECTRA_INCLUDE_DIR Spectra/SymEigsShiftSolver.h REQUIRED)
add_library(flexdyn_solvers STATIC ${sources})
target_include_directories(flexdyn_solvers PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>)
target_link_libraries(flexdyn_solvers PUBLIC flexdyn_system PRIVATE $<BUILD_INTERFACE:flexdyn_warnings> fmt::fmt ${SUNDIALS_ARKODE_LIB} ${SUNDIALS_NVECSERIAL_LIB}
                      ${SUNDIALS_SUNMATRIXDENSE_LIB} ${SUNDIALS_SUNLINSOLDENSE_LIB}
                      ${SUNDIALS_SUNMATRIXBAND_LIB} ${SUNDIALS_SUNLINSOLBAND_LIB}
                      ${SUNDIALS_SUNMATRIXSPARSE_LIB} ${SUNDIALS_SUNLINSOLKLU_LIB} ${KLU_LIB})
target_include_directories(flexdyn_solvers PRIVATE ${SUNDIALS_INCLUDE_DIR} ${KLU_INCLUDE_DIR}
                           ${SPECTRA_INCLUDE_DIR})
