find_package(nlohmann_json 3.11 REQUIRED)

add_library(hem_server
  src/cli.cpp
  src/effects_json.cpp
  src/cli_args.cpp
  src/cli_common.cpp
  src/cli_frf.cpp
  src/cli_rig.cpp
  src/cli_simulate.cpp
  src/params_json.cpp
)
add_library(hem::server ALIAS hem_server)
target_include_directories(hem_server PUBLIC include)
target_link_libraries(hem_server PUBLIC hem::core nlohmann_json::nlohmann_json PRIVATE hem_warnings)
target_compile_definitions(hem_server PUBLIC HEM_VERSION="${PROJECT_VERSION}")

add_executable(hem src/main.cpp)
target_link_libraries(hem PRIVATE hem::server hem_warnings)
set_target_properties(hem PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
