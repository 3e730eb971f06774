// Numbers and names as text for programs to read back.
//
// Numbers: the shortest decimal that reads back (strtod / strtof, or any correctly
// rounding parser) as exactly the same number, as std::to_chars writes it — "25", "0.1",
// "1e+06", "-0", "2.5e-07". Every place that prints a number for a program to read back, and
// every message that quotes one, goes through these so the text means the stored value.
#pragma once

#include <string>
#include <string_view>

namespace animcurve {

// The shortest text that reads back to the same double. Infinities and NaN come out as "inf",
// "-inf" and "nan" (readable by strtod, not valid JSON: JSON writers check isfinite first).
std::string format_number(double x);

// The shortest text that reads back to the same float (strtof), e.g. 25.000273f → "25.000273"
// where the double overload of the same value would need 17 digits.
std::string format_number(float x);

// A number for people to read in a message or report, six significant digits as printf's
// "%.6g" writes it ("1e+06", "0.333333", "25"): not for reading back.
std::string format_readable(double x);

// A JSON string literal of `text`, quotes included: '"' and '\\' escaped, control characters as
// \n, \t, \r or \u00XX, and every byte sequence that is not UTF-8 replaced by U+FFFD, so the
// result is always valid JSON whatever the input (a name set in code may hold any bytes).
std::string json_string(std::string_view text);

}  // namespace animcurve
