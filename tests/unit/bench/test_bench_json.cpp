// cell-bench's JSON output (services/cell-bench/json.hpp): strings escaped, non-finite
// numbers as null, dotted keys nested. Expected texts written by hand.
#include <gtest/gtest.h>

#include <limits>
#include <sstream>
#include <string>

#include "cell-bench/json.hpp"

using cell::bench::Figures;

namespace {

std::string string_of(const std::string& s) {
  std::ostringstream out;
  cell::bench::json_string(out, s);
  return out.str();
}

std::string number_of(double v) {
  std::ostringstream out;
  cell::bench::json_number(out, v);
  return out.str();
}

std::string figures_of(const Figures& f, int indent = 0) {
  std::ostringstream out;
  cell::bench::json_figures(out, f, indent);
  return out.str();
}

TEST(BenchJson, StringsEscapeQuotesAndBackslashes) {
  EXPECT_EQ(string_of(""), R"("")");
  EXPECT_EQ(string_of("cell-sim"), R"("cell-sim")");
  EXPECT_EQ(string_of(R"(say "hi")"), R"("say \"hi\"")");
  EXPECT_EQ(string_of(R"(C:\out\bench)"), R"("C:\\out\\bench")");
  EXPECT_EQ(string_of(R"(\")"), R"("\\\"")");
}

TEST(BenchJson, ControlCharactersBecomeSpacesOtherBytesPassThrough) {
  EXPECT_EQ(string_of("a\nb\tc\rd"), R"("a b c d")");
  EXPECT_EQ(string_of(std::string("x\0y", 3)), R"("x y")");
  EXPECT_EQ(string_of("\x01\x1f"), R"("  ")");
  EXPECT_EQ(string_of("\x7f"), "\"\x7f\"");  // DEL is not a control character for JSON
  EXPECT_EQ(string_of("8 CPUs (Intel\xc2\xae Xeon\xc2\xae), 42 \xc2\xb5s"),
            "\"8 CPUs (Intel\xc2\xae Xeon\xc2\xae), 42 \xc2\xb5s\"");  // UTF-8 kept as is
}

TEST(BenchJson, NonFiniteNumbersAreNull) {
  EXPECT_EQ(number_of(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(number_of(std::numeric_limits<double>::infinity()), "null");
  EXPECT_EQ(number_of(-std::numeric_limits<double>::infinity()), "null");
}

TEST(BenchJson, NumbersWithSixSignificantDigits) {
  EXPECT_EQ(number_of(0), "0");
  EXPECT_EQ(number_of(17), "17");
  EXPECT_EQ(number_of(-2.5), "-2.5");
  EXPECT_EQ(number_of(0.1), "0.1");
  EXPECT_EQ(number_of(123.4567), "123.457");
  EXPECT_EQ(number_of(1234567), "1.23457e+06");
  EXPECT_EQ(number_of(0.0000123), "1.23e-05");
}

TEST(BenchJson, DottedKeysNestInOrderOfFirstAppearance) {
  const Figures f = {{"a.b.c_us", 1}, {"x", 3}, {"a.e", 4}, {"a.b.d", 2}};
  EXPECT_EQ(figures_of(f),
            "{\n"
            "  \"a\": {\n"
            "    \"b\": {\n"
            "      \"c_us\": 1,\n"
            "      \"d\": 2\n"
            "    },\n"
            "    \"e\": 4\n"
            "  },\n"
            "  \"x\": 3\n"
            "}");
}

TEST(BenchJson, APartStartingWithADigitStaysWithTheOneBefore) {
  const Figures f = {{"end_to_end.p99.9_us", 7.5}, {"target.end_to_end_p50_le_2.5x", 1}, {"loop.sim.ratio_p99", 0.5}};
  EXPECT_EQ(figures_of(f),
            "{\n"
            "  \"end_to_end\": {\n"
            "    \"p99.9_us\": 7.5\n"
            "  },\n"
            "  \"target\": {\n"
            "    \"end_to_end_p50_le_2.5x\": 1\n"
            "  },\n"
            "  \"loop\": {\n"
            "    \"sim\": {\n"
            "      \"ratio_p99\": 0.5\n"
            "    }\n"
            "  }\n"
            "}");
}

TEST(BenchJson, IndentShiftsEveryLineButTheFirstAndValuesAreNumbers) {
  const Figures f = {{"floor.lost", 0}, {"floor.p50_us", std::numeric_limits<double>::quiet_NaN()}};
  EXPECT_EQ(figures_of(f, 2),
            "{\n"
            "    \"floor\": {\n"
            "      \"lost\": 0,\n"
            "      \"p50_us\": null\n"
            "    }\n"
            "  }");
}

TEST(BenchJson, KeysAreEscapedAndARepeatedKeyKeepsItsPlaceAndLastValue) {
  const Figures f = {{"a\"b", 1}, {"c", 2}, {"a\"b", 3}};
  EXPECT_EQ(figures_of(f), "{\n  \"a\\\"b\": 3,\n  \"c\": 2\n}");
}

TEST(BenchJson, AKeyThatIsAlsoAPrefixPrintsAsAnObject) {
  // what the code does: the object of the longer keys wins, the value is dropped
  const Figures f = {{"a", 1}, {"a.b", 2}};
  EXPECT_EQ(figures_of(f), "{\n  \"a\": {\n    \"b\": 2\n  }\n}");
}

TEST(BenchJson, NoFiguresIsAnEmptyObject) { EXPECT_EQ(figures_of({}), "{\n}"); }

}  // namespace
