#include "cell/control/c_surface.hpp"

#include <cmath>
#include <string>

#include "strategy_support.hpp"

namespace cell::control {

using detail::concat;
using detail::end;
using detail::fail;
using detail::finite;
using detail::flag;

namespace {

CSurfaceParameters law_parameters(const Parameters& p) {
  CSurfaceParameters c;
  c.speed = p.get("speed");
  c.angular_speed = p.get("angular_speed");
  c.force = p.get("force");
  c.torque = p.get("torque");
  c.gain = p.get("gain");
  c.gain_angular = p.get("gain_angular");
  c.contact_force = p.get("contact_force");
  c.release_force = p.given("release_force") ? p.get("release_force") : 0.5 * c.contact_force;
  if (c.release_force > c.contact_force)
    throw ParameterError("c-surface: release_force must not exceed contact_force (hysteresis)");
  c.torque_threshold = p.get("torque_threshold");
  c.parallel_tolerance = p.get("parallel_tolerance");
  c.normal_smoothing = p.get("normal_smoothing");
  return c;
}

GoalVelocity c_surface_goal(const Parameters& p, bool move_z, bool move_theta) {
  const Eigen::Vector3d dir(p.get("dir_x"), p.get("dir_y"), move_z ? p.get("dir_z") : 0.0);
  return goal_velocity(dir, move_theta ? p.get("dir_theta") : 0.0, p.get("angle_scale"), p.get("speed"),
                       p.get("angular_speed"), "c-surface");
}

}  // namespace

const ParameterSpecs& CSurfaceStrategy::specs() {
  static const ParameterSpecs own = {
      {"dir_z", "m", -1.0, 1.0, 0.0, false, "rough insertion direction: displacement z (with move_z)"},
      {"speed", "m/s", 1e-4, 0.1, 0.005, false, "V_d: magnitude of the velocity"},
      {"angular_speed", "rad/s", 1e-3, 3.0, 0.2, false, "omega_m: magnitude of the angular velocity"},
      {"force", "N", 0.0, 100.0, 5.0, false, "F_d: desired contact force magnitude"},
      {"torque", "N*m", 0.0, 10.0, 0.0, false, "M_d: desired torque magnitude about the grasp point"},
      {"gain", "m/s/N", 0.0, 0.1, 1e-3, false, "k_p^X: force error to normal velocity"},
      {"gain_angular", "rad/s/(N*m)", 0.0, 100.0, 0.5, false, "k_p^Omega: torque error to angular velocity"},
      {"contact_force", "N", 0.01, 100.0, 1.0, false, "|F| at or above which contact is found (eq. 8 below)"},
      {"release_force", "N", 0.005, 100.0, kNotGiven, true, "|F| below which contact is lost (contact_force/2)"},
      {"torque_threshold", "N*m", 1e-5, 10.0, 0.02, false, "|M| below which the torque normal is undefined"},
      {"parallel_tolerance", "-", 1e-6, 0.5, 0.02, false, "sin(goal, N) below which the tangent is undefined"},
      {"normal_smoothing", "-", 0.0, 0.99, 0.0, false, "low-pass on N per sample (0: exactly eq. 1)"},
      {"move_z", "-", 0.0, 1.0, 0.0, false, "1: z is a configuration variable; 0: z held (Phase 2)"},
      {"move_theta", "-", 0.0, 1.0, 1.0, false, "1: theta is a configuration variable; 0: theta held"},
  };
  static const ParameterSpecs s =
      concat({&goal_direction_specs(), &own, &sensor_origin_specs(), &InsertionMonitor::specs()});
  return s;
}

CSurfaceStrategy::CSurfaceStrategy(const Parameters& p)
    : move_z_(flag(p, "move_z", "c-surface")),
      move_theta_(flag(p, "move_theta", "c-surface")),
      sensor_(sensor_origin(p)),
      goal_(c_surface_goal(p, move_z_, move_theta_)),
      law_(move_z_ ? 3 : 2, move_theta_ ? 1 : 0, law_parameters(p)),
      monitor_(p, goal_.direction, !move_z_, "c-surface") {
  const Eigen::Index nx = law_.positions(), nw = law_.angles();
  force_ = CPart::Zero(nx);
  torque_ = CPart::Zero(nw);
  goal_x_ = goal_.linear.head(nx);
  goal_w_ = CPart::Constant(nw, goal_.angular);
}

void CSurfaceStrategy::start(const Measurement& m) {
  law_.reset();
  monitor_.start(m);
}

StepResult CSurfaceStrategy::step(const Measurement& m) {
  if (!finite(m)) return fail("non-finite measurement (force, torque, pose or time); robot stopped");
  const Eigen::Vector3d M = torque_about(m.pose.head<3>(), sensor_, m.force, m.torque);
  force_ = m.force.head(force_.size());
  if (move_theta_) torque_(0) = M(2);
  const CSurfaceOutput& o = law_.step(force_, torque_, goal_x_, goal_w_);
  if (o.has(kInvalidInput)) return fail("c-surface law: input out of range; robot stopped");
  std::string reason;  // empty: no allocation unless the task ends
  const Outcome end_of_task = monitor_.update(m, reason);
  if (end_of_task != Outcome::running) return end(end_of_task, reason);
  Eigen::Vector4d v = Eigen::Vector4d::Zero();
  v.head(o.velocity.size()) = o.velocity;
  if (move_theta_) v(3) = o.angular_velocity(0);
  return {Outcome::running, Command::velocity(v), {}};
}

bool CSurfaceStrategy::estimate(ControlEstimate& out) const {
  const CSurfaceOutput& o = law_.output();
  out = ControlEstimate{};
  out.contact = o.contact;
  out.force_error = o.force_error;
  out.torque_error = o.torque_error;
  out.cases = o.cases;
  // positions are (x, y[, z]), the angle theta when it moves
  const Eigen::Index np = o.normal.size() < 3 ? o.normal.size() : 3;
  for (Eigen::Index i = 0; i < np; ++i) {
    out.normal(i) = o.normal(i);
    out.tangent(i) = o.tangent(i);
  }
  if (move_theta_ && o.angular_normal.size() > 0) {
    out.normal(3) = o.angular_normal(0);
    out.tangent(3) = o.angular_tangent(0);
  }
  return true;
}

}  // namespace cell::control
