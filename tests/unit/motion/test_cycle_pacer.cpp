// Unit tests of cell/motion/cycle_pacer.hpp: when cell-motion's servo cycles. A small model
// of cell-motion's loop (wait for a command or the window's close, sleep to the cycle's due
// time, apply every command there) runs against streams of command arrival times, with no
// sleeping: time is what the pacer says.

#include "cell/motion/cycle_pacer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <functional>
#include <random>
#include <vector>

#include "unit_support.hpp"

namespace cell::motion {
namespace {

constexpr int64_t kUs = 1000;
constexpr int64_t kMs = 1000 * kUs;

CyclePacerConfig pacer_config(int64_t early_us = 100, int64_t late_us = 200) {
  CyclePacerConfig c;
  c.period_ns = kMs;
  c.early_ns = early_us * kUs;
  c.late_ns = late_us * kUs;
  return c;
}

struct LoopRun {
  std::vector<int64_t> cycles;      ///< when each cycle ran
  std::vector<int64_t> applied_at;  ///< per command: the cycle that applied it
  std::vector<int64_t> offsets;     ///< the pacer's arrival offset after each command cycle
};

/// cell-motion's loop against `arrivals` (sorted), until `end_ns`: it waits until the newest
/// waiting command is due, or a newer one arrives, or the window closes; `late_by(n)` is how
/// late the loop wakes for cycle n (the machine's wake-up jitter).
LoopRun run_loop(
    CyclePacer& pacer, const std::vector<int64_t>& arrivals, int64_t end_ns,
    const std::function<int64_t(size_t)>& late_by = [](size_t) { return int64_t(0); }) {
  LoopRun r;
  r.applied_at.assign(arrivals.size(), -1);
  size_t next = 0;  // the first command not applied yet
  int64_t previous = 0;
  while (previous < end_ns) {
    int64_t now = previous;
    int64_t t;
    for (;;) {
      size_t waiting = next;  // commands arrived by `now`
      while (waiting < arrivals.size() && arrivals[waiting] <= now) ++waiting;
      const int64_t due = waiting > next ? pacer.due_ns(arrivals[waiting - 1]) : pacer.closes_ns();
      if (waiting < arrivals.size() && arrivals[waiting] < due) {
        now = arrivals[waiting];
        continue;
      }
      t = std::max(due, now);
      break;
    }
    t += late_by(r.cycles.size());
    bool applied = false;
    while (next < arrivals.size() && arrivals[next] <= t) {
      pacer.command_applied(arrivals[next]);
      r.applied_at[next++] = t;
      applied = true;
    }
    r.cycles.push_back(t);
    pacer.cycle_done(t);
    if (applied) r.offsets.push_back(pacer.last_offset_ns());
    previous = t;
  }
  return r;
}

std::vector<int64_t> periods(const std::vector<int64_t>& cycles, size_t from = 1) {
  std::vector<int64_t> p;
  for (size_t i = std::max<size_t>(from, 1); i < cycles.size(); ++i) p.push_back(cycles[i] - cycles[i - 1]);
  return p;
}

/// A 1 kHz command stream: sample k measured at k ms, arriving `base` later plus a
/// right-skewed delay (most small, some hundreds of us, as the bench sees on a busy VM).
std::vector<int64_t> chain_stream(int64_t from_ns, int n, int64_t base_ns, unsigned seed) {
  std::mt19937 rng(seed);
  std::exponential_distribution<double> tail(1.0 / 60e3);  // mean 60 us
  std::vector<int64_t> a;
  for (int k = 0; k < n; ++k) a.push_back(from_ns + k * kMs + base_ns + int64_t(tail(rng)));
  std::sort(a.begin(), a.end());
  return a;
}

TEST(CyclePacer, WithoutCommandsCyclesExactlyEveryPeriod) {
  CyclePacer pacer(pacer_config(), 0);
  const LoopRun r = run_loop(pacer, {}, 100 * kMs);
  ASSERT_GE(r.cycles.size(), 99u);
  EXPECT_EQ(r.cycles.front(), kMs);
  for (int64_t p : periods(r.cycles)) EXPECT_EQ(p, kMs);
  EXPECT_FALSE(pacer.locked());
}

TEST(CyclePacer, TheFirstCommandRunsAtItsArrivalAndLocksTheGrid) {
  CyclePacer pacer(pacer_config(), 0);
  // a stream starting at 10.3 ms, exactly periodic
  std::vector<int64_t> a;
  for (int k = 0; k < 50; ++k) a.push_back(10 * kMs + 300 * kUs + k * kMs);
  const LoopRun r = run_loop(pacer, a, 60 * kMs);
  EXPECT_TRUE(pacer.locked());
  for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(r.applied_at[i], a[i]) << "command " << i << " waited";
}

TEST(CyclePacer, ABusyChainKeepsThePeriodWithinTheWindowAndMostCommandsWaitForNothing) {
  const CyclePacerConfig c = pacer_config(100, 200);
  CyclePacer pacer(c, 0);
  const std::vector<int64_t> a = chain_stream(5 * kMs, 5000, 250 * kUs, 11);
  const LoopRun r = run_loop(pacer, a, 5010 * kMs);
  // once locked (the first command), every period within P -/+ (early + late)
  const int64_t bound = c.early_ns + c.late_ns + c.slew_ns;
  size_t first_locked = 0;
  while (r.cycles[first_locked] < a.front()) ++first_locked;
  for (int64_t p : periods(r.cycles, first_locked + 1)) {
    EXPECT_LE(p, kMs + bound);
    EXPECT_GE(p, kMs - bound);
  }
  // one command per cycle, none lost, and nine in ten applied at their arrival
  size_t at_arrival = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    ASSERT_GE(r.applied_at[i], a[i]);
    if (r.applied_at[i] == a[i]) ++at_arrival;
  }
  EXPECT_GT(double(at_arrival) / double(a.size()), 0.9);
  // the grid sits at the median arrival: offsets balance around zero
  const std::vector<int64_t> settled(r.offsets.begin() + 500, r.offsets.end());
  const auto late = std::count_if(settled.begin(), settled.end(), [](int64_t o) { return o > 0; });
  EXPECT_NEAR(double(late) / double(settled.size()), 0.5, 0.05);
}

TEST(CyclePacer, AnEarlyCommandWaitsForItsWindowAndALateOneForTheNext) {
  const CyclePacerConfig c = pacer_config(100, 200);
  CyclePacer pacer(c, 0);
  std::vector<int64_t> a;
  for (int k = 0; k < 200; ++k) a.push_back(2 * kMs + k * kMs);  // locks the grid at 2 ms + k ms
  a.push_back(202 * kMs - 400 * kUs);                            // 400 us early for slot 202 ms
  a.push_back(203 * kMs + 450 * kUs);                            // 450 us late for slot 203 ms
  for (int k = 204; k < 210; ++k) a.push_back(k * kMs);
  const LoopRun r = run_loop(pacer, a, 212 * kMs);
  // (each command off its slot moves the grid by the slew, 2 us: hence the tolerances)
  EXPECT_NEAR(double(r.applied_at[200]), double(202 * kMs - c.early_ns), double(2 * c.slew_ns))
      << "the early command runs at its window's opening";
  // the late one missed slot 203, which closed without a command ...
  const auto slot_203 = std::find_if(r.cycles.begin(), r.cycles.end(), [](int64_t t) { return t > 203 * kMs; });
  ASSERT_NE(slot_203, r.cycles.end());
  EXPECT_NEAR(double(*slot_203), double(203 * kMs + c.late_ns), double(2 * c.slew_ns));
  EXPECT_LT(*slot_203, a[201]);
  // ... and is applied in slot 204's window with slot 204's own command, at its arrival
  EXPECT_EQ(r.applied_at[201], a[202]);
  EXPECT_EQ(r.applied_at[202], a[202]);
  for (size_t i = 203; i < a.size(); ++i) EXPECT_EQ(r.applied_at[i], a[i]) << "command " << i << " waited";
}

TEST(CyclePacer, WithTheDefaultWindowsALateCommandGoesWithTheNextSlotsOwn) {
  // defaults: the window is [-0.2, +0.5] ms, so the gap between a window's close and the next
  // one's opening is 0.3 ms; a command in its first half is late for its slot
  CyclePacer pacer(CyclePacerConfig{}, 0);
  std::vector<int64_t> a;
  for (int k = 0; k < 200; ++k) a.push_back(2 * kMs + k * kMs);  // locks the grid at 2 ms + k ms
  a.push_back(202 * kMs + 600 * kUs);                            // 0.6 ms after slot 202: missed its window
  for (int k = 203; k < 210; ++k) a.push_back(k * kMs);
  const LoopRun r = run_loop(pacer, a, 212 * kMs);
  EXPECT_EQ(r.applied_at[200], a[201]) << "applied with slot 203's own command, at its arrival";
  for (size_t i = 201; i < a.size(); ++i) EXPECT_EQ(r.applied_at[i], a[i]) << "command " << i << " waited";
}

TEST(CyclePacer, ALockQuantileMakesThatShareOfTheCommandsComeBeforeTheirSlot) {
  for (const double q : {0.5, 0.9}) {
    CyclePacerConfig c = pacer_config(0, 0);  // strictly fixed rate: a late command waits a period
    c.lock_quantile = q;
    CyclePacer pacer(c, 0);
    const std::vector<int64_t> a = chain_stream(5 * kMs, 20000, 250 * kUs, 5);
    const LoopRun r = run_loop(pacer, a, 20010 * kMs);
    // a command before its slot's grid point is applied there (a wait under half a period),
    // one after it waits for the next
    size_t in_time = 0, n = 0;
    for (size_t i = 5000; i < a.size(); ++i, ++n)
      if (r.applied_at[i] - a[i] < kMs / 2) ++in_time;
    EXPECT_NEAR(double(in_time) / double(n), q, 0.05) << "lock quantile " << q;
  }
}

TEST(CyclePacer, ZeroWindowsMakeAStrictlyFixedRateServoAtTheStreamsPhase) {
  CyclePacer pacer(pacer_config(0, 0), 0);
  const std::vector<int64_t> a = chain_stream(5 * kMs, 2000, 250 * kUs, 3);
  const LoopRun r = run_loop(pacer, a, 2010 * kMs);
  size_t first_locked = 0;
  while (r.cycles[first_locked] < a.front()) ++first_locked;
  // the grid slews by at most 2 us a cycle toward the stream's phase, and otherwise is fixed
  for (int64_t p : periods(r.cycles, first_locked + 1)) EXPECT_LE(std::abs(p - kMs), 2 * kUs);
}

TEST(CyclePacer, TwoCommandsASlotKeepTheGridAtThePeriod) {
  // a 2 kHz stream: each slot applies one early and one late command, which balance out
  // (the grid neither drifts nor makes the commands wait more and more); one servo cycle a
  // period applies both, the older one superseded
  const CyclePacerConfig c = pacer_config(100, 200);
  CyclePacer pacer(c, 0);
  std::vector<int64_t> a;
  for (int k = 0; k < 8000; ++k) a.push_back(5 * kMs + 300 * kUs + k * kMs / 2);
  const LoopRun r = run_loop(pacer, a, 4005 * kMs);
  // the second half of the stream, up to its last command
  std::vector<int64_t> p = periods(r.cycles, r.cycles.size() / 2);
  while (!p.empty() && r.cycles[r.cycles.size() / 2 + p.size() - 1] > a.back()) p.pop_back();
  double mean = 0;
  for (int64_t x : p) mean += double(x);
  mean /= double(p.size());
  EXPECT_NEAR(mean, double(kMs), 100.0) << "the grid drifts";
  int64_t worst_wait = 0;
  for (size_t i = a.size() / 2; i < a.size(); ++i) worst_wait = std::max(worst_wait, r.applied_at[i] - a[i]);
  EXPECT_LE(worst_wait, kMs) << "a command waited more than a period";
}

TEST(CyclePacer, AStalledLoopSkipsAheadInsteadOfRunningCyclesBackToBack) {
  CyclePacer pacer(pacer_config(), 0);
  std::vector<int64_t> a;
  for (int k = 0; k < 100; ++k) a.push_back(kMs + k * kMs);
  // the machine stalls 7.5 ms before cycle 30
  const LoopRun r = run_loop(pacer, a, 100 * kMs, [](size_t n) { return n == 30 ? int64_t(7500 * kUs) : int64_t(0); });
  EXPECT_EQ(pacer.skipped(), 1u);
  for (int64_t p : periods(r.cycles, 32)) EXPECT_GE(p, kMs - 300 * kUs) << "cycles bunched after the stall";
}

TEST(CyclePacer, UnlocksAfterTheStreamStopsAndRelocksOnTheNextCommand) {
  CyclePacer pacer(pacer_config(), 0);
  std::vector<int64_t> a;
  for (int k = 0; k < 20; ++k) a.push_back(kMs + k * kMs);
  a.push_back(200 * kMs + 550 * kUs);  // a new stream, at another phase
  const LoopRun r = run_loop(pacer, a, 210 * kMs);
  EXPECT_TRUE(pacer.locked());
  EXPECT_EQ(r.applied_at.back(), a.back()) << "after the pause the first command runs at once";
  // in the pause the grid ran free: exact periods
  const auto pause_begin = std::upper_bound(r.cycles.begin(), r.cycles.end(), 90 * kMs);
  const auto pause_end = std::lower_bound(r.cycles.begin(), r.cycles.end(), 199 * kMs);
  for (auto it = pause_begin + 1; it < pause_end; ++it) EXPECT_EQ(*it - *(it - 1), kMs);
}

TEST(CyclePacer, ConfigurationNamesABadWindow) {
  const auto motion = [](const std::string& body) {
    return ConfigNode::parse("motion:\n" + body, "cell.yaml").section("motion");
  };
  const CyclePacerConfig c = cycle_pacer_config_from_config(motion("  phase_window_early: 0.00005\n"), 0.001);
  EXPECT_EQ(c.early_ns, 50 * kUs);
  EXPECT_EQ(c.late_ns, 500 * kUs);
  EXPECT_DOUBLE_EQ(c.lock_quantile, 0.5);
  EXPECT_CONTAINS(
      test::error_of<ConfigError>([&] { cycle_pacer_config_from_config(motion("  phase_lock_quantile: 1\n"), 0.001); }),
      "motion.phase_lock_quantile");
  const std::string e = test::error_of<ConfigError>(
      [&] { cycle_pacer_config_from_config(motion("  phase_window_late: 0.0006\n"), 0.001); });
  EXPECT_CONTAINS(e, "motion.phase_window_late");
  EXPECT_CONTAINS(e, "[0, 0.0005]");
  EXPECT_CONTAINS(e, "rate_hz 1000");
}

}  // namespace
}  // namespace cell::motion
