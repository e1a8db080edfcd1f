#pragma once
// The small exception hierarchy of hem. The command line and the HTTP server catch these at
// their boundary and map them to exit codes (2 / 1) and HTTP statuses (4xx / 5xx).

#include <stdexcept>
#include <string>

namespace hem {

// Base of every error hem throws on purpose.
class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The caller's input is wrong: a missing or malformed value, a value outside its physical
// range. The message names the offending key, argument, line or column.
class InvalidInput : public Error {
 public:
  using Error::Error;
};

// Something the caller named does not exist (a preset, a stored sample).
class NotFound : public Error {
 public:
  using Error::Error;
};

// A numerical method could not deliver its result (no convergence, singular system).
class NumericalFailure : public Error {
 public:
  using Error::Error;
};

}  // namespace hem
