#pragma once
// In-process harness for phase 1 (plug onto the filter's two elastic pins): the CellSim at
// 1 kHz ticks, the force pipeline a controller would run (tare, rotation into the base
// frame, low-pass) and two control laws from the paper (guarded move, active compliance
// with a fixed compliance frame). Used by the tests and by the phase1_tune tool.

#include <memory>
#include <string>
#include <vector>

#include "cell/kinematics/scara.hpp"
#include "cell/sim/cell_sim.hpp"

namespace cell::sim::harness {

// scene facts (deploy/scenes/phase1.xml), base frame [m]
constexpr double kPinsX = 0.55;        ///< the pins' axis
constexpr double kPinsY = 0.0;
constexpr double kHeadTopZ = 0.0531;   ///< top of the pins' heads
constexpr double kSeatZ = 0.040;       ///< TCP (plug bottom) height when seated
constexpr double kToolLength = 0.120;  ///< flange to TCP

std::string scene_path();  ///< deploy/scenes/phase1.xml
ScaraGeometry geometry();  ///< default SCARA with kToolLength
SimConfig default_sim_config();  ///< yawed, noisy, offset sensor; fixed seed

enum class Strategy { guarded, active_compliance };

struct RunParams {
  Strategy strategy = Strategy::guarded;
  double offset_x = 0.0;        ///< [m] start offset from the pins' axis along x
  double offset_y = 0.0;        ///< [m]
  double start_clearance = 0.010;  ///< [m] plug bottom above the heads at start
  double tare_time = 0.1;       ///< [s] at rest, averaged for the tare
  double cutoff_hz = 100.0;     ///< first-order low-pass on the tared force
  // guarded move
  double guarded_speed = 0.010; ///< [m/s] downward
  double guarded_stop = 100.0;  ///< [N] stop when Fz (environment on tool) reaches this
  double hold_time = 0.3;       ///< [s] held after stopping before judging
  // active compliance v = K (F - F_des), F_des = (0, 0, fz_des)
  double fz_des = 100.0;        ///< [N]
  double k_lat = 2e-3;          ///< [m/s/N]
  double k_z = 1e-4;            ///< [m/s/N]
  double v_max = 0.010;         ///< [m/s] per component
  double settle_band = 10.0;    ///< [N] |Fz - fz_des| below this ...
  double settle_time = 0.2;     ///< [s] ... for this long, seated: success
  double max_time = 20.0;       ///< [s] simulated, after the tare
  bool record_trace = false;
};

struct TraceSample {
  double t;
  Vec3 force;     ///< filtered, tared, base frame (environment on tool)
  Vec3 tool_cmd;  ///< commanded TCP position
  Vec3 plug;      ///< ground-truth plug bottom
  double wrist_x, wrist_y, pin_a, pin_b;
};

struct RunResult {
  bool success = false;
  bool seated = false;
  std::string outcome;     ///< "seated", "jammed above the seat", "timeout", ...
  double time = 0.0;       ///< [s] simulated, after the tare, until judged
  double wall_time = 0.0;  ///< [s] real
  Vec3 peak_force = Vec3::Zero();  ///< max |Fx|, |Fy|, |Fz| (filtered, base frame)
  double peak_fz_before_seat = 0.0;  ///< [N] max Fz while the plug was above the seat + 1 mm
  Vec3 final_plug = Vec3::Zero();  ///< ground-truth plug bottom at the end
  Vec3 final_force = Vec3::Zero();
  std::vector<TraceSample> trace;
};

/// One phase-1 run on a fresh CellSim sharing `scene`.
RunResult run_phase1(const std::shared_ptr<const SceneModel>& scene, const RunParams& p,
                     const SimConfig& sim_config);

/// Rotation about z by `yaw` [rad].
Eigen::Matrix3d rot_z(double yaw);

}  // namespace cell::sim::harness
