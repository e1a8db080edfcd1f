find_package(GTest REQUIRED)
include(GoogleTest)

# Shared test helpers (tolerance comparisons, paths to shared/data, running the hem binary).
add_library(hem_test_support INTERFACE)
target_include_directories(hem_test_support INTERFACE "${CMAKE_CURRENT_SOURCE_DIR}/support")
target_compile_definitions(hem_test_support INTERFACE
  HEM_SHARED_DIR="${HEM_SHARED_DIR}"
  HEM_BINARY="$<TARGET_FILE:hem>"
  HEM_TEST_TMP_DIR="${CMAKE_CURRENT_BINARY_DIR}/tmp"
  HEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
find_package(nlohmann_json 3.11 REQUIRED)
target_link_libraries(hem_test_support INTERFACE GTest::gtest GTest::gtest_main nlohmann_json::nlohmann_json)

# One test program per test file: tests/<area>/test_<unit>.cpp -> test_<area>_<unit>.
function(hem_add_tests area library)
  file(GLOB sources CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/${area}/test_*.cpp")
  foreach(source IN LISTS sources)
    get_filename_component(name "${source}" NAME_WE)
    string(REPLACE "test_" "test_${area}_" target "${name}")
    add_executable(${target} "${source}")
    target_link_libraries(${target} PRIVATE ${library} hem_test_support hem_warnings)
    add_dependencies(${target} hem)
    gtest_discover_tests(${target} DISCOVERY_TIMEOUT 60 PROPERTIES LABELS "${area}")
  endforeach()
endfunction()

file(MAKE_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/tmp")
hem_add_tests(core hem::core)
hem_add_tests(server hem::server)
hem_add_tests(db hem::db)
# The server tests talk to a real server over loopback with httplib's client.
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)
file(GLOB HEM_HTTP_TESTS CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/server/test_http_*.cpp")
foreach(source IN LISTS HEM_HTTP_TESTS)
  get_filename_component(name "${source}" NAME_WE)
  string(REPLACE "test_" "test_server_" target "${name}")
  target_link_libraries(${target} PRIVATE PkgConfig::HTTPLIB)
endforeach()

if(HEM_BUILD_BENCHMARKS)
  add_subdirectory(bench)
endif()
