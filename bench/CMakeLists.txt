# Google Benchmark programs measuring the element kernel, assembly and one Newton iteration
# (docs/performance.md). They measure and never assert, so they are not registered with ctest:
# run build/flexdyn_bench by hand. Only the core layers are linked (no reader, no app).
file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_bench.cpp)
add_executable(flexdyn_bench ${sources})
target_link_libraries(flexdyn_bench PRIVATE flexdyn_solvers benchmark::benchmark
                                            benchmark::benchmark_main flexdyn_warnings)
# tests/support: the cantilevers built in code, the beam element state, the operator new counter
target_include_directories(flexdyn_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
