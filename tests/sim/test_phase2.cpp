// Phase 2 (the paper, section 2.4) in the in-process cell, deploy/config/cell-sim-phase2.yaml
// and deploy/scenes/phase2/scene.xml: from the same start (the filter's tip just before the
// manifold's front face, beside the mouth) and the same rough direction, the C-surface
// controller inserts the filter through the curved passage, turning it; the tool-frame
// hybrid fails where the tip meets a face whose normal lies along the filter's axis (the
// paper's Figure 5) and the fixed-frame hybrid fails; each failure is detected, the robot
// stopped and the force relaxes. Fixed seeds. Writes the c-surface run as CSV for plotting.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>

#include "cell/evaluation/in_process_cell.hpp"

using namespace cell;
using namespace cell::evaluation;

namespace {

// deploy/scenes/phase2/scene.xml (base frame)
constexpr double kFrontX = 0.55;                    ///< the manifold's front face
constexpr double kSensorX = 0.60, kSensorY = 0.05;  ///< F/T sensor origin (body 'table')
constexpr uint64_t kSeed = 21;

std::string config_path() { return std::string(CELL_CONFIG_DIR) + "/cell-sim-phase2.yaml"; }

InProcessCell& shared_cell() {
  static InProcessCell c(config_path());
  return c;
}

struct Phase2Run {
  TaskResult result;
  Trace trace;
  Pose start;
  double relaxed_force = 0.0;  ///< |F| 0.5 s after the end [N]
  double drift_after = 0.0;    ///< [m] measured motion in the 0.5 s after the end
  double tip_x = 0.0;          ///< [m] the filter's extremity at the end (ground truth)
};

Phase2Run run(const std::string& strategy, uint64_t seed = kSeed) {
  InProcessCell& c = shared_cell();
  c.reset(seed);
  Phase2Run r;
  r.start = c.pose();
  r.result = c.run_task(strategy, {}, 120.0, &r.trace);
  const Pose end = c.pose();
  c.idle(0.5);
  r.relaxed_force = c.wrench().wrench.force.norm();
  r.drift_after = (c.pose() - end).head<2>().norm();
  r.tip_x = c.sim().body_position("filter").x() + 0.10 * std::cos(c.pose()(3));  // ground truth
  const TaskResult& t = r.result;
  std::printf(
      "%-12s %-9s t = %6.2f s  peak |F| = (%5.1f %5.1f) N |Mz|sensor = %5.2f N*m  final (x, y, theta) = "
      "(%.4f m, %.4f m, %+.3f rad)  |F| end %.1f N, 0.5 s later %.2f N  %.0fx real time\n  %s\n",
      strategy.c_str(), to_string(t.state), t.time, t.peak_force(0), t.peak_force(1), t.peak_torque(2), t.final_pose(0),
      t.final_pose(1), t.final_pose(3), t.final_force.norm(), r.relaxed_force, t.time / t.wall_time, t.reason.c_str());
  return r;
}

double mz_grasp(const TraceRow& row) {
  // torque about the grasp point (the TCP) from the torque about the sensor origin
  return row.mz - ((row.x - kSensorX) * row.fy - (row.y - kSensorY) * row.fx);
}

void write_csv(const Trace& trace, const std::string& path) {
  std::ofstream f(path);
  f << "t,x,y,theta,fx,fy,mz,mz_sensor,vx,vy,wz\n";
  for (std::size_t i = 0; i < trace.size(); i += 10) {  // 100 Hz is plenty for a plot
    const TraceRow& r = trace[i];
    f << r.t << ',' << r.x << ',' << r.y << ',' << r.theta << ',' << r.fx << ',' << r.fy << ',' << mz_grasp(r) << ','
      << r.mz << ',' << r.vx << ',' << r.vy << ',' << r.wz << '\n';
  }
}

void expect_stopped(const Phase2Run& r) {
  EXPECT_EQ(r.result.final_command, control::CommandKind::stop);
  EXPECT_EQ(r.result.final_mode, motion::Mode::stopped);
  EXPECT_LT(r.drift_after, 2e-4) << "the robot kept moving after the task ended";
  EXPECT_LT(r.relaxed_force, 0.5 * std::max(1.0, r.result.final_force.norm()) + 5.0);
}

}  // namespace

