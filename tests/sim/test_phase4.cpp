// Phase 4 (the paper, section 2.6) in the in-process cell: the "screw" primitive screws the
// plug into the manifold's thread (deploy/scenes/phase4/scene.xml, deploy/config/
// cell-sim-phase4.yaml), the grasp 2 mm off the plug's axis. After the first contact the
// axial force stays within +-2 N of its 6 N target; the lateral forces oscillate with the
// rotation angle (a sine of theta); the primitive stops at the robot's 150 deg rotation limit
// and reports the angle and the depth it screwed, which agree with the thread's pitch
// (ground truth). Fixed seeds; writes the run as CSV.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "cell/evaluation/in_process_cell.hpp"

using namespace cell;
using namespace cell::evaluation;

namespace {

// deploy/scenes/phase4/scene.xml (base frame)
constexpr double kPlugX = 0.55, kPlugY = 0.0;  ///< the plug's axis
constexpr double kGraspOffset = 0.002;         ///< [m] the socket's centre from the gripper's axis (tool x)
constexpr double kStartZ = 0.067;              ///< TCP z: the drive pins 2 mm above the plug's drive
constexpr double kPitch = 0.004;               ///< [m] per turn
constexpr double kPi = 3.14159265358979323846;
constexpr uint64_t kSeed = 41;

std::string config_path() { return std::string(CELL_CONFIG_DIR) + "/cell-sim-phase4.yaml"; }

InProcessCell& shared_cell() {
  static InProcessCell c(config_path());
  return c;
}

struct Phase4Run {
  TaskResult result;
  Trace trace;
  double thread_angle = 0.0;  ///< [rad] the plug's turn (ground truth)
  double thread_depth = 0.0;  ///< [m] the plug's advance (ground truth)
};

Phase4Run run(double dx_mm, double dy_mm, const control::NamedValues& params = {}, uint64_t seed = kSeed) {
  InProcessCell& c = shared_cell();
  c.reset(seed);
  Phase4Run r;
  // the socket's centre on the plug's axis (theta = 0: the offset is along base x), plus the error
  const TaskResult move =
      c.move_to(Pose(kPlugX - kGraspOffset + dx_mm * 1e-3, kPlugY + dy_mm * 1e-3, kStartZ, 0.0), 0.05);
  EXPECT_TRUE(move.succeeded()) << move.reason;
  const double angle0 = c.sim().joint_value("thread"), z0 = c.sim().joint_value("thread_z");
  r.result = c.run_task("screw", params, 90.0, &r.trace);
  r.thread_angle = c.sim().joint_value("thread") - angle0;
  r.thread_depth = z0 - c.sim().joint_value("thread_z");
  const TaskResult& t = r.result;
  std::printf(
      "screw (%+.1f, %+.1f) mm: %-9s t = %5.2f s  peak |F| = (%5.2f %5.2f %5.2f) N |M| = (%.2f %.2f %.2f) N*m  "
      "final theta = %+.1f deg  plug turned %+.1f deg, advanced %.3f mm  %.0fx real time\n  %s\n",
      dx_mm, dy_mm, to_string(t.state), t.time, t.peak_force(0), t.peak_force(1), t.peak_force(2), t.peak_torque(0),
      t.peak_torque(1), t.peak_torque(2), t.final_pose(3) * 180 / kPi, r.thread_angle * 180 / kPi, r.thread_depth * 1e3,
      t.time / t.wall_time, t.reason.c_str());
  return r;
}

void write_csv(const Trace& trace, const std::string& path) {
  std::ofstream f(path);
  f << "t,x,y,z,theta,fx,fy,fz,mz,vx,vy,vz,wz\n";
  for (std::size_t i = 0; i < trace.size(); i += 10) {
    const TraceRow& r = trace[i];
    f << r.t << ',' << r.x << ',' << r.y << ',' << r.z << ',' << r.theta << ',' << r.fx << ',' << r.fy << ',' << r.fz
      << ',' << r.mz << ',' << r.vx << ',' << r.vy << ',' << r.vz << ',' << r.wz << '\n';
  }
}

// correlation coefficient of two series
double correlation(const std::vector<double>& a, const std::vector<double>& b) {
  const double n = double(a.size());
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    sa += a[i], sb += b[i], saa += a[i] * a[i], sbb += b[i] * b[i], sab += a[i] * b[i];
  }
  const double cov = sab / n - sa * sb / (n * n);
  return cov / std::sqrt((saa / n - sa * sa / (n * n)) * (sbb / n - sb * sb / (n * n)));
}

