find_package(GTest REQUIRED)
include(GoogleTest)

# Test helpers (tolerance comparisons, the golden data of tests/data, running the hem binary).
add_library(hem_test_support INTERFACE)
target_include_directories(hem_test_support INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/support")
target_compile_definitions(hem_test_support INTERFACE
  HEM_BINARY="$<TARGET_FILE:hem>"
  HEM_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  HEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
  # The slow statistical tests run a few cases only under the sanitizers (10x slower there).
  HEM_TESTS_SANITIZED=$<BOOL:${HEM_SANITIZE}>)
target_include_directories(hem_test_support INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/study")
find_package(nlohmann_json 3.11 REQUIRED)
target_link_libraries(hem_test_support INTERFACE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)

# One test program per area: tests/<area>/test_*.cpp -> test_<area>, each test case still its
# own ctest test (and process). One program, not one per file, so that the heavy headers are
# compiled once per area (a unity batch, or precompiled) and the sanitizer build links three
# programs, not forty: the two builds were most of CI's time. Eigen comes first: Debian's httplib.h, through
# <resolv.h>, defines the macro _res that Eigen uses as a name (docs/architecture.md).
file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/tmp")
function(hem_add_tests area)
  file(GLOB_RECURSE sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/test_*.cpp")
  add_executable(test_${area} ${sources})
  target_link_libraries(test_${area} PRIVATE ${ARGN} hem_test_support hem_warnings)
  if(HEM_UNITY_BUILD)
    # One batch per program (CMakeLists.txt, HEM_UNITY_BUILD), Eigen at its top.
    set_target_properties(test_${area} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0
                          UNITY_BUILD_CODE_BEFORE_UNITY "#include <Eigen/Dense>")
  else()
    # File by file: the heavy headers parsed once (precompiled), Eigen first.
    target_precompile_headers(test_${area} PRIVATE <Eigen/Dense> <gtest/gtest.h>
                              <nlohmann/json.hpp> <algorithm> <cmath> <complex> <filesystem>
                              <map> <optional> <string> <vector>)
  endif()
  if(HEM_SANITIZE)
    # The tests' own code unoptimised under the sanitizers: its unity batches were the build's
    # longest steps at -O1 (150 s each), and the work the tests check runs in the libraries.
    target_compile_options(test_${area} PRIVATE -O0)
  endif()
  add_dependencies(test_${area} hem)
  gtest_discover_tests(test_${area} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${area}")
endfunction()

# The server tests talk to a real server over loopback with httplib's client.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
hem_add_tests(core hem::core)
hem_add_tests(server hem::server PkgConfig::HTTPLIB)
hem_add_tests(db hem::db)
if(NOT HEM_UNITY_BUILD)
  target_precompile_headers(test_server PRIVATE <httplib.h>)
endif()
# The hardening tests check the server's request guard (server/src) directly.
target_include_directories(test_server PRIVATE "${CMAKE_SOURCE_DIR}/server/src")

# The dashboard end to end in Debian's chromium (tests/e2e, playwright-core from npm): release
# builds only, never the sanitizer build. Two tests, each with its own server: the diagnosis
# scenario apart, so that the others pass or fail on their own. Screenshots go to build/e2e/.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT HEM_SANITIZE)
  find_program(HEM_NODE node)
  if(NOT HEM_NODE)
    message(WARNING "node not found: the end-to-end tests (tests/e2e) are not registered; run scripts/setup.sh --tests")
  else()
    foreach(group IN ITEMS dashboard diagnosis)
      add_test(NAME e2e_${group}
               COMMAND "${HEM_NODE}" "${CMAKE_SOURCE_DIR}/tests/e2e/run.mjs" --group ${group}
                       --hem "$<TARGET_FILE:hem>" --web "${CMAKE_SOURCE_DIR}/web"
                       --out "${CMAKE_SOURCE_DIR}/build/e2e")
      # COST: on a fresh clone (no timings of a previous run yet) ctest starts these, the
      # longest tests, first, instead of ending the run with a minute of one test alone.
      set_tests_properties(e2e_${group} PROPERTIES LABELS e2e TIMEOUT 900 COST 60)
    endforeach()
  endif()
endif()

# docs/api.md's curl and Python examples, run against a fresh `hem serve` (tests/docs): the
# page a user scripts from cannot go stale. Release builds only, as the browser tests.
if(CMAKE_BUILD_TYPE STREQUAL "Release" AND NOT HEM_SANITIZE)
  find_package(Python3 COMPONENTS Interpreter)
  find_program(HEM_CURL curl)
  if(NOT Python3_Interpreter_FOUND OR NOT HEM_CURL)
    message(WARNING "python3 or curl not found: docs_api_examples is not registered")
  else()
    add_test(NAME docs_api_examples
             COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/docs/run_api_examples.py"
                     --hem "$<TARGET_FILE:hem>" --web "${CMAKE_SOURCE_DIR}/web"
                     --page "${CMAKE_SOURCE_DIR}/docs/api.md")
    set_tests_properties(docs_api_examples PROPERTIES LABELS docs TIMEOUT 900)
  endif()
endif()

if(HEM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()

# The diagnosis study (every effect hidden in rig data at three magnitudes, seeds, rates) and
# the nuisance study (every nuisance of a real test, alone and under an effect).
# Release builds only: it is a study to run, not a test.
if(NOT HEM_SANITIZE)
  add_executable(diagnosis_study study/diagnosis_study.cpp)
  target_link_libraries(diagnosis_study PRIVATE hem::core hem_warnings)
  target_include_directories(diagnosis_study PRIVATE study)
  add_executable(nuisance_study study/nuisance_study.cpp)
  target_link_libraries(nuisance_study PRIVATE hem::core hem_warnings)
  target_include_directories(nuisance_study PRIVATE study)
endif()
