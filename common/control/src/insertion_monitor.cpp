#include "cell/control/insertion_monitor.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <string>

namespace cell::control {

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

const ParameterSpecs& goal_direction_specs() {
  static const ParameterSpecs s = {
      {"dir_x", "m", -1.0, 1.0, 1.0, false, "rough insertion direction: displacement x (only the direction counts)"},
      {"dir_y", "m", -1.0, 1.0, 0.0, false, "rough insertion direction: displacement y"},
      {"dir_theta", "rad", -3.2, 3.2, 0.0, false, "rough insertion direction: rotation with that displacement"},
      {"angle_scale", "m/rad", 1e-3, 2.0, 0.1, false,
       "length that makes rad commensurable with m in the direction (about the grasp-to-tip distance)"},
  };
  return s;
}

const ParameterSpecs& sensor_origin_specs() {
  static const ParameterSpecs s = {
      {"sensor_x", "m", -2.0, 2.0, 0.0, false, "force sensor origin in the base frame, x (torque about the grasp)"},
      {"sensor_y", "m", -2.0, 2.0, 0.0, false, "force sensor origin, y"},
      {"sensor_z", "m", -2.0, 2.0, 0.0, false, "force sensor origin, z"},
  };
  return s;
}

Eigen::Vector3d sensor_origin(const Parameters& p) {
  return Eigen::Vector3d(p.get("sensor_x"), p.get("sensor_y"), p.get("sensor_z"));
}

}  // namespace cell::control
