// cell-bench's JSON output (services/cell-bench/json.hpp): dotted keys nested in order,
// figures kept to the last digit, non-finite ones as null. Expected texts written by hand.
#include <gtest/gtest.h>

#include <limits>
#include <string>

#include "cell-bench/json.hpp"

using cell::bench::Figures;

namespace {

std::string figures_of(const Figures& f) { return cell::bench::figures_json(f).dump(2); }

TEST(BenchJson, DottedKeysNestInOrderOfFirstAppearance) {
  const Figures f = {{"a.b.c_us", 1}, {"x", 3}, {"a.e", 4}, {"a.b.d", 2}};
  EXPECT_EQ(figures_of(f),
            "{\n"
            "  \"a\": {\n"
            "    \"b\": {\n"
            "      \"c_us\": 1.0,\n"
            "      \"d\": 2.0\n"
            "    },\n"
            "    \"e\": 4.0\n"
            "  },\n"
            "  \"x\": 3.0\n"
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
            "    \"end_to_end_p50_le_2.5x\": 1.0\n"
            "  },\n"
            "  \"loop\": {\n"
            "    \"sim\": {\n"
            "      \"ratio_p99\": 0.5\n"
            "    }\n"
            "  }\n"
            "}");
}

TEST(BenchJson, FiguresKeepEveryDigitAndNonFiniteOnesAreNull) {
  const double p50 = 188.46899999999999, tiny = 1.2345678901234567e-7;
  const Figures f = {{"e.p50_us", p50},
                     {"e.tiny", tiny},
                     {"e.nan", std::numeric_limits<double>::quiet_NaN()},
                     {"e.inf", std::numeric_limits<double>::infinity()},
                     {"e.minus_inf", -std::numeric_limits<double>::infinity()}};
  const auto parsed = nlohmann::json::parse(figures_of(f));
  EXPECT_EQ(parsed["e"]["p50_us"].get<double>(), p50);  // exactly: read back as written
  EXPECT_EQ(parsed["e"]["tiny"].get<double>(), tiny);
  EXPECT_TRUE(parsed["e"]["nan"].is_null());
  EXPECT_TRUE(parsed["e"]["inf"].is_null());
  EXPECT_TRUE(parsed["e"]["minus_inf"].is_null());
}

TEST(BenchJson, KeysWithQuotesControlCharactersAndUtf8AreEscapedAsJsonWants) {
  const Figures f = {{"a\"b\\c", 1}, {"tab\there\x01", 2}, {"42 \xc2\xb5s", 3}};
  EXPECT_EQ(cell::bench::figures_json(f).dump(),
            "{\"a\\\"b\\\\c\":1.0,\"tab\\there\\u0001\":2.0,\"42 \xc2\xb5s\":3.0}");
}

TEST(BenchJson, ARepeatedKeyKeepsItsPlaceAndLastValue) {
  const Figures f = {{"a", 1}, {"c", 2}, {"a", 3}};
  EXPECT_EQ(cell::bench::figures_json(f).dump(), R"({"a":3.0,"c":2.0})");
}

TEST(BenchJson, AKeyThatIsAlsoAPrefixPrintsAsAnObject) {
  // the object of the longer keys wins, in either order, and the value is dropped
  EXPECT_EQ(cell::bench::figures_json({{"a", 1}, {"a.b", 2}}).dump(), R"({"a":{"b":2.0}})");
  EXPECT_EQ(cell::bench::figures_json({{"a.b", 2}, {"a", 1}}).dump(), R"({"a":{"b":2.0}})");
}

TEST(BenchJson, NoFiguresIsAnEmptyObject) { EXPECT_EQ(figures_of({}), "{}"); }

}  // namespace
