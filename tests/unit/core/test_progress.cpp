// Unit tests of cell/core/progress.hpp: done of total, elapsed, time left; one rewritten line
// on a terminal, a bounded number of plain lines otherwise, nothing when quiet. Time is driven
// through the clock argument.

#include "cell/core/progress.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

namespace cell {
namespace {

TEST(Progress, TheLineSaysDoneOfTotalElapsedAndTheTimeLeftAtTheRateSoFar) {
  EXPECT_EQ(Progress::format("cell-eval", "trials", 30, 120, 72.0),
            "cell-eval: 30/120 trials, 1 min 12 s elapsed, about 3 min 36 s left");
  EXPECT_EQ(Progress::format("cell-eval", "trials", 0, 120, 1.0), "cell-eval: 0/120 trials, 1 s elapsed");
  EXPECT_EQ(Progress::format("cell-eval", "trials", 120, 120, 4000.0),
            "cell-eval: 120/120 trials, 1 h 06 min elapsed, done");
  // an unknown total: a count, no estimate
  EXPECT_EQ(Progress::format("cell-bench", "samples", 7, 0, 3.0), "cell-bench: 7 samples, 3 s elapsed");
}

TEST(Progress, DurationsReadAsSecondsMinutesOrHours) {
  EXPECT_EQ(Progress::format_duration(0.4), "0 s");
  EXPECT_EQ(Progress::format_duration(59.4), "59 s");
  EXPECT_EQ(Progress::format_duration(125), "2 min 05 s");
  EXPECT_EQ(Progress::format_duration(3 * 3600 + 7 * 60), "3 h 07 min");
  EXPECT_EQ(Progress::format_duration(-1), "0 s");
}

std::vector<std::string> lines_of(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

TEST(Progress, OffATerminalItWritesPlainLinesAtMostOncePerIntervalAndTheLastOne) {
  double now = 100.0;
  std::ostringstream out;
  {
    Progress p("cell-eval", "trials", 100,
               Progress::Options{false, false, std::chrono::duration<double>(0.2), std::chrono::duration<double>(10.0)},
               out, [&] { return now; });
    for (int i = 0; i < 100; ++i) {
      now += 0.5;  // 50 s in all: a line at the first trial, then every 10 s
      p.advance();
    }
    p.finish();
  }
  const auto lines = lines_of(out.str());
  EXPECT_EQ(out.str().find('\r'), std::string::npos);
  ASSERT_EQ(lines.size(), 6u) << out.str();
  EXPECT_EQ(lines.front(), "cell-eval: 1/100 trials, 1 s elapsed, about 50 s left");
  EXPECT_EQ(lines.back(), "cell-eval: 100/100 trials, 50 s elapsed, done");
}

TEST(Progress, OnATerminalItRewritesOneLineAndEndsItOnFinish) {
  double now = 0.0;
  std::ostringstream out;
  Progress p("cell-bench", "steps", 12, Progress::Options{false, true}, out, [&] { return now; });
  for (int i = 0; i < 12; ++i) {
    now += 1.0;
    p.advance();
  }
  p.finish();
  p.finish();  // once only
  const std::string s = out.str();
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 1);
  EXPECT_EQ(s.back(), '\n');
  EXPECT_EQ(std::count(s.begin(), s.end(), '\r'), 13);  // every advance (1 s > 0.2 s) and the final
  const std::string last = s.substr(s.rfind('\r') + 1);
  EXPECT_EQ(last.substr(0, last.find_last_not_of(" \n") + 1), "cell-bench: 12/12 steps, 12 s elapsed, done");
}

TEST(Progress, AShorterLineOnATerminalBlanksTheRestOfTheLongerOne) {
  double now = 0.0;
  std::ostringstream out;
  Progress p("x", "steps", 10, Progress::Options{false, true}, out, [&] { return now; });
  now = 65;
  p.set(1);  // "x: 1/10 steps, 1 min 05 s elapsed, about 9 min 45 s left"
  const std::size_t first = out.str().size() - 1;
  now = 66;
  p.set(10);  // "x: 10/10 steps, 1 min 06 s elapsed, done" + blanks
  const std::string second = out.str().substr(first + 1);
  EXPECT_EQ(second.size(), first + 1);
  EXPECT_EQ(second.find_last_not_of(' '), std::string("\rx: 10/10 steps, 1 min 06 s elapsed, done").size() - 1);
}

TEST(Progress, QuietWritesNothing) {
  std::ostringstream out;
  {
    Progress p("cell-eval", "trials", 3, Progress::Options{true, true}, out);
    p.advance(3);
  }
  EXPECT_EQ(out.str(), "");
}

TEST(Progress, ConcurrentAdvancesAreAllCounted) {
  double now = 0.0;  // time stands still: only the final line is written after the first
  std::ostringstream out;
  Progress p("cell-eval", "trials", 4000, Progress::Options{false, false}, out, [&] { return now; });
  std::vector<std::thread> threads;
  for (int t = 0; t < 4; ++t)
    threads.emplace_back([&] {
      for (int i = 0; i < 1000; ++i) p.advance();
    });
  for (auto& t : threads) t.join();
  now = 8.0;
  p.finish();
  const auto lines = lines_of(out.str());
  ASSERT_EQ(lines.size(), 2u) << out.str();
  EXPECT_EQ(lines.back(), "cell-eval: 4000/4000 trials, 8 s elapsed, done");
}

}  // namespace
}  // namespace cell
