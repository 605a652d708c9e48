#include <catch2/catch.hpp>

#include <cmath>
#include <limits>

#include "reporting/format.h"

namespace tb::testing {
namespace {

using namespace tb::reporting;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST_CASE("Fixed is printf's %.*f: rounding, sign and width as the tables print them", "[reporting][format]") {
  CHECK(Fixed(0.5, 3) == "0.500");
  CHECK(Fixed(2.0 / 3.0, 6) == "0.666667");
  CHECK(Fixed(12.25, 1) == "12.2");  // binary 12.25 is exact: round half to even
  CHECK(Fixed(99.96, 1) == "100.0");
  CHECK(Fixed(-0.0001, 3) == "-0.000");
  CHECK(Fixed(1234.5, 0) == "1234");
  CHECK(Fixed(kNaN, 2) == "nan");
}

TEST_CASE("FixedOr gives the missing text for NaN and infinities only", "[reporting][format]") {
  CHECK(FixedOr(kNaN, 6, "").empty());
  CHECK(FixedOr(kInf, 1, "n/a") == "n/a");
  CHECK(FixedOr(-kInf, 1, "n/a") == "n/a");
  CHECK(FixedOr(0.0, 6, "") == "0.000000");
  CHECK(FixedOr(0.1234567, 6, "") == "0.123457");
}

TEST_CASE("FixedUnsignedZero drops the minus of a value that rounds to zero", "[reporting][format]") {
  CHECK(FixedUnsignedZero(-0.0001, 3) == "0.000");
  CHECK(FixedUnsignedZero(-0.0, 1) == "0.0");
  CHECK(FixedUnsignedZero(-0.002, 3) == "-0.002");
  CHECK(FixedUnsignedZero(-1.0, 0) == "-1");
  CHECK(FixedUnsignedZero(kNaN, 3) == "nan");
}

TEST_CASE("General is printf's %.*g with 6 significant digits by default", "[reporting][format]") {
  CHECK(General(0.1234567) == "0.123457");
  CHECK(General(100.0) == "100");
  CHECK(General(1e-7) == "1e-07");
  CHECK(General(1234567.0) == "1.23457e+06");
  CHECK(General(2.5, 2) == "2.5");
}

}  // namespace
}  // namespace tb::testing
