// Number formats of every table and CSV file: each one a single printf conversion, so a value prints the
// same in every report. None depends on the locale's decimal point beyond printf's (the testbed runs in "C").
#pragma once

#include <string>
#include <string_view>

namespace tb::reporting {

// printf "%.*f": Fixed(0.5, 3) = "0.500", Fixed(-0.0001, 3) = "-0.000", NaN = "nan", +inf = "inf".
std::string Fixed(double v, int digits);
// Fixed, or `missing` when v is NaN or infinite: FixedOr(NaN, 6, "") is an empty CSV cell,
// FixedOr(NaN, 1, "n/a") a table's "n/a".
std::string FixedOr(double v, int digits, std::string_view missing);
// Fixed without a minus sign on a value that rounds to zero ("-0.000" prints "0.000"); NaN prints "nan".
std::string FixedUnsignedZero(double v, int digits);
// printf "%.*g" (up to `significant` significant digits, exponent form for very large or small values).
std::string General(double v, int significant = 6);

}  // namespace tb::reporting
