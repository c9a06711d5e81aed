#include "cell/control/active_compliance.hpp"

#include <cmath>
#include <cstdio>

namespace cell::control {

const ParameterSpecs& ActiveComplianceStrategy::specs() {
  static const ParameterSpecs s = {
      {"force_z", "N", 1.0, 500.0, 100.0, false, "desired force along z (above the pins' deformation force)"},
      {"gain", "m/s/N", 0.0, 0.1, 2e-3, false, "x, y: force error to velocity (as every strategy's gain)", {"gain_xy"}},
      {"gain_z", "m/s/N", 1e-6, 0.1, 1e-4, false, "vertical gain from force error to velocity"},
      {"max_speed", "m/s", 1e-4, 0.1, 0.01, false, "saturation of each velocity component"},
      {"seat_z", "m", -1.0, 1.0, kNotGiven, true, "tool z when the parts are assembled"},
      {"seat_tolerance", "m", 1e-5, 0.02, 1.5e-3, false, "distance to seat_z counted as assembled"},
      {"force_tolerance", "N", 0.1, 100.0, 10.0, false, "band around force_z counted as regulated"},
      {"settle_time", "s", 0.0, 10.0, 0.2, false, "time in the band (and seated) that ends the task"},
      {"stall_time", "s", 0.1, 60.0, 2.0, false, "time in the band but not seated that means a jam"},
  };
  return s;
}

ActiveComplianceStrategy::ActiveComplianceStrategy(const Parameters& p)
    : seat_z_(p.get("seat_z")),
      seat_tolerance_(p.get("seat_tolerance")),
      force_tolerance_(p.get("force_tolerance")),
      settle_time_(p.get("settle_time")),
      stall_time_(p.get("stall_time")) {
  law_.desired = Eigen::Vector3d(0, 0, p.get("force_z"));
  law_.gain = Eigen::Vector3d(p.get("gain"), p.get("gain"), p.get("gain_z"));
  law_.max_speed = p.get("max_speed");
}

void ActiveComplianceStrategy::start(const Measurement&) { settled_since_ = stalled_since_ = -1.0; }

StepResult ActiveComplianceStrategy::step(const Measurement& m) {
  StepResult r;
  const bool in_band = std::abs(m.force(2) - law_.desired(2)) <= force_tolerance_;
  const bool seated = std::isnan(seat_z_) || std::abs(m.pose(2) - seat_z_) <= seat_tolerance_;
  // two timers: regulated while seated (done) and regulated while not seated (jammed)
  const bool settling = in_band && seated, stalling = in_band && !seated;
  if (!settling)
    settled_since_ = -1.0;
  else if (settled_since_ < 0.0)
    settled_since_ = m.time;
  if (!stalling)
    stalled_since_ = -1.0;
  else if (stalled_since_ < 0.0)
    stalled_since_ = m.time;
  const double settled = settled_since_ < 0.0 ? 0.0 : m.time - settled_since_;
  const double held = stalled_since_ < 0.0 ? 0.0 : m.time - stalled_since_;
  char buf[200];
  if (settling && settled >= settle_time_) {
    r.outcome = Outcome::succeeded;
    r.command = Command::stop();
    std::snprintf(buf, sizeof buf, "assembled: Fz = %.1f N at z = %.2f mm, |Fxy| = %.2f N", m.force(2), m.pose(2) * 1e3,
                  m.force.head<2>().norm());
    r.reason = buf;
    return r;
  }
  if (stalling && held >= stall_time_) {
    r.outcome = Outcome::failed;
    r.command = Command::stop();
    std::snprintf(buf, sizeof buf, "jammed: Fz = %.1f N held %.1f s at z = %.2f mm, %.2f mm from the seat", m.force(2),
                  held, m.pose(2) * 1e3, (m.pose(2) - seat_z_) * 1e3);
    r.reason = buf;
    return r;
  }
  r.command = Command::velocity(law_.velocity(m.force));
  return r;
}

}  // namespace cell::control
