find_package(benchmark REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

# One benchmark program per file: tests/bench/bench_<unit>.cpp -> bench_<unit>.
file(GLOB HEM_BENCH_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cpp")
foreach(source IN LISTS HEM_BENCH_SOURCES)
  get_filename_component(target "${source}" NAME_WE)
  add_executable(${target} "${source}")
  target_link_libraries(${target} PRIVATE hem::core hem::db hem::server PkgConfig::HTTPLIB
                                          benchmark::benchmark hem_warnings)
  target_include_directories(${target} PRIVATE "${CMAKE_CURRENT_SOURCE_DIR}")
  target_compile_definitions(${target} PRIVATE HEM_BENCH_WEB_DIR="${CMAKE_SOURCE_DIR}/web"
                             HEM_BENCH_DATA_DIR="${CMAKE_BINARY_DIR}/bench-data"
                             HEM_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}/bench")
endforeach()