void check_screwing(const Phase4Run& r, bool from_contact) {
  ASSERT_TRUE(r.result.succeeded()) << r.result.reason;
  // stopped at the rotation limit, the angle and the depth in the reason
  EXPECT_NE(r.result.reason.find("rotation limit reached"), std::string::npos) << r.result.reason;
  EXPECT_NE(r.result.reason.find("screwed 150"), std::string::npos) << r.result.reason;
  EXPECT_NE(r.result.reason.find("depth"), std::string::npos) << r.result.reason;
  EXPECT_NEAR(r.result.final_pose(3), -150.0 * kPi / 180.0, 0.02);
  EXPECT_EQ(r.result.final_command, control::CommandKind::stop);
  // ground truth: the plug turned with the gripper (less the socket's play) and advanced by the pitch
  EXPECT_LT(r.thread_angle, -140.0 * kPi / 180.0);
  // the axial force within +-2 N of 6 N: from the first contact (Fz first at 2 N) plus the
  // regulator's settling (0.3 s) when the start is on the axis; with a start error the first
  // contact is the pins on the drive's top, then they slip into the socket (the paper's
  // "correction of the misalignments at the beginning"), so from the first rotation
  std::size_t first = r.trace.size();
  for (std::size_t i = 0; i < r.trace.size(); ++i)
    if (from_contact ? r.trace[i].fz >= 2.0 : r.trace[i].wz != 0.0) {
      first = i;
      break;
    }
  ASSERT_LT(first, r.trace.size()) << "no axial contact or no rotation";
  const double t0 = r.trace[first].t + (from_contact ? 0.3 : 0.0);
  while (first < r.trace.size() && r.trace[first].t < t0) ++first;
  double worst = 0.0, worst_t = 0.0;
  for (std::size_t i = first; i < r.trace.size(); ++i)
    if (std::abs(r.trace[i].fz - 6.0) > worst) worst = std::abs(r.trace[i].fz - 6.0), worst_t = r.trace[i].t;
  std::printf("  from t = %.2f s (%s): max |Fz - 6 N| = %.2f N at t = %.2f s\n", t0,
              from_contact ? "first contact + 0.3 s" : "first rotation", worst, worst_t);
  EXPECT_LE(worst, 2.0);
  // the lateral forces while screwing follow the rotation: with the grasp offset along the
  // tool's x and theta decreasing, the gripper must move along (-sin theta, cos theta), and
  // the lateral law moves it along F: Fx ~ -sin theta, Fy ~ cos theta
  std::vector<double> fx, fy, s, c;
  for (std::size_t i = first; i < r.trace.size(); ++i) {
    if (r.trace[i].wz == 0.0) continue;
    fx.push_back(r.trace[i].fx), fy.push_back(r.trace[i].fy);
    s.push_back(-std::sin(r.trace[i].theta)), c.push_back(std::cos(r.trace[i].theta));
  }
  ASSERT_GT(fx.size(), 1000u);
  const double rx = correlation(fx, s), ry = correlation(fy, c);
  std::printf("  corr(Fx, -sin theta) = %.2f, corr(Fy, cos theta) = %.2f over %zu samples\n", rx, ry, fx.size());
  EXPECT_GT(rx, 0.7);
  EXPECT_GT(ry, 0.7);
}

}  // namespace

TEST(Phase4, ScrewsToTheRotationLimitOnAxis) {
  const Phase4Run r = run(0.0, 0.0);
  write_csv(r.trace, std::string(CELL_TRACE_DIR) + "/phase4_screw.csv");
  check_screwing(r, true);
  // the depth the primitive reports ~ what the thread's pitch gives for the plug's turn
  const double expected = kPitch * (-r.thread_angle) / (2 * kPi);
  std::printf("  plug: pitch x turn = %.3f mm, advanced %.3f mm; the primitive reports the tool's fall\n",
              expected * 1e3, r.thread_depth * 1e3);
  EXPECT_NEAR(r.thread_depth, expected, 0.2e-3);
}

TEST(Phase4, CorrectsAStartErrorThenScrews) {
  const Phase4Run r = run(1.0, -1.0);
  check_screwing(r, false);
}

TEST(Phase4, RegraspIsRejected) {
  InProcessCell& c = shared_cell();
  c.reset(kSeed);
  EXPECT_EQ(c.run_task("screw", {{"regrasp", 1.0}}, 1.0).state, TaskState::rejected);
}

TEST(Phase4, StopsAtAGivenTurnGoal) {
  const Phase4Run r = run(0.0, 0.0, {{"turns_goal", 0.25}});
  ASSERT_TRUE(r.result.succeeded()) << r.result.reason;
  EXPECT_NE(r.result.reason.find("goal reached"), std::string::npos) << r.result.reason;
  EXPECT_NEAR(r.result.final_pose(3), -kPi / 2, 0.1);
}
