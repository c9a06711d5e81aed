// Phase 3 (the paper, section 2.5) in the in-process cell: the pump motor into the manifold,
// its key into a prismatic slide first, then its cylinder into the seat (deploy/scenes/
// phase3/scene.xml, deploy/config/cell-sim-phase3.yaml), with Phase 1's active compliance.
// Clean parts: it succeeds from 0 and a few mm of lateral error, the misalignment corrected
// during the insertion, with Fz above 10 N at the end (the O-ring). Dust in the slide
// (phase3_dust/scene.xml, cell-sim-phase3-dust.yaml): the pinch and its friction need far more
// vertical force, the friction's moment about the gripper's axis turns the motor in the
// grasp and bends the slide, the cylinder arrives tilted, the insertion jams and the task
// is reported failed with the robot stopped. Fixed seeds; writes the runs as CSV.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>

#include "cell/evaluation/in_process_cell.hpp"

using namespace cell;
using namespace cell::evaluation;

namespace {

// deploy/scenes/phase3/scene.xml (base frame)
constexpr double kAxisX = 0.55, kAxisY = 0.0;  ///< the seat's axis
constexpr double kSeatZ = 0.04;                ///< the seat's floor: TCP there = assembled
constexpr double kStartZ = 0.08;               ///< the key 8 mm above the slide's chamfer
constexpr double kSlideTopZ = 0.060;           ///< TCP z at which the key enters the slide's chamfer + 12 mm
constexpr double kBoreTopZ = 0.058;            ///< TCP z at which the spigot meets the seat's chamfer
constexpr double kBoreTopStraightZ = 0.055;    ///< the top of the bore's straight part, below the chamfer
constexpr double kDiametralClearance = 1e-4;   ///< [m] bore 24.1 mm across flats, spigot 24 mm
constexpr double kSpigotEdgeRound = 0.002;     ///< [m] the round of the spigot's end: full diameter above it
constexpr uint64_t kSeed = 31;
constexpr double kPi = 3.14159265358979323846;

std::string config(const char* name) { return std::string(CELL_CONFIG_DIR) + "/" + name; }

InProcessCell& clean_cell() {
  static InProcessCell c(config("cell-sim-phase3.yaml"));
  return c;
}
InProcessCell& dusty_cell() {
  static InProcessCell c(config("cell-sim-phase3-dust.yaml"));
  return c;
}

struct Phase3Run {
  TaskResult result;
  Trace trace;
  double first_contact_z = 0.0;  ///< [m] TCP z when |F| first exceeded 1 N
  double end_peak_fz = 0.0;      ///< [N] max Fz over the last second of the task
  double pivot = 0.0;            ///< [rad] the motor's turn in the grasp at the end (ground truth)
  double slide = 0.0;            ///< [rad] the slide's bend at the end (ground truth)
  double drift_after = 0.0;      ///< [m] measured motion in the 0.5 s after the end
};

Phase3Run run(InProcessCell& c, const char* label, double dx_mm, double dy_mm, uint64_t seed = kSeed) {
  c.reset(seed);
  Phase3Run r;
  const TaskResult move = c.move_to(Pose(kAxisX + dx_mm * 1e-3, kAxisY + dy_mm * 1e-3, kStartZ, 0.0), 0.05);
  EXPECT_TRUE(move.succeeded()) << move.reason;
  r.result = c.run_task("active-compliance", {}, 60.0, &r.trace);
  r.pivot = c.sim().joint_value("grasp_pivot");
  r.slide = c.sim().joint_value("slide_flex");
  const Pose end = c.pose();
  c.idle(0.5);
  r.drift_after = (c.pose() - end).head<3>().norm();
  r.first_contact_z = std::nan("");
  for (const TraceRow& row : r.trace) {
    if (std::isnan(r.first_contact_z) && std::sqrt(row.fx * row.fx + row.fy * row.fy + row.fz * row.fz) > 1.0)
      r.first_contact_z = row.z;
    if (row.t >= r.result.time - 1.0) r.end_peak_fz = std::max(r.end_peak_fz, row.fz);
  }
  const TaskResult& t = r.result;
  std::printf(
      "%-6s (%+.1f, %+.1f) mm: %-9s t = %5.2f s  peak |F| = (%5.1f %5.1f %5.1f) N  end peak Fz = %5.1f N  "
      "first contact at z = %.4f m  final (x, y, z) = (%.4f, %.4f, %.4f) m  grasp pivot %+.2f deg, slide %+.2f deg  "
      "%.0fx real time\n  %s\n",
      label, dx_mm, dy_mm, to_string(t.state), t.time, t.peak_force(0), t.peak_force(1), t.peak_force(2), r.end_peak_fz,
      r.first_contact_z, t.final_pose(0), t.final_pose(1), t.final_pose(2), r.pivot * 180 / kPi, r.slide * 180 / kPi,
      t.time / t.wall_time, t.reason.c_str());
  return r;
}

void write_csv(const Trace& trace, const std::string& path) {
  std::ofstream f(path);
  f << "t,x,y,z,fx,fy,fz,vx,vy,vz\n";
  for (std::size_t i = 0; i < trace.size(); i += 10) {
    const TraceRow& r = trace[i];
    f << r.t << ',' << r.x << ',' << r.y << ',' << r.z << ',' << r.fx << ',' << r.fy << ',' << r.fz << ',' << r.vx
      << ',' << r.vy << ',' << r.vz << '\n';
  }
}

void expect_clean_success(const Phase3Run& r) {
  ASSERT_TRUE(r.result.succeeded()) << r.result.reason;
  EXPECT_NEAR(r.result.final_pose(2), kSeatZ, 0.0015);
  EXPECT_GT(r.end_peak_fz, 10.0) << "the paper: more than 10 N at the end";
  EXPECT_EQ(r.result.final_command, control::CommandKind::stop);
  // the lateral misalignment corrected: the motor ends on the seat's axis
  EXPECT_LT(std::hypot(r.result.final_pose(0) - kAxisX, r.result.final_pose(1) - kAxisY), 0.001);
}

/// max Fz while the key is in the slide and the spigot not yet at the seat's chamfer
double slide_fz(const Phase3Run& r) {
  double f = 0.0;
  for (const TraceRow& row : r.trace)
    if (row.z < kSlideTopZ + 0.012 && row.z > kBoreTopZ + 0.001) f = std::max(f, row.fz);
  return f;
}

}  // namespace

