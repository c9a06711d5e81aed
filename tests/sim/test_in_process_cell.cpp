// The in-process cell (cell::evaluation) against Phase 1 with the real strategies and the
// defaults of deploy/config/cell-sim.yaml: the outcomes the paper reports (section 2.3)
// and the multi-process test shows, deterministic for a seed. Prints each run's figures
// and the simulation speed.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstring>

#include "cell/evaluation/in_process_cell.hpp"

using namespace cell;
using namespace cell::evaluation;

namespace {

// deploy/scenes/phase1/scene.xml: the pins' axis and the TCP height of the seated plug
constexpr double kPinsX = 0.55, kPinsY = 0.0, kSeatZ = 0.04, kStartZ = 0.065;
constexpr uint64_t kSeed = 7;

std::string config_path() { return std::string(CELL_CONFIG_DIR) + "/cell-sim.yaml"; }

InProcessCell& shared_cell() {
  static InProcessCell c(config_path());
  return c;
}

void print(const TaskResult& r, double offset_mm) {
  std::printf(
      "%-18s %.1f mm: %-9s t = %6.2f s  peak |F| = (%5.1f %5.1f %5.1f) N  final z = %.4f m  "
      "%.0fx real time\n  %s\n",
      r.strategy.c_str(), offset_mm, to_string(r.state), r.time, r.peak_force(0), r.peak_force(1), r.peak_force(2),
      r.final_pose(2), r.time / r.wall_time, r.reason.c_str());
}

TaskResult insert_in(InProcessCell& c, const std::string& strategy, double offset_mm, uint64_t seed, Trace* trace) {
  c.reset(seed);
  const TaskResult move = c.move_to(Pose(kPinsX + offset_mm * 1e-3, kPinsY, kStartZ, 0.0), 0.05);
  EXPECT_TRUE(move.succeeded()) << move.reason;
  const TaskResult r = c.run_task(strategy, {{"seat_z", kSeatZ}}, 90.0, trace);
  print(r, offset_mm);
  return r;
}

TaskResult insert(const std::string& strategy, double offset_mm, uint64_t seed = kSeed, Trace* trace = nullptr) {
  return insert_in(shared_cell(), strategy, offset_mm, seed, trace);
}

/// The largest Fz while the plug was still more than 1 mm above the seat: the snap-in.
double peak_fz_before_seat(const Trace& trace) {
  double peak = 0.0;
  for (const auto& row : trace)
    if (row.z > kSeatZ + 0.001) peak = std::max(peak, row.fz);
  return peak;
}

/// Ground truth: the plug body's origin is its bottom face.
double plug_z() { return shared_cell().sim().body_position("plug").z(); }

}  // namespace

TEST(InProcessCell, LoadsTheServicesConfiguration) {
  const CellConfig c = cell_config_from_file(config_path());
  EXPECT_EQ(c.sensor.tare_samples, 200);
  EXPECT_DOUBLE_EQ(c.robot.tool_length, 0.12);
  EXPECT_EQ(c.force.defaults.count("guarded"), 1u);
  EXPECT_DOUBLE_EQ(c.force.limits.force_limit, 200.0);
}

TEST(InProcessCell, ResetTaresAtRestAndHolds) {
  InProcessCell& c = shared_cell();
  c.reset(kSeed);
  EXPECT_TRUE(c.wrench().tared);
  EXPECT_LT(c.wrench().wrench.force.norm(), 0.5);
  EXPECT_EQ(c.servo().mode(), motion::Mode::hold);
  const Pose before = c.pose();
  c.idle(0.2);
  EXPECT_LT((c.pose() - before).norm(), 1e-5);
}

TEST(InProcessCell, RejectsAnUnknownStrategyOrParameter) {
  InProcessCell& c = shared_cell();
  c.reset(kSeed);
  EXPECT_EQ(c.run_task("no-such", {}, 1.0).state, TaskState::rejected);
  EXPECT_EQ(c.run_task("guarded", {{"speed", -1.0}}, 1.0).state, TaskState::rejected);
}

