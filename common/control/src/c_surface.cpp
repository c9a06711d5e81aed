#include "cell/control/c_surface.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <initializer_list>
#include <cmath>
#include <cstdio>
#include <stdexcept>

namespace cell::control {
namespace {

constexpr double kCos30 = 0.86602540378443865;  // kNormalJump: N_X turned by more than 30 deg

void require(bool ok, const char* name, const char* allowed) {
  if (!ok) throw std::invalid_argument(std::string("c-surface law: parameter '") + name + "' must be " + allowed);
}

double clamp_abs(double v, double limit) { return std::max(-limit, std::min(limit, v)); }

bool finite(const Measurement& m) {
  return std::isfinite(m.time) && m.force.allFinite() && m.torque.allFinite() && m.pose.allFinite();
}

StepResult fail(const char* why) {
  StepResult r;
  r.outcome = Outcome::failed;
  r.command = Command::stop();
  r.reason = why;
  return r;
}

StepResult end(Outcome o, std::string& reason) {
  StepResult r;
  r.outcome = o;
  r.command = Command::stop();
  r.reason.swap(reason);
  return r;
}

/// A 0/1 parameter. @throw ParameterError
bool flag(const Parameters& p, const char* name, const char* context) {
  const double v = p.get(name);
  if (v != 0.0 && v != 1.0) throw ParameterError(std::string(context) + ": parameter '" + name + "' must be 0 or 1");
  return v == 1.0;
}

Eigen::Vector3d sensor_origin(const Parameters& p) {
  return Eigen::Vector3d(p.get("sensor_x"), p.get("sensor_y"), p.get("sensor_z"));
}

const ParameterSpecs& sensor_specs() {
  static const ParameterSpecs s = {
      {"sensor_x", "m", -2.0, 2.0, 0.0, false, "force sensor origin in the base frame, x (torque about the grasp)"},
      {"sensor_y", "m", -2.0, 2.0, 0.0, false, "force sensor origin, y"},
      {"sensor_z", "m", -2.0, 2.0, 0.0, false, "force sensor origin, z"},
  };
  return s;
}

ParameterSpecs concat(std::initializer_list<const ParameterSpecs*> parts) {
  ParameterSpecs s;
  for (const ParameterSpecs* part : parts) s.insert(s.end(), part->begin(), part->end());
  return s;
}

}  // namespace

// =======================================================================================
// CSurfaceLaw

CSurfaceLaw::CSurfaceLaw(Eigen::Index positions, Eigen::Index angles, const CSurfaceParameters& p)
    : nx_(positions), nw_(angles) {
  if (positions < 1 || positions > 3)
    throw std::invalid_argument("c-surface law: the number of positions must be 1 to 3");
  if (angles < 0 || angles > 3) throw std::invalid_argument("c-surface law: the number of angles must be 0 to 3");
  set_parameters(p);
  prev_normal_ = CPart::Zero(nx_);
  prev_raw_normal_ = CPart::Zero(nx_);
  reset();
}

void CSurfaceLaw::set_parameters(const CSurfaceParameters& p) {
  require(std::isfinite(p.speed) && p.speed >= 0.0, "speed", "finite and >= 0 [m/s]");
  require(std::isfinite(p.angular_speed) && p.angular_speed >= 0.0, "angular_speed", "finite and >= 0 [rad/s]");
  require(std::isfinite(p.force) && p.force >= 0.0, "force", "finite and >= 0 [N]");
  require(std::isfinite(p.torque) && p.torque >= 0.0, "torque", "finite and >= 0 [N*m]");
  require(std::isfinite(p.gain) && p.gain >= 0.0, "gain", "finite and >= 0 [m/s/N]");
  require(std::isfinite(p.gain_angular) && p.gain_angular >= 0.0, "gain_angular", "finite and >= 0");
  require(std::isfinite(p.contact_force) && p.contact_force > 0.0, "contact_force", "finite and > 0 [N]");
  require(std::isfinite(p.release_force) && p.release_force > 0.0 && p.release_force <= p.contact_force,
          "release_force", "in (0, contact_force] [N]");
  require(std::isfinite(p.torque_threshold) && p.torque_threshold > 0.0, "torque_threshold", "finite and > 0");
  require(std::isfinite(p.parallel_tolerance) && p.parallel_tolerance > 0.0 && p.parallel_tolerance < 1.0,
          "parallel_tolerance", "in (0, 1)");
  require(std::isfinite(p.normal_smoothing) && p.normal_smoothing >= 0.0 && p.normal_smoothing < 1.0,
          "normal_smoothing", "in [0, 1)");
  p_ = p;
}

void CSurfaceLaw::reset() {
  contact_ = false;
  have_normal_ = false;
  zero_output();
}

void CSurfaceLaw::zero_output() {
  for (CPart* v : {&out_.velocity, &out_.normal, &out_.tangent, &out_.normal_velocity}) v->setZero(nx_);
  for (CPart* v : {&out_.angular_velocity, &out_.angular_normal, &out_.angular_tangent, &out_.angular_normal_velocity})
    v->setZero(nw_);
  out_.tangential_speed = out_.angular_tangential_speed = 0.0;
  out_.force_error = out_.torque_error = 0.0;
  out_.contact = contact_;
  out_.cases = 0;
}

const CSurfaceOutput& CSurfaceLaw::step(const CPart& force, const CPart& torque, const CPart& goal,
                                        const CPart& angular_goal) {
  zero_output();
  if (force.size() != nx_ || goal.size() != nx_ || torque.size() != nw_ || angular_goal.size() != nw_ ||
      !force.allFinite() || !torque.allFinite() || !goal.allFinite() || !angular_goal.allFinite()) {
    out_.cases = kInvalidInput;
    return out_;
  }
  const double fx = force.norm();
  const double fw = torque.norm();
  if (!std::isfinite(fx) || !std::isfinite(fw)) {  // finite but huge components
    out_.cases = kInvalidInput;
    return out_;
  }
  out_.force_error = fx - p_.force;
  out_.torque_error = nw_ > 0 ? fw - p_.torque : 0.0;

  // contact mode, with hysteresis on |F^X|
  if (!contact_ && fx >= p_.contact_force) {
    contact_ = true;
    have_normal_ = false;
  } else if (contact_ && fx < p_.release_force) {
    contact_ = false;
    have_normal_ = false;
  }
  out_.contact = contact_;

  if (!contact_) {
    // (8) free space: the goal velocity, scaled down as a whole to V_d and omega_m
    const double gx = goal.norm(), gw = angular_goal.norm();
    double s = 1.0;
    if (gx > p_.speed) s = std::min(s, p_.speed / gx);
    if (gw > p_.angular_speed) s = std::min(s, p_.angular_speed / gw);
    out_.velocity = s * goal;
    out_.angular_velocity = s * angular_goal;
    out_.cases |= kFreeSpace;
  } else {
    // (1) N_X, optionally smoothed (fx >= release_force > 0 here)
    const CPart raw = force / fx;
    if (have_normal_ && raw.dot(prev_raw_normal_) < kCos30) out_.cases |= kNormalJump;
    CPart n = raw;
    const double sm = p_.normal_smoothing;
    if (sm > 0.0 && have_normal_ && raw.dot(prev_normal_) > 0.0) {
      n = sm * prev_normal_ + (1.0 - sm) * raw;  // |n| > 1/sqrt(2) as the dot is positive
      n /= n.norm();
    }
    prev_raw_normal_ = raw;
    prev_normal_ = n;
    have_normal_ = true;
    out_.normal = n;

    // (2) normal regulation, clipped at V_d; (5) speed left for the tangent
    out_.normal_velocity = p_.gain * out_.force_error * n;
    const double vn = out_.normal_velocity.norm();
    if (vn >= p_.speed) {
      if (vn > 0.0) out_.normal_velocity *= p_.speed / vn;
      out_.tangential_speed = 0.0;
      out_.cases |= kNormalSaturated;
    } else {
      out_.tangential_speed = std::sqrt(std::max(0.0, p_.speed * p_.speed - vn * vn));
    }

    // (4) T_X: the goal projected on the tangent hyperplane, normalised
    const double gx = goal.norm();
    const CPart proj = goal - goal.dot(n) * n;
    const double pn = proj.norm();
    if (gx > 0.0 && pn > p_.parallel_tolerance * gx) {
      out_.tangent = proj / pn;
    } else {
      out_.cases |= kTangentUndefined;
    }

    // (5) + (7)
    out_.velocity = out_.tangential_speed * out_.tangent + out_.normal_velocity;

    if (nw_ > 0) {
      // (1) N_Omega, undefined (0) for a torque near zero
      if (fw >= p_.torque_threshold) {
        out_.angular_normal = torque / fw;
      } else {
        out_.cases |= kNoTorque;
      }
      // (3) (zero under kNoTorque: N_Omega = 0)
      out_.angular_normal_velocity = p_.gain_angular * out_.torque_error * out_.angular_normal;
      const double wn = out_.angular_normal_velocity.norm();
      if (wn >= p_.angular_speed) {
        if (wn > 0.0) out_.angular_normal_velocity *= p_.angular_speed / wn;
        out_.angular_tangential_speed = 0.0;
        out_.cases |= kAngularSaturated;
      } else {
        out_.angular_tangential_speed = std::sqrt(std::max(0.0, p_.angular_speed * p_.angular_speed - wn * wn));
      }
      // (4) T_Omega
      const double gw = angular_goal.norm();
      const CPart projw = angular_goal - angular_goal.dot(out_.angular_normal) * out_.angular_normal;
      const double pw = projw.norm();
      if (gw > 0.0 && pw > p_.parallel_tolerance * gw) {
        out_.angular_tangent = projw / pw;
      } else {
        out_.cases |= kAngularTangentUndefined;
      }
      // (6) + (7)
      out_.angular_velocity = out_.angular_tangential_speed * out_.angular_tangent + out_.angular_normal_velocity;
    }
  }

  if (!out_.velocity.allFinite() || !out_.angular_velocity.allFinite()) {  // overflow only
    const bool c = contact_;
    zero_output();
    out_.contact = c;
    out_.cases = kInvalidInput;
  }
  return out_;
}

// =======================================================================================
// Shared by the Phase 2 strategies

Eigen::Vector3d torque_about(const Eigen::Vector3d& grasp, const Eigen::Vector3d& sensor, const Eigen::Vector3d& force,
                             const Eigen::Vector3d& torque_at_sensor) {
  return torque_at_sensor - (grasp - sensor).cross(force);
}

GoalVelocity goal_velocity(const Eigen::Vector3d& dir, double dir_theta, double angle_scale, double speed,
                           double angular_speed, const std::string& context) {
  if (!(angle_scale > 0.0)) throw ParameterError(context + ": angle_scale must be > 0");
  Eigen::Vector4d u(dir(0), dir(1), dir(2), angle_scale * dir_theta);
  const double n = u.norm();
  if (!(n > 1e-12)) throw ParameterError(context + ": the goal direction (dir_*) is zero");
  u /= n;
  GoalVelocity g;
  g.linear = speed * u.head<3>();
  g.angular = speed * u(3) / angle_scale;
  if (std::abs(g.angular) > angular_speed) {
    const double s = angular_speed / std::abs(g.angular);
    g.linear *= s;
    g.angular *= s;
  }
  const double nl = dir.norm();
  if (nl > 1e-12) g.direction = dir / nl;
  return g;
}

const ParameterSpecs& InsertionMonitor::specs() {
  static const ParameterSpecs s = {
      {"goal_x", "m", -1.0, 1.0, kNotGiven, true, "tool x at the front (with goal_y); else judged by stop_force"},
      {"goal_y", "m", -1.0, 1.0, kNotGiven, true, "tool y at the front"},
      {"goal_tolerance", "m", 1e-5, 0.05, 1e-3, false, "distance to (goal_x, goal_y) counted as arrived"},
      {"stop_force", "N", 0.1, 200.0, 4.0, false,
       "force against the goal direction that, progress stalled, means the front (c-surface: < force)"},
      {"min_travel", "m", 0.0, 1.0, 0.02, false, "progress along the goal direction before a stop counts"},
      {"settle_time", "s", 0.0, 10.0, 0.3, false, "time the stop force and the stall must last"},
      {"stall_time", "s", 0.1, 120.0, 5.0, false, "time without progress that fails the task"},
      {"progress_step", "m", 1e-5, 0.05, 5e-4, false, "advance along the goal direction that counts as progress"},
      {"max_force", "N", 1.0, 500.0, 60.0, false, "any |F| above this fails (pushing against an obstacle)"},
  };
  return s;
}

InsertionMonitor::InsertionMonitor(const Parameters& p, const Eigen::Vector3d& direction, bool planar,
                                   const std::string& context)
    : planar_(planar),
      goal_x_(p.get("goal_x")),
      goal_y_(p.get("goal_y")),
      goal_tolerance_(p.get("goal_tolerance")),
      stop_force_(p.get("stop_force")),
      min_travel_(p.get("min_travel")),
      settle_time_(p.get("settle_time")),
      stall_time_(p.get("stall_time")),
      progress_step_(p.get("progress_step")),
      max_force_(p.get("max_force")) {
  Eigen::Vector3d d = direction;
  if (planar_) d(2) = 0.0;
  if (!(d.norm() > 1e-12))
    throw ParameterError(context + ": the goal direction has no position part (dir_x, dir_y" +
                         std::string(planar_ ? "" : ", dir_z") + "): progress cannot be measured");
  direction_ = d.normalized();
  if (std::isnan(goal_x_) != std::isnan(goal_y_))
    throw ParameterError(context + ": give both goal_x and goal_y, or neither");
}

void InsertionMonitor::start(const Measurement& m) {
  start_ = m.pose.head<3>();
  travel_ = best_ = opposing_ = 0.0;
  progress_time_ = m.time;
  hold_since_ = -1.0;
}

Outcome InsertionMonitor::update(const Measurement& m, std::string& reason) {
  char buf[240];
  Eigen::Vector3d moved = m.pose.head<3>() - start_;
  if (planar_) moved(2) = 0.0;
  travel_ = moved.dot(direction_);
  opposing_ = -m.force.dot(direction_);
  if (travel_ >= best_ + progress_step_) {
    best_ = travel_;
    progress_time_ = m.time;
  }
  const double stalled = m.time - progress_time_;
  const double f = m.force.norm();
  if (!(f <= max_force_)) {
    std::snprintf(buf, sizeof buf, "pushing against an obstacle: |F| = %.1f N > max_force %.1f N after %.1f mm", f,
                  max_force_, best_ * 1e3);
    reason = buf;
    return Outcome::failed;
  }
  if (!std::isnan(goal_x_)) {
    const double dist = std::hypot(m.pose(0) - goal_x_, m.pose(1) - goal_y_);
    if (dist <= goal_tolerance_) {
      std::snprintf(buf, sizeof buf, "reached the goal: %.2f mm from (%.1f, %.1f) mm after %.1f mm, |F| = %.1f N",
                    dist * 1e3, goal_x_ * 1e3, goal_y_ * 1e3, best_ * 1e3, f);
      reason = buf;
      return Outcome::succeeded;
    }
  } else {
    if (opposing_ >= stop_force_) {
      if (hold_since_ < 0.0) hold_since_ = m.time;
    } else {
      hold_since_ = -1.0;
    }
    if (hold_since_ >= 0.0 && m.time - hold_since_ >= settle_time_ && stalled >= settle_time_ && best_ >= min_travel_) {
      std::snprintf(buf, sizeof buf, "reached the front: %.1f N against the goal direction after %.1f mm", opposing_,
                    best_ * 1e3);
      reason = buf;
      return Outcome::succeeded;
    }
  }
  if (stalled >= stall_time_) {
    std::snprintf(buf, sizeof buf,
                  "no progress: %.1f s without %.2f mm along the goal direction, after %.1f mm; %.1f N against it",
                  stalled, progress_step_ * 1e3, best_ * 1e3, opposing_);
    reason = buf;
    return Outcome::failed;
  }
  return Outcome::running;
}

// =======================================================================================
// c-surface

namespace {

const ParameterSpecs& goal_specs() {
  static const ParameterSpecs s = {
      {"dir_x", "m", -1.0, 1.0, 1.0, false, "rough insertion direction: displacement x (only the direction counts)"},
      {"dir_y", "m", -1.0, 1.0, 0.0, false, "rough insertion direction: displacement y"},
      {"dir_theta", "rad", -3.2, 3.2, 0.0, false, "rough insertion direction: rotation with that displacement"},
      {"angle_scale", "m/rad", 1e-3, 2.0, 0.1, false,
       "length that makes rad commensurable with m in the direction (about the grasp-to-tip distance)"},
  };
  return s;
}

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
  static const ParameterSpecs s = concat({&goal_specs(), &own, &sensor_specs(), &InsertionMonitor::specs()});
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

// =======================================================================================
// Hybrid control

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
      concat({&goal_specs(), &hybrid_gain_specs(), &own, &sensor_specs(), &InsertionMonitor::specs()});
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
  static const ParameterSpecs s = concat({&own, &hybrid_gain_specs(), &sensor_specs(), &InsertionMonitor::specs()});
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
