// A double as the shortest text that reads back as it, laid out as
// std::to_chars(first, last, v) writes it: the CLI's summaries and history,
// the option table's messages. (The device protocol writes the same digits
// in ECMAScript's layout: magcal/device_protocol.hpp, format_number.)
#pragma once

#include <string>

namespace magcal {

// "360", "0.01", "1e-07", "1.5e+21", "-0", "123456789012345683968": the
// fixed or the scientific form, whichever is shorter, fixed on a tie, an
// exponent of at least two digits, a whole number in its exact digits;
// "nan", "inf" and "-inf" for the rest. Pure, thread-safe, any input.
std::string number_text(double v);

}  // namespace magcal
