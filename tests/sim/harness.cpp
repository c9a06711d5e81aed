#include "harness.hpp"

#include <Eigen/LU>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace cell::sim::harness {

std::string scene_path() { return std::string(CELL_SCENE_DIR) + "/phase1.xml"; }

ScaraGeometry geometry() {
  ScaraGeometry g;
  g.tool_length = kToolLength;
  return g;
}

SimConfig default_sim_config() {
  SimConfig c;
  c.scene_path = scene_path();
  c.tick_period = 0.001;
  c.timestep = 0.00025;
  c.sensor_yaw = 30.0 * M_PI / 180.0;  // hidden mounting yaw
  c.force_noise = 0.05;
  c.torque_noise = 0.005;
  c.offset = {1.5, -2.0, 3.0, 0.05, -0.02, 0.01};
  c.seed = 42;
  return c;
}

Eigen::Matrix3d rot_z(double yaw) {
  Eigen::Matrix3d r;
  const double c = std::cos(yaw), s = std::sin(yaw);
  r << c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0;
  return r;
}

namespace {

double clamp(double v, double lim) { return std::max(-lim, std::min(lim, v)); }

}  // namespace

RunResult run_phase1(const std::shared_ptr<const SceneModel>& scene, const RunParams& p,
                     const SimConfig& sim_config) {
  const auto wall0 = std::chrono::steady_clock::now();
  const ScaraKinematics kin(geometry());
  const double dt = sim_config.tick_period;

  // start pose above the pins, offset laterally
  Pose pose(kPinsX + p.offset_x, kPinsY + p.offset_y, kHeadTopZ + p.start_clearance, 0.0);
  const Joints q_guess(0.0, 1.0, 0.2, 0.0);
  IkResult ik = kin.inverse(pose, q_guess);
  if (ik.status != IkStatus::ok)
    throw std::runtime_error(std::string("start pose: ") + to_string(ik.status));
  SimConfig sc = sim_config;
  sc.initial_joints = ik.q;
  CellSim sim(scene, sc);

  // tare: average the raw reading at rest
  const int tare_ticks = std::max(1, static_cast<int>(std::lround(p.tare_time / dt)));
  Vec3 bias = Vec3::Zero();
  for (int i = 0; i < tare_ticks; ++i) {
    sim.set_joint_setpoint(ik.q, Vec4::Zero());
    sim.tick();
    bias += sim.read_sensor().force;
  }
  bias /= tare_ticks;
  const Eigen::Matrix3d r_sensor = rot_z(sim_config.sensor_yaw);  // sensor -> base

  // the loop
  const double alpha = dt / (dt + 1.0 / (2.0 * M_PI * p.cutoff_hz));
  Vec3 f_filt = Vec3::Zero();
  RunResult res;
  if (p.record_trace) res.trace.reserve(static_cast<std::size_t>(p.max_time / dt) + 1);
  const double t0 = sim.time();
  bool stopped = false;
  double stop_time = 0.0, in_band = 0.0;
  Joints q_cmd = ik.q;
  const long max_ticks = std::lround(p.max_time / dt);
  long k = 0;
  for (; k < max_ticks; ++k) {
    const RawReading raw = sim.read_sensor();
    const Vec3 f_base = r_sensor * (raw.force - bias);
    f_filt += alpha * (f_base - f_filt);
    const Vec3 plug = sim.body_position("plug");
    for (int i = 0; i < 3; ++i) res.peak_force(i) = std::max(res.peak_force(i), std::abs(f_filt(i)));
    if (plug.z() > kSeatZ + 0.001) res.peak_fz_before_seat = std::max(res.peak_fz_before_seat, f_filt.z());
    const bool seated = std::abs(plug.z() - kSeatZ) < 0.001;
    const double t = sim.time() - t0;

    // control law -> commanded tool velocity
    Eigen::Vector4d v = Eigen::Vector4d::Zero();
    if (p.strategy == Strategy::guarded) {
      if (!stopped && f_filt.z() >= p.guarded_stop) {
        stopped = true;
        stop_time = t;
      }
      if (!stopped) v(2) = -p.guarded_speed;
      if (stopped && t - stop_time >= p.hold_time) {
        res.seated = seated;
        res.success = seated;
        res.outcome = seated ? "seated" : "stopped above the seat (jammed)";
        break;
      }
    } else {
      const Vec3 e = f_filt - Vec3(0.0, 0.0, p.fz_des);
      v(0) = clamp(p.k_lat * e.x(), p.v_max);
      v(1) = clamp(p.k_lat * e.y(), p.v_max);
      v(2) = clamp(p.k_z * e.z(), p.v_max);
      in_band = (seated && std::abs(e.z()) < p.settle_band) ? in_band + dt : 0.0;
      if (in_band >= p.settle_time) {
        res.seated = true;
        res.success = true;
        res.outcome = "seated";
        break;
      }
    }

    // integrate the commanded pose, IK, servo set-point with feed-forward velocity
    pose.head<3>() += v.head<3>() * dt;
    ik = kin.inverse(pose, q_cmd);
    if (ik.status != IkStatus::ok) {
      res.outcome = std::string("IK failed: ") + to_string(ik.status);
      break;
    }
    const Eigen::Vector4d qd = kin.jacobian(ik.q).inverse() * v;
    q_cmd = ik.q;
    sim.set_joint_setpoint(q_cmd, qd);
    sim.tick();

    if (p.record_trace)
      res.trace.push_back({t, f_filt, pose.head<3>(), plug, sim.joint_value("wrist_x"),
                           sim.joint_value("wrist_y"), sim.joint_value("pin_a"),
                           sim.joint_value("pin_b")});
  }
  if (k >= max_ticks) {
    res.seated = std::abs(sim.body_position("plug").z() - kSeatZ) < 0.001;
    res.outcome = res.seated ? "timeout (seated, force not settled)" : "timeout above the seat";
  }
  res.time = sim.time() - t0;
  res.final_plug = sim.body_position("plug");
  res.final_force = f_filt;
  res.wall_time =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
  return res;
}

}  // namespace cell::sim::harness