TEST(Phase3, CleanInsertsFromTheAxis) {
  const Phase3Run r = run(clean_cell(), "clean", 0.0, 0.0);
  write_csv(r.trace, std::string(CELL_TRACE_DIR) + "/phase3_clean_0mm.csv");
  expect_clean_success(r);
}

TEST(Phase3, CleanInsertsFromAFewMillimetresOfLateralError) {
  // x: the key lands on the slide's chamfer (the slide engages first: first contact above
  // the seat's chamfer); y: the slide is open along y, the seat's chamfer corrects it
  const Phase3Run rx = run(clean_cell(), "clean", 2.0, 0.0);
  write_csv(rx.trace, std::string(CELL_TRACE_DIR) + "/phase3_clean_2mm.csv");
  expect_clean_success(rx);
  EXPECT_GT(rx.first_contact_z, kBoreTopZ) << "the slide engages before the cylinder";
  const Phase3Run rxy = run(clean_cell(), "clean", -1.5, 2.0);
  expect_clean_success(rxy);
}

TEST(Phase3, DustInTheSlideJamsTheTiltedCylinderInTheBore) {
  const Phase3Run clean = run(clean_cell(), "clean", 0.0, 0.0);
  const Phase3Run r = run(dusty_cell(), "dusty", 0.0, 0.0);
  write_csv(r.trace, std::string(CELL_TRACE_DIR) + "/phase3_dust_0mm.csv");
  // the length of the spigot's full diameter in the bore's straight part (its end's round aside)
  const double engaged = kBoreTopStraightZ - (r.result.final_pose(2) + kSpigotEdgeRound);
  std::printf(
      "  Fz through the slide: clean %.1f N, dusty %.1f N; dusty: tilt %.2f deg, slide %.2f deg, "
      "%.1f mm of the full diameter in the bore: tilt x length = %.3f mm (diametral clearance %.2f mm)\n",
      slide_fz(clean), slide_fz(r), r.pivot * 180 / kPi, r.slide * 180 / kPi, engaged * 1e3,
      std::abs(r.pivot) * engaged * 1e3, kDiametralClearance * 1e3);
  // the paper: the dust made the vertical force needed much higher than in the normal task
  EXPECT_GT(slide_fz(r), 10.0 * std::max(1.0, slide_fz(clean)));
  // ... and, the gripper's z axis not being the slide's, a torque that bends the slide and
  // leaves an orientation error (the motor turns in the grasp with the slide: the gripper
  // itself stays vertical, so the grasp's turn is the motor's tilt)
  EXPECT_LT(r.pivot, -0.005);
  EXPECT_LT(r.slide, -0.005);
  // ... which a translation cannot correct: the insertion fails, jammed in the bore (not in
  // the slide, not on the seat) where the tilted cylinder touches the bore at two points, the
  // bore's top edge and the spigot's lower edge on the other side: engaged length x tilt =
  // D - d (small angles). A jam with less tilt, or stuck before two-point contact, fails this.
  EXPECT_EQ(r.result.state, TaskState::failed) << r.result.reason;
  EXPECT_EQ(r.result.reason.rfind("jammed", 0), 0u) << r.result.reason;
  EXPECT_LT(r.result.final_pose(2), kBoreTopStraightZ);
  EXPECT_GT(r.result.final_pose(2), kSeatZ + 0.002);
  EXPECT_NEAR(std::abs(r.pivot) * engaged, kDiametralClearance, 0.25 * kDiametralClearance);
  // clean, the motor goes in straight
  EXPECT_LT(std::abs(clean.pivot) * (kBoreTopStraightZ - kSeatZ), 0.2 * kDiametralClearance);
  // reported failed with the robot stopped where it jammed
  EXPECT_EQ(r.result.final_command, control::CommandKind::stop);
  EXPECT_LT(r.drift_after, 2e-4);
}
