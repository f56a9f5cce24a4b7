# libFuzzer target for the model reader (docs/model_reader.md, "Fuzzing"). Configure with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DFLEXDYN_BUILD_FUZZ=ON
#         -DFLEXDYN_BUILD_TESTS=OFF -DFLEXDYN_BUILD_BENCH=OFF
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "FLEXDYN_BUILD_FUZZ needs clang++ (libFuzzer): -DCMAKE_CXX_COMPILER=clang++")
endif()

set(FLEXDYN_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer)
# The libraries under test get coverage instrumentation and the sanitizers, without libFuzzer's
# main().
set(FLEXDYN_FUZZ_LIB_FLAGS -fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer)
# FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION (the usual libFuzzer convention) lowers the reader's
# element cap so that no input needs gigabytes.
foreach(lib flexdyn_io flexdyn_model)
  target_compile_options(${lib} PRIVATE ${FLEXDYN_FUZZ_LIB_FLAGS})
  target_compile_definitions(${lib} PRIVATE FUZZING_BUILD_MODE_UNSAFE_FOR_PRODUCTION)
endforeach()

add_executable(flexdyn_reader_fuzzer reader_fuzzer.cpp)
target_link_libraries(flexdyn_reader_fuzzer PRIVATE flexdyn_io flexdyn_warnings)
target_compile_options(flexdyn_reader_fuzzer PRIVATE ${FLEXDYN_FUZZ_FLAGS})
target_link_options(flexdyn_reader_fuzzer PRIVATE ${FLEXDYN_FUZZ_FLAGS})
# build-fuzz/fuzz/flexdyn_reader_fuzzer, beside its sources' mirror, not in the build root.
set_target_properties(flexdyn_reader_fuzzer PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
