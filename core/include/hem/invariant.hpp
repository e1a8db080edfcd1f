#pragma once
// Checks of hem's own invariants: always on (release builds included), and distinct from the
// errors a caller can cause. A broken invariant is a bug in hem, never the caller's input, so it
// is not an hem::Error: the command line answers it with exit 1 ("internal error") and the REST
// API with 500, while InvalidInput stays exit 2 / 400 with a message for the caller.

#include <source_location>
#include <stdexcept>
#include <string>
#include <string_view>

namespace hem {

class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Throws InternalError naming the file and line of the check when `holds` is false.
inline void check_invariant(bool holds, std::string_view what,
                            std::source_location where = std::source_location::current()) {
  if (holds) [[likely]]
    return;
  throw InternalError(std::string(where.file_name()) + ":" + std::to_string(where.line()) +
                      ": internal invariant broken: " + std::string(what));
}

}  // namespace hem
