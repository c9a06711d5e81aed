#include "cell/control/follow.hpp"

#include <cmath>
#include <cstdio>

namespace cell::control {

const ParameterSpecs& FollowStrategy::specs() {
  static const ParameterSpecs s = {
      {"mode", "-", 0.0, 1.0, 0.0, false, "0: open loop, 1: guided (reference + force compliance)"},
      {"time_scale", "-", 0.05, 10.0, 1.0, false, "speed along the reference (1 = as recorded)"},
      {"gain_position", "1/s", 0.0, 100.0, 5.0, false, "guided: position error to velocity"},
      {"gain_force", "m/s/N", 0.0, 0.1, 1e-3, false, "guided: lateral force to velocity"},
      {"gain_torque", "rad/s/(N*m)", 0.0, 10.0, 0.05, false, "guided: Mz to angular velocity"},
      {"max_speed", "m/s", 1e-4, 0.5, 0.05, false, "guided: saturation of the linear velocity"},
      {"tolerance", "m", 1e-5, 0.02, 5e-4, false, "distance to the reference's end counted as there"},
      {"settle_time", "s", 0.0, 10.0, 0.2, false, "time at the end that completes the task"},
      {"stop_force", "N", 0.0, 500.0, 0.0, false, "> 0: force against the final direction that ends the task"},
  };
  return s;
}

FollowStrategy::FollowStrategy(const Parameters& p, std::shared_ptr<const learning::ReferenceTrajectory> reference)
    : ref_(std::move(reference)),
      guided_(p.get("mode") > 0.5),
      time_scale_(p.get("time_scale")),
      k_pos_(p.get("gain_position")),
      k_force_(p.get("gain_force")),
      k_torque_(p.get("gain_torque")),
      tolerance_(p.get("tolerance")),
      settle_time_(p.get("settle_time")),
      stop_force_(p.get("stop_force")),
      max_speed_(p.get("max_speed")) {
  if (!ref_) throw ParameterError("follow: no reference trajectory yet (learn one with cell-learn first)");
  // the direction of the last fifth of the reference (not of its last segment, which a
  // point taken in contact can turn)
  const double span = ref_->t_end() - ref_->t0();
  const Eigen::Vector3d d = ref_->pose(ref_->t_end()).head<3>() - ref_->pose(ref_->t_end() - 0.2 * span).head<3>();
  if (d.norm() > 1e-9) end_direction_ = d.normalized();
}

void FollowStrategy::start(const Measurement& m) {
  t_start_ = m.time;
  settled_since_ = -1.0;
}

StepResult FollowStrategy::step(const Measurement& m) {
  StepResult r;
  const double t = ref_->t0() + (m.time - t_start_) * time_scale_;
  const Pose target = ref_->pose(t);
  const Pose end = ref_->pose(ref_->t_end());
  char buf[200];
  if (stop_force_ > 0.0 && -m.force.dot(end_direction_) >= stop_force_ && t > ref_->t0()) {
    r.outcome = Outcome::succeeded;
    r.command = Command::stop();
    std::snprintf(buf, sizeof buf, "front reached: %.1f N against the reference's final direction at t = %.2f s",
                  -m.force.dot(end_direction_), t - ref_->t0());
    r.reason = buf;
    return r;
  }
  const bool at_end = t >= ref_->t_end() && (m.pose.head<3>() - end.head<3>()).norm() <= tolerance_;
  if (!at_end)
    settled_since_ = -1.0;
  else if (settled_since_ < 0.0)
    settled_since_ = m.time;
  if (at_end && m.time - settled_since_ >= settle_time_) {
    r.outcome = Outcome::succeeded;
    r.command = Command::stop();
    std::snprintf(buf, sizeof buf, "reference completed: %.2f s, end reached within %.2f mm", t - ref_->t0(),
                  (m.pose.head<3>() - end.head<3>()).norm() * 1e3);
    r.reason = buf;
    return r;
  }
  if (!guided_) {
    r.command.kind = CommandKind::pose;
    r.command.pose = target;
    // fast enough to keep up with the reference: its own speed does the pacing
    r.command.linear_speed = 0.25;
    r.command.angular_speed = 3.0;
    return r;
  }
  Eigen::Vector4d v = ref_->velocity(t) * time_scale_ + k_pos_ * (target - m.pose);
  v(0) += k_force_ * m.force(0);
  v(1) += k_force_ * m.force(1);
  v(2) = k_pos_ * (target(2) - m.pose(2)) + ref_->velocity(t)(2) * time_scale_;
  v(3) += k_torque_ * m.torque(2);
  const double lin = v.head<3>().norm();
  if (lin > max_speed_) v.head<3>() *= max_speed_ / lin;
  r.command = Command::velocity(v);
  return r;
}

}  // namespace cell::control
