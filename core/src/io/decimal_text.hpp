#pragma once
// Internal to io/: decimal text to a double, scaled by a power of ten on the text (exact), as
// the CSV readers of hem's formats and of rig profiles both read their numbers.

#include <string_view>

namespace hem::decimal_text {

enum class DecimalParse { ok, not_a_number, not_finite, out_of_range };

// Parses `text` (C locale: a point for decimals, an optional sign and exponent) times
// 10^decimal_exponent into `value`, correctly rounded: the exponent is added to the decimal
// text's own, so that mm -> m rounds once and reads back what format_number_scaled() wrote.
DecimalParse parse_decimal(std::string_view text, int decimal_exponent, double& value);

}  // namespace hem::decimal_text
