#pragma once
// Numbers for people, as the dashboard writes them (web/js/format.js): significant digits, and a
// value with its standard uncertainty to the uncertainty's second digit ("575.84 ± 0.20").

#include <string>

namespace hem::server::services {

// `v` with `digits` significant digits, in fixed notation for magnitudes 1e-4 to 1e6 and with an
// exponent beyond; "–" for a number that is not finite.
std::string significant(double v, int digits = 4);

// At most `digits` significant digits, no trailing zeros ("56.9", "216.59", "0.02"), as the
// dashboard's read-outs write them; "–" for a number that is not finite.
std::string compact(double v, int digits = 5);

// "575.84 ± 0.20"; the value alone (5 significant digits) where the uncertainty is not finite or
// not positive; "–" where the value is not finite.
std::string with_uncertainty(double value, double sigma);

}  // namespace hem::server::services