TEST(Phase2, CSurfaceInsertsTheFilterTurningIt) {
  const Phase2Run r = run("c-surface");
  write_csv(r.trace, std::string(CELL_TRACE_DIR) + "/phase2_c-surface.csv");
  ASSERT_TRUE(r.result.succeeded()) << r.result.reason;
  EXPECT_NE(r.result.reason.find("reached the front"), std::string::npos) << r.result.reason;
  // ground truth: the grasp point (the jaws' centre) within 15 mm of the front face, the
  // filter's tip (0.10 m ahead) deep in the passage, not beside it
  const auto grasp = shared_cell().sim().body_position("filter");
  EXPECT_GT(grasp.x(), kFrontX - 0.015);
  EXPECT_LT(grasp.x(), kFrontX);
  const double th = r.result.final_pose(3);
  const double tip_x = grasp.x() + 0.10 * std::cos(th), tip_y = grasp.y() + 0.10 * std::sin(th);
  EXPECT_GT(tip_x, kFrontX + 0.08);
  EXPECT_GT(tip_y, -0.016);  // inside the passage's outer wall side of the mouth and beyond
  // theta: from its lowest to its highest value, a straight line in time (an arc of circle)
  std::size_t lo = 0, hi = 0;
  for (std::size_t i = 0; i < r.trace.size(); ++i) {
    if (r.trace[i].theta < r.trace[lo].theta) lo = i;
    if (r.trace[i].theta > r.trace[hi].theta) hi = i;
  }
  ASSERT_GT(hi, lo + 1000) << "theta did not rise during the insertion";
  double st = 0, sth = 0, stt = 0, stth = 0, sthth = 0;
  const double n = double(hi - lo + 1);
  for (std::size_t i = lo; i <= hi; ++i) {
    const double t = r.trace[i].t, v = r.trace[i].theta;
    st += t, sth += v, stt += t * t, stth += t * v, sthth += v * v;
  }
  const double cov = stth / n - st * sth / (n * n), vt = stt / n - st * st / (n * n),
               vv = sthth / n - sth * sth / (n * n);
  const double r2 = cov * cov / (vt * vv), slope = cov / vt;
  std::printf(
      "  theta: %+.3f rad at %.2f s (the initial negative turn of the paper's Figure 6) to %+.3f rad at %.2f s, "
      "%.4f rad/s, linear fit R^2 = %.3f; trace %s/phase2_c-surface.csv\n",
      r.trace[lo].theta, r.trace[lo].t, r.trace[hi].theta, r.trace[hi].t, slope, r2, CELL_TRACE_DIR);
  EXPECT_GT(r.trace[hi].theta - r.trace[lo].theta, 0.1);
  EXPECT_GT(r2, 0.95);
  // the robot stopped at the end, holding (the jaws rest on the face with the wrist's spring)
  expect_stopped(r);
}

TEST(Phase2, SameSeedSameOutcome) {
  const Phase2Run a = run("c-surface", 5), b = run("c-surface", 5);
  EXPECT_EQ(a.result.state, b.result.state);
  EXPECT_EQ(a.result.time, b.result.time);
  EXPECT_EQ(a.result.final_pose, b.result.final_pose);
  EXPECT_TRUE(a.result.succeeded()) << a.result.reason;
}

TEST(Phase2, HybridToolFailsAgainstTheFace) {
  const Phase2Run r = run("hybrid-tool");
  write_csv(r.trace, std::string(CELL_TRACE_DIR) + "/phase2_hybrid-tool.csv");
  EXPECT_EQ(r.result.state, TaskState::failed) << r.result.reason;
  // the Figure 5 situation: the tip against the face, pushed along the filter's axis
  EXPECT_NE(r.result.reason.find("pushing against an obstacle"), std::string::npos) << r.result.reason;
  EXPECT_LT(r.tip_x, kFrontX + 0.001) << "the tip is not against the face";
  expect_stopped(r);
}

TEST(Phase2, HybridFixedFails) {
  const Phase2Run r = run("hybrid-fixed");
  write_csv(r.trace, std::string(CELL_TRACE_DIR) + "/phase2_hybrid-fixed.csv");
  EXPECT_EQ(r.result.state, TaskState::failed) << r.result.reason;
  expect_stopped(r);
}
