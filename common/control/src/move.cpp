#include "cell/control/move.hpp"

#include <cmath>
#include <cstdio>

namespace cell::control {

const ParameterSpecs& MoveStrategy::specs() {
  static const ParameterSpecs s = {
      {"x", "m", -1.0, 1.0, kNotGiven, false, "goal x of the tool"},
      {"y", "m", -1.0, 1.0, kNotGiven, false, "goal y of the tool"},
      {"z", "m", -1.0, 1.0, kNotGiven, false, "goal z of the tool"},
      {"theta", "rad", -6.3, 6.3, kNotGiven, false, "goal rotation of the tool about z"},
      {"speed", "m/s", 1e-4, 0.5, 0.05, false, "linear speed"},
      {"angular_speed", "rad/s", 1e-3, 3.0, 0.5, false, "angular speed"},
      {"tolerance", "m", 1e-5, 0.01, 2e-4, false, "position reached within"},
      {"angular_tolerance", "rad", 1e-5, 0.1, 2e-3, false, "angle reached within"},
      {"contact_force", "N", 1.0, 500.0, 20.0, false, "force that means an unexpected contact"},
  };
  return s;
}

MoveStrategy::MoveStrategy(const Parameters& p)
    : goal_(p.get("x"), p.get("y"), p.get("z"), p.get("theta")),
      speed_(p.get("speed")),
      angular_speed_(p.get("angular_speed")),
      tolerance_(p.get("tolerance")),
      angular_tolerance_(p.get("angular_tolerance")),
      contact_force_(p.get("contact_force")) {}

void MoveStrategy::start(const Measurement&) {}

StepResult MoveStrategy::step(const Measurement& m) {
  StepResult r;
  if (m.force.norm() > contact_force_) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "unexpected contact: |F| = %.1f N > contact_force %.1f N during a free move",
                  m.force.norm(), contact_force_);
    r.outcome = Outcome::failed;
    r.reason = buf;
    r.command = Command::stop();
    return r;
  }
  const double dist = (m.pose.head<3>() - goal_.head<3>()).norm();
  const double dtheta = std::remainder(m.pose(3) - goal_(3), 2.0 * M_PI);
  if (dist <= tolerance_ && std::abs(dtheta) <= angular_tolerance_) {
    r.outcome = Outcome::succeeded;
    r.reason = "reached the goal";
    r.command = Command::stop();
    return r;
  }
  r.command.kind = CommandKind::pose;
  r.command.pose = goal_;
  r.command.linear_speed = speed_;
  r.command.angular_speed = angular_speed_;
  return r;
}

}  // namespace cell::control