TEST(InProcessCell, GuardedMoveFrom1mmSeatsThePlug) {
  Trace trace;
  const TaskResult r = insert("guarded", 1.0, kSeed, &trace);
  EXPECT_TRUE(r.succeeded()) << r.reason;
  EXPECT_NEAR(r.final_pose(2), kSeatZ, 0.0015);
  EXPECT_NEAR(plug_z(), kSeatZ, 0.001);
  EXPECT_EQ(r.final_command, control::CommandKind::stop);
  // the snap-in force of the paper (~80 N)
  EXPECT_GT(peak_fz_before_seat(trace), 60.0);
  EXPECT_LT(peak_fz_before_seat(trace), 100.0);
  EXPECT_LT(r.time, 20.0);
}

TEST(InProcessCell, GuardedMoveFrom4mmJams) {
  const TaskResult r = insert("guarded", 4.0);
  EXPECT_EQ(r.state, TaskState::failed) << r.reason;
  EXPECT_NE(r.reason.find("jammed"), std::string::npos) << r.reason;
  EXPECT_GT(r.final_pose(2), kSeatZ + 0.0015);
  EXPECT_GT(plug_z(), kSeatZ + 0.001);
  EXPECT_EQ(r.final_command, control::CommandKind::stop);
  // stopped on force (the guard), not by a timeout
  EXPECT_GE(r.peak_force(2), 100.0);
  EXPECT_LT(r.time, 20.0);
}

TEST(InProcessCell, ActiveComplianceFrom3mmSeatsThePlug) {
  const TaskResult r = insert("active-compliance", 3.0);
  EXPECT_TRUE(r.succeeded()) << r.reason;
  EXPECT_NEAR(r.final_pose(2), kSeatZ, 0.0015);
  EXPECT_NEAR(plug_z(), kSeatZ, 0.001);
  EXPECT_LT(r.time, 20.0);
}

TEST(InProcessCell, ActiveComplianceFrom4mmSeatsThePlug) {
  const TaskResult r = insert("active-compliance", 4.0);
  EXPECT_TRUE(r.succeeded()) << r.reason;
  EXPECT_NEAR(plug_z(), kSeatZ, 0.001);
  EXPECT_LT(r.time, 20.0);
}

TEST(InProcessCell, SameSeedSameRunBitForBit) {
  Trace a, b, c;
  const TaskResult ra = insert("active-compliance", 2.0, 11, &a);
  const TaskResult rb = insert("active-compliance", 2.0, 11, &b);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(TraceRow)), 0);
  EXPECT_EQ(ra.reason, rb.reason);
  EXPECT_EQ(ra.time, rb.time);
  EXPECT_EQ(ra.peak_force, rb.peak_force);
  EXPECT_EQ(ra.final_pose, rb.final_pose);
  // another seed: other noise, so other samples
  insert("active-compliance", 2.0, 12, &c);
  const std::size_t n = std::min(a.size(), c.size());
  EXPECT_FALSE(n == a.size() && n == c.size() && std::memcmp(a.data(), c.data(), n * sizeof(TraceRow)) == 0);
}

TEST(InProcessCell, ACellResetAfterARunRunsAsANewOne) {
  // cell-eval resets one cell per thread between trials instead of building a new one
  Trace reused, fresh;
  insert("guarded", 4.0, 3, nullptr);  // leaves the shared cell after a jam, contacts and all
  const TaskResult a = insert("active-compliance", 2.0, 11, &reused);
  InProcessCell new_cell(config_path());
  const TaskResult b = insert_in(new_cell, "active-compliance", 2.0, 11, &fresh);
  ASSERT_EQ(reused.size(), fresh.size());
  EXPECT_EQ(std::memcmp(reused.data(), fresh.data(), reused.size() * sizeof(TraceRow)), 0);
  EXPECT_EQ(a.time, b.time);
  EXPECT_EQ(a.final_pose, b.final_pose);
}
