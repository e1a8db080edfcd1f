#pragma once
// Checks of hem's own invariants: always on (release builds included), and distinct from the
// errors a caller can cause. A broken invariant is a bug in hem, never the caller's input, so it
// is not an hem::Error: the command line answers it with exit 1 ("internal error") and the REST
// API with 500, while InvalidInput stays exit 2 / 400 with a message for the caller.

#include <stdexcept>
#include <string>
#include <string_view>

namespace hem {

class InternalError : public std::logic_error {
 public:
  using std::logic_error::logic_error;
};

// Throws InternalError naming the file and line of the check when `holds` is false. The
// location is the caller's by __builtin_FILE and __builtin_LINE (GCC and Clang): Debian's
// clang 14 has no std::source_location with libstdc++ 12, and the fuzz build is clang's.
inline void check_invariant(bool holds, std::string_view what, const char* file = __builtin_FILE(),
                            int line = __builtin_LINE()) {
  if (holds) [[likely]]
    return;
  throw InternalError(std::string(file) + ":" + std::to_string(line) +
                      ": internal invariant broken: " + std::string(what));
}

}  // namespace hem
