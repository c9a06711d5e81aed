// Numbers read from people and written for them (cell/core/number_text.hpp).
#include <gtest/gtest.h>

#include <limits>

#include "cell/core/number_text.hpp"

namespace {

TEST(NumberText, ReadsAWholeFiniteNumber) {
  double v = 0;
  EXPECT_TRUE(cell::parse_finite_number("0.55", v));
  EXPECT_EQ(v, 0.55);
  EXPECT_TRUE(cell::parse_finite_number("-1e-3", v));
  EXPECT_EQ(v, -1e-3);
  EXPECT_TRUE(cell::parse_finite_number("42", v));
  EXPECT_EQ(v, 42.0);
  EXPECT_TRUE(cell::parse_finite_number(" 0.3", v));  // after a comma: "0.5, 0.3"
  EXPECT_EQ(v, 0.3);
}

TEST(NumberText, RefusesWhatIsNotOneFiniteNumber) {
  double v = 0;
  for (const char* bad : {"", " ", "0.5 ", "0.5\n", "0.5x", "x", "1,5", "inf", "-inf", "nan", "1e400", "0x", "--1"})
    EXPECT_FALSE(cell::parse_finite_number(bad, v)) << "'" << bad << "'";
}

TEST(NumberText, ReadsAWholeIntegerOrNothing) {
  long long n = 0;
  EXPECT_TRUE(cell::parse_integer("232", n));
  EXPECT_EQ(n, 232);
  EXPECT_TRUE(cell::parse_integer("-7", n));
  EXPECT_EQ(n, -7);
  EXPECT_TRUE(cell::parse_integer("9223372036854775807", n));
  EXPECT_EQ(n, 9223372036854775807LL);
  for (const char* bad : {"", " ", "1.5", "1e3", "12x", "0x10", "9223372036854775808", "-", "4 "})
    EXPECT_FALSE(cell::parse_integer(bad, n)) << "'" << bad << "'";
}

TEST(NumberText, WritesAtMostTheDigitsAsked) {
  EXPECT_EQ(cell::number_text(0.1), "0.1");
  EXPECT_EQ(cell::number_text(180), "180");
  EXPECT_EQ(cell::number_text(-180.0), "-180");
  EXPECT_EQ(cell::number_text(3.14159265358979), "3.14159");
  EXPECT_EQ(cell::number_text(3.14159265358979, 12), "3.14159265359");
  EXPECT_EQ(cell::number_text(0.000123456, 2), "0.00012");
  EXPECT_EQ(cell::number_text(1e20), "1e+20");
  EXPECT_EQ(cell::number_text(std::numeric_limits<double>::infinity()), "inf");
}

}  // namespace
