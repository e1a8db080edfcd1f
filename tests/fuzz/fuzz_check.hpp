#pragma once
// What the fuzz targets assert. A violated invariant aborts, so that libFuzzer stops, reports
// and keeps the input (a returned error is not a finding; a wrong answer is).

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "hem/support/error.hpp"

namespace hem::fuzz {

[[noreturn]] inline void violated(std::string_view what) {
  std::fprintf(stderr, "fuzz invariant violated: %.*s\n", static_cast<int>(what.size()),
               what.data());
  std::abort();
}

inline void check(bool condition, std::string_view what) {
  if (!condition) violated(what);
}

inline void check_finite(double value, std::string_view what) {
  if (!std::isfinite(value)) violated(what);
}

// Runs `parse`; a hem::InvalidInput is the documented way to refuse an input, any other
// exception is a finding (it would reach the user as an internal error). True if it returned.
template <typename Parse>
bool accepts(Parse&& parse) {
  try {
    parse();
    return true;
  } catch (const hem::InvalidInput&) {
    return false;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "exception other than hem::InvalidInput: %s\n", e.what());
    violated("only hem::InvalidInput may leave a reader");
  } catch (...) {
    violated("a non-standard exception left a reader");
  }
}

}  // namespace hem::fuzz
