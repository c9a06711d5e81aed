// cell-bench's text table (services/cell-bench/table.hpp): numbers as printed, a figure
// with its ratio to its floor, a missing figure, the targets.
#include <gtest/gtest.h>

#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "cell-bench/table.hpp"
#include "unit_support.hpp"

using cell::bench::Figures;
using cell::bench::fmt;

namespace {

TEST(BenchTable, FmtRoundsToTheGivenDecimalsAndShowsNaNAsADash) {
  EXPECT_EQ(fmt(12.34), "12.3");
  EXPECT_EQ(fmt(12.36), "12.4");
  EXPECT_EQ(fmt(999.6, 0), "1000");
  EXPECT_EQ(fmt(2.0, 2), "2.00");
  EXPECT_EQ(fmt(-0.04, 1), "-0.0");
  EXPECT_EQ(fmt(std::numeric_limits<double>::quiet_NaN()), "-");
}

TEST(BenchTable, RowsCarryEachTransportsFigureAndRatioAndTheTargets) {
  Figures a = {{"end_to_end.p50_us", 123.4}, {"end_to_end.ratio_p50", 2.0}, {"floor.two_hop.p99_us", 80.24}};
  Figures b = {{"end_to_end.p50_us", 250.0}, {"end_to_end.ratio_p50", 3.126}};
  cell::bench::set_targets(a);
  cell::bench::set_targets(b);
  const std::map<std::string, Figures> runs = {{"default", a}, {"shm", b}};
  cell::bench::Cyclictest idle;
  idle.ok = true;
  idle.lateness.n = 10000;
  idle.lateness.p50 = 4.4;
  idle.lateness.p99 = 12.6;
  idle.lateness.max = 250;
  idle.late_1ms = 2;
  std::ostringstream out;
  cell::bench::print_table(out, runs, {"shm", "default"}, idle, "2 CPUs (test), Linux 6.1");
  const std::string t = out.str();
  EXPECT_EQ(t.rfind("\ncell-bench on 2 CPUs (test), Linux 6.1\n", 0), 0u) << t;
  EXPECT_CONTAINS(t,
                  "cyclictest (1 kHz, SCHED_OTHER, idle): p50 4 us, p99 13 us, max 250 us, 2 of 10000 wake-ups > 1 ms "
                  "late\n\n");
  // the columns in the order asked for, not the map's
  EXPECT_CONTAINS(t, "figure [us]                                        |        shm x floor |    default x floor\n" +
                         std::string(50 + 2 * 21, '-') + "\n");
  EXPECT_CONTAINS(t,
                  "\nend to end p50                                     |      250.0   3.13x |      123.4   2.00x\n");
  // no ratio for a floor; a figure the run does not have is a dash
  EXPECT_CONTAINS(t,
                  "\nfloor two hops (round trip) p99                    |          -         |       80.2        \n");
  EXPECT_CONTAINS(t, "\n  end-to-end p50 <= 2.5 x two-hop floor p50          shm: NOT met default: met    \n");
  EXPECT_CONTAINS(t, "\n  end-to-end p99 <= 3 x two-hop floor p99            shm: NOT met default: NOT met\n");
  // the bridge's rows only with a bridged run
  EXPECT_EQ(t.find("bridge:"), std::string::npos);
}

}  // namespace
