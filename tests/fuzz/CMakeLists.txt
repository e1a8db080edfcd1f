# The fuzz targets, built two ways:
# - HEM_BUILD_FUZZ (preset `fuzz`: clang, ASan + UBSan, our libraries instrumented with
#   -fsanitize=fuzzer-no-link): libFuzzer's programs, which scripts/fuzz.sh runs;
# - otherwise, in the sanitizer build (gcc): <target>_replay, each target on its seeds once
#   (replay_main.cpp), a ctest test each (scripts/test.sh runs them with the others).
# Seeds in corpus/<target>/, dictionaries beside this file.
if(HEM_BUILD_FUZZ AND NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  message(FATAL_ERROR "HEM_BUILD_FUZZ needs clang's libFuzzer: configure with the preset fuzz")
endif()
# The REST targets' real server on loopback and their raw socket.
add_library(hem_fuzz_server STATIC loopback_server.cpp raw_http.cpp)
target_include_directories(hem_fuzz_server PUBLIC "${CMAKE_CURRENT_SOURCE_DIR}")
target_link_libraries(hem_fuzz_server PUBLIC hem::server PRIVATE hem_warnings)

function(hem_add_fuzzer name)
  if(HEM_BUILD_FUZZ)
    add_executable(${name} ${name}.cpp)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)  # libFuzzer's main
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
  else()
    set(name_built ${name}_replay)
    add_executable(${name_built} ${name}.cpp replay_main.cpp)
    add_test(NAME ${name_built} COMMAND ${name_built} "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}")
    set_tests_properties(${name_built} PROPERTIES LABELS fuzz_replay TIMEOUT 300)
    set(name ${name_built})
  endif()
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_link_libraries(${name} PRIVATE ${ARGN} hem_warnings)
endfunction()

hem_add_fuzzer(fuzz_timeseries_csv hem::core)
hem_add_fuzzer(fuzz_frf_csv hem::core)
hem_add_fuzzer(fuzz_rig_import hem::core)
hem_add_fuzzer(fuzz_either_csv hem::server)
hem_add_fuzzer(fuzz_params_json hem::server)
hem_add_fuzzer(fuzz_http_request hem_fuzz_server)
hem_add_fuzzer(fuzz_csv_upload hem_fuzz_server)
# hem's head parser and range bounds, from the server's own sources, against httplib's parser.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
hem_add_fuzzer(fuzz_request_head hem::server PkgConfig::HTTPLIB)
foreach(built IN ITEMS fuzz_request_head fuzz_request_head_replay)
  if(TARGET ${built})
    target_include_directories(${built} PRIVATE "${CMAKE_SOURCE_DIR}/server/src")
  endif()
endforeach()
