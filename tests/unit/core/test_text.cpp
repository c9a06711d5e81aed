// The text helpers (cell/core/text.hpp) the CSV readers share.
#include "cell/core/text.hpp"

#include <gtest/gtest.h>

namespace {

TEST(Text, TrimTakesBlanksAndTheCarriageReturnOfACrLfLine) {
  EXPECT_EQ(cell::trim("  x, y \t\r"), "x, y");
  EXPECT_EQ(cell::trim(" \t\r "), "");
  EXPECT_EQ(cell::trim(""), "");
  EXPECT_EQ(cell::trim("a"), "a");
}

TEST(Text, SplitKeepsEveryFieldEmptyOnesToo) {
  EXPECT_EQ(cell::split("x,y,fx,fy", ','), (std::vector<std::string>{"x", "y", "fx", "fy"}));
  EXPECT_EQ(cell::split(",a,,", ','), (std::vector<std::string>{"", "a", "", ""}));
  EXPECT_EQ(cell::split("", ','), (std::vector<std::string>{""}));
  EXPECT_EQ(cell::split(" 1 , 2\r", ','), (std::vector<std::string>{" 1 ", " 2\r"}));
  EXPECT_EQ(cell::split(" 1 , 2\r", ',', true), (std::vector<std::string>{"1", "2"}));
}

}  // namespace
