find_package(nlohmann_json 3.11 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(HTTPLIB REQUIRED IMPORTED_TARGET cpp-httplib)

add_library(hem_server
  src/cli.cpp
  src/effects_json.cpp
  src/cli_args.cpp
  src/cli_common.cpp
  src/cli_fixed_points.cpp
  src/cli_frf.cpp
  src/cli_identify.cpp
  src/cli_import.cpp
  src/cli_diagnose.cpp
  src/cli_effects.cpp
  src/effect_catalogue_json.cpp
  src/diagnosis_json.cpp
  src/diagnosis_plot.cpp
  src/cli_rig.cpp
  src/cli_report.cpp
  src/cli_samples.cpp
  src/cli_serve.cpp
  src/cli_simulate.cpp
  src/api_identify.cpp
  src/api_import.cpp
  src/api_profiles.cpp
  src/api_diagnose.cpp
  src/api_docs.cpp
  src/api_effects.cpp
  src/api_paper.cpp
  src/job_queue.cpp
  src/api_model.cpp
  src/api_openapi.cpp
  src/api_routes.cpp
  src/api_rig.cpp
  src/api_samples.cpp
  src/background_seeding.cpp
  src/core_json.cpp
  src/connection_server.cpp
  src/http_server.cpp
  src/request_guard.cpp
  src/request_head.cpp
  src/identify_json.cpp
  src/json_body.cpp
  src/json_text.cpp
  src/markup_text.cpp
  src/property_plot.cpp
  src/svg_plot.cpp
  src/text_fields.cpp
  src/params_json.cpp
  src/rig_profile_json.cpp
  src/services/diagnosis_service.cpp
  src/services/display_numbers.cpp
  src/services/fixed_points_service.cpp
  src/services/identification_service.cpp
  src/services/import_service.cpp
  src/services/measured_run.cpp
  src/services/list_service.cpp
  src/services/report_curves.cpp
  src/services/report_diagnosis.cpp
  src/services/report_html.cpp
  src/services/report_identification.cpp
  src/services/report_sample.cpp
  src/services/report_units.cpp
  src/services/sample_plot.cpp
  src/services/sample_report.cpp
  src/services/simulation_service.cpp
  src/services/stored_json.cpp
)
add_library(hem::server ALIAS hem_server)
target_include_directories(hem_server PUBLIC include PRIVATE src)
target_link_libraries(hem_server PUBLIC hem::core hem::db nlohmann_json::nlohmann_json
                                  PRIVATE PkgConfig::HTTPLIB hem_warnings)
target_compile_definitions(hem_server PUBLIC HEM_VERSION="${PROJECT_VERSION}"
                           PRIVATE HEM_DEFAULT_WEB_DIR="${CMAKE_SOURCE_DIR}/web")
if(HEM_UNITY_BUILD)
  # One batch: httplib's and nlohmann's inline code compiled once. Eigen at its top: Debian's
  # httplib.h, through <resolv.h>, defines the macro _res that Eigen uses as a name
  # (docs/development.md).
  set_target_properties(hem_server PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0
                        UNITY_BUILD_CODE_BEFORE_UNITY "#include <Eigen/Dense>")
else()
  # Most of the server's sources read or write JSON: nlohmann's header, parsed once
  # (precompiled) instead of in each of them. Not httplib.h: its <resolv.h> defines _res, which
  # Eigen uses as a name (docs/development.md), and only the HTTP sources need it.
  target_precompile_headers(hem_server PRIVATE <nlohmann/json.hpp> <algorithm> <cmath> <map>
                            <optional> <sstream> <string> <string_view> <vector>)
endif()

add_executable(hem src/main.cpp)
target_link_libraries(hem PRIVATE hem::server hem_warnings)
set_target_properties(hem PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${CMAKE_BINARY_DIR}")
