// hem-params v1 from JSON text, the way the CLI and the REST API read it (parse_json, then
// params_from_json): any bytes give parameters or a hem::InvalidInput. Given parameters are
// finite, and complete ones survive the way back (params_to_json, dump_json, parse again).

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "fuzz_check.hpp"
#include "hem/model/params.hpp"
#include "hem_server/json_text.hpp"
#include "hem_server/params_json.hpp"

using hem::fuzz::check;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  hem::server::ParamsDocument document;
  if (!hem::fuzz::accepts([&] {
        document = hem::server::params_from_json(hem::server::parse_json(text, "fuzz input"),
                                                 "fuzz input");
      })) {
    return 0;
  }
  for (const auto key : hem::params_keys()) {
    const auto& value = hem::field_by_key(document.params, key);
    if (value) check(std::isfinite(*value), "a given parameter is finite");
  }
  hem::MountParams params;
  if (!hem::fuzz::accepts([&] { params = document.params.complete(); })) return 0;
  hem::server::ParamsDocument again;
  const std::string json = hem::server::dump_json(hem::server::params_to_json(params));
  check(hem::fuzz::accepts([&] {
          again = hem::server::params_from_json(hem::server::parse_json(json, "written"), "w");
        }),
        "params_to_json writes what params_from_json reads");
  const hem::PartialMountParams partial = hem::to_partial(params);
  for (const auto key : hem::params_keys()) {
    const auto& written = hem::field_by_key(partial, key);
    const auto& read = hem::field_by_key(again.params, key);
    check(written == read, "every parameter reads back to the same double");
  }
  return 0;
}
