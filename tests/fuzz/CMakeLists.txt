# libFuzzer targets (preset `fuzz`: clang, ASan + UBSan, our libraries instrumented with
# -fsanitize=fuzzer-no-link). scripts/test.sh runs each briefly, scripts/fuzz.sh at length;
# seeds in corpus/<target>/, dictionaries beside this file.
if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HEM_BUILD_FUZZ needs clang's libFuzzer: configure with the preset fuzz")
endif()

# The REST targets' real server on loopback and their raw socket.
add_library(hem_fuzz_server STATIC loopback_server.cpp raw_http.cpp)
target_include_directories(hem_fuzz_server PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(hem_fuzz_server PUBLIC hem::server PRIVATE hem_warnings)

function(hem_add_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARGN} hem_warnings)
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)  # libFuzzer's main
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
endfunction()

hem_add_fuzzer(fuzz_timeseries_csv hem::core)
hem_add_fuzzer(fuzz_frf_csv hem::core)
hem_add_fuzzer(fuzz_either_csv hem::server)
hem_add_fuzzer(fuzz_params_json hem::server)
hem_add_fuzzer(fuzz_http_request hem_fuzz_server)
hem_add_fuzzer(fuzz_csv_upload hem_fuzz_server)
