// The phase-1 outcomes the scene must reproduce (the paper, section 2.3): the guarded move
// succeeds from small lateral offsets and jams from 4 mm; active compliance succeeds up to
// 4 mm. Fixed seeds; each run prints its figures.
#include <gtest/gtest.h>

#include <cstdio>
#include <memory>

#include "harness.hpp"

using namespace cell::sim;
using namespace cell::sim::harness;

namespace {

RunResult run(Strategy s, double offset_mm) {
  static const auto scene = std::make_shared<const SceneModel>(scene_path());
  RunParams p;
  p.strategy = s;
  p.offset_x = offset_mm * 1e-3;
  const RunResult r = run_phase1(scene, p, default_sim_config());
  std::printf("%s %.1f mm: %s, t = %.2f s, peak |F| = (%.1f %.1f %.1f) N, peak Fz above the "
              "seat %.1f N, plug z = %.4f m, %.1fx real time\n",
              s == Strategy::guarded ? "guarded" : "active compliance", offset_mm,
              r.outcome.c_str(), r.time, r.peak_force.x(), r.peak_force.y(), r.peak_force.z(),
              r.peak_fz_before_seat, r.final_plug.z(), (r.time + p.tare_time) / r.wall_time);
  return r;
}

}  // namespace

TEST(Phase1, GuardedMoveFrom1mmSeatsThePlug) {
  const RunResult r = run(Strategy::guarded, 1.0);
  EXPECT_TRUE(r.success) << r.outcome;
  EXPECT_NEAR(r.final_plug.z(), kSeatZ, 0.001);
  // the snap-in force of the paper (~80 N)
  EXPECT_GT(r.peak_fz_before_seat, 60.0);
  EXPECT_LT(r.peak_fz_before_seat, 100.0);
  EXPECT_LT(r.time, 20.0);
}

TEST(Phase1, GuardedMoveFrom4mmJamsAboveTheSeat) {
  const RunResult r = run(Strategy::guarded, 4.0);
  EXPECT_FALSE(r.success) << r.outcome;
  EXPECT_GT(r.final_plug.z(), kSeatZ + 0.001);
  // stopped on force (the guard), not by a timeout
  EXPECT_GE(r.peak_fz_before_seat, 100.0);
  EXPECT_LT(r.time, 20.0);
}

TEST(Phase1, ActiveComplianceFrom3mmSeatsThePlug) {
  const RunResult r = run(Strategy::active_compliance, 3.0);
  EXPECT_TRUE(r.success) << r.outcome;
  EXPECT_NEAR(r.final_plug.z(), kSeatZ, 0.001);
  EXPECT_LT(r.time, 20.0);
}

TEST(Phase1, ActiveComplianceFrom4mmSeatsThePlug) {
  const RunResult r = run(Strategy::active_compliance, 4.0);
  EXPECT_TRUE(r.success) << r.outcome;
  EXPECT_NEAR(r.final_plug.z(), kSeatZ, 0.001);
  EXPECT_LT(r.time, 20.0);
}
