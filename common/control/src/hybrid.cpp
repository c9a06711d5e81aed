#include "cell/control/hybrid.hpp"

#include <cmath>
#include <string>

#include "strategy_support.hpp"

namespace cell::control {

using detail::clamp_abs;
using detail::concat;
using detail::end;
using detail::fail;
using detail::finite;
using detail::flag;

Eigen::Vector4d HybridLaw::velocity(double frame, const Eigen::Vector2d& force, double torque,
                                    const Eigen::Vector2d& v_position, double w_position) const {
  const double c = std::cos(frame), s = std::sin(frame);
  Eigen::Matrix2d R;
  R << c, -s, s, c;
  const Eigen::Vector2d fc = R.transpose() * force;       // force in the compliance frame
  const Eigen::Vector2d pc = R.transpose() * v_position;  // position velocity in the frame
  const bool sel[2] = {select_x, select_y};
  Eigen::Vector2d vc;
  for (int i = 0; i < 2; ++i) vc(i) = sel[i] ? clamp_abs(gain * (fc(i) - desired(i)), speed) : pc(i);
  Eigen::Vector4d v = Eigen::Vector4d::Zero();
  v.head<2>() = R * vc;
  v(3) = select_theta ? clamp_abs(gain_angular * (torque - desired(2)), angular_speed) : w_position;
  return v;
}

namespace {

const ParameterSpecs& hybrid_gain_specs() {
  static const ParameterSpecs s = {
      {"speed", "m/s", 1e-4, 0.1, 0.005, false, "speed of the position-controlled motion; force-axis saturation"},
      {"angular_speed", "rad/s", 1e-3, 3.0, 0.2, false, "saturation of the angular velocity"},
      {"torque", "N*m", -10.0, 10.0, 0.0, false, "desired torque about the grasp point (force-controlled theta)"},
      {"gain", "m/s/N", 0.0, 0.1, 1e-3, false, "force error to velocity on a force-controlled axis"},
      {"gain_angular", "rad/s/(N*m)", 0.0, 100.0, 0.5, false, "torque error to angular velocity"},
  };
  return s;
}

}  // namespace

const ParameterSpecs& HybridFixedStrategy::specs() {
  static const ParameterSpecs own = {
      {"frame_theta", "rad", -3.2, 3.2, 0.0, false, "angle of the fixed compliance frame in the base frame"},
      {"select_x", "-", 0.0, 1.0, 0.0, false, "1: frame x force-controlled, 0: position-controlled"},
      {"select_y", "-", 0.0, 1.0, 1.0, false, "1: frame y force-controlled"},
      {"select_theta", "-", 0.0, 1.0, 1.0, false, "1: theta force-controlled (torque)"},
      {"force_x", "N", -100.0, 100.0, 0.0, false, "desired force along frame x (environment on the tool)"},
      {"force_y", "N", -100.0, 100.0, 0.0, false, "desired force along frame y"},
  };
  static const ParameterSpecs s =
      concat({&goal_direction_specs(), &hybrid_gain_specs(), &own, &sensor_origin_specs(), &InsertionMonitor::specs()});
  return s;
}

namespace {

GoalVelocity hybrid_goal(const Parameters& p, const char* context) {
  return goal_velocity(Eigen::Vector3d(p.get("dir_x"), p.get("dir_y"), 0.0), p.get("dir_theta"), p.get("angle_scale"),
                       p.get("speed"), p.get("angular_speed"), context);
}

}  // namespace

HybridFixedStrategy::HybridFixedStrategy(const Parameters& p)
    : frame_(p.get("frame_theta")),
      sensor_(sensor_origin(p)),
      goal_(hybrid_goal(p, "hybrid-fixed")),
      monitor_(p, goal_.direction, true, "hybrid-fixed") {
  law_.select_x = flag(p, "select_x", "hybrid-fixed");
  law_.select_y = flag(p, "select_y", "hybrid-fixed");
  law_.select_theta = flag(p, "select_theta", "hybrid-fixed");
  law_.desired = Eigen::Vector3d(p.get("force_x"), p.get("force_y"), p.get("torque"));
  law_.gain = p.get("gain");
  law_.gain_angular = p.get("gain_angular");
  law_.speed = p.get("speed");
  law_.angular_speed = p.get("angular_speed");
}

void HybridFixedStrategy::start(const Measurement& m) { monitor_.start(m); }

StepResult HybridFixedStrategy::step(const Measurement& m) {
  if (!finite(m)) return fail("non-finite measurement (force, torque, pose or time); robot stopped");
  std::string reason;
  const Outcome end_of_task = monitor_.update(m, reason);
  if (end_of_task != Outcome::running) return end(end_of_task, reason);
  const Eigen::Vector3d M = torque_about(m.pose.head<3>(), sensor_, m.force, m.torque);
  return {Outcome::running,
          Command::velocity(law_.velocity(frame_, m.force.head<2>(), M(2), goal_.linear.head<2>(), goal_.angular)),
          {}};
}

const ParameterSpecs& HybridToolStrategy::specs() {
  static const ParameterSpecs own = {
      {"dir_x", "m", -1.0, 1.0, 1.0, false, "rough insertion direction x (measures progress only)"},
      {"dir_y", "m", -1.0, 1.0, 0.0, false, "rough insertion direction y (measures progress only)"},
      {"axis_angle", "rad", -3.2, 3.2, 0.0, false, "the part's axis in the tool frame (0: tool x); moves along +axis"},
      {"force_lateral", "N", -100.0, 100.0, 0.0, false, "desired force across the part's axis"},
  };
  static const ParameterSpecs s =
      concat({&own, &hybrid_gain_specs(), &sensor_origin_specs(), &InsertionMonitor::specs()});
  return s;
}

HybridToolStrategy::HybridToolStrategy(const Parameters& p)
    : axis_angle_(p.get("axis_angle")),
      sensor_(sensor_origin(p)),
      monitor_(p, Eigen::Vector3d(p.get("dir_x"), p.get("dir_y"), 0.0), true, "hybrid-tool") {
  law_.select_x = false;  // along the part's axis: position
  law_.select_y = true;   // across it: force
  law_.select_theta = true;
  law_.desired = Eigen::Vector3d(0.0, p.get("force_lateral"), p.get("torque"));
  law_.gain = p.get("gain");
  law_.gain_angular = p.get("gain_angular");
  law_.speed = p.get("speed");
  law_.angular_speed = p.get("angular_speed");
}

void HybridToolStrategy::start(const Measurement& m) { monitor_.start(m); }

StepResult HybridToolStrategy::step(const Measurement& m) {
  if (!finite(m)) return fail("non-finite measurement (force, torque, pose or time); robot stopped");
  std::string reason;
  const Outcome end_of_task = monitor_.update(m, reason);
  if (end_of_task != Outcome::running) return end(end_of_task, reason);
  const Eigen::Vector3d M = torque_about(m.pose.head<3>(), sensor_, m.force, m.torque);
  const double frame = m.pose(3) + axis_angle_;
  const Eigen::Vector2d along(std::cos(frame), std::sin(frame));
  return {
      Outcome::running, Command::velocity(law_.velocity(frame, m.force.head<2>(), M(2), law_.speed * along, 0.0)), {}};
}

}  // namespace cell::control
