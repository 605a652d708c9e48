#include "reporting/format.h"

#include <cmath>
#include <cstdio>

namespace tb::reporting {

std::string Fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", digits, v);
  return buf;
}

std::string FixedOr(double v, int digits, std::string_view missing) {
  if (!std::isfinite(v)) return std::string(missing);
  return Fixed(v, digits);
}

std::string FixedUnsignedZero(double v, int digits) {
  if (std::isnan(v)) return "nan";
  std::string s = Fixed(v, digits);
  if (s.size() > 1 && s[0] == '-' && s.find_first_not_of("-0.") == std::string::npos) s.erase(0, 1);
  return s;
}

std::string General(double v, int significant) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*g", significant, v);
  return buf;
}

}  // namespace tb::reporting
