#pragma once
// What the strategies' sources share (not installed): step results that stop the robot,
// the finiteness of a measurement, 0/1 parameters, joining parameter tables.

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <string>

#include "cell/control/parameters.hpp"
#include "cell/control/strategy.hpp"

namespace cell::control::detail {

inline double clamp_abs(double v, double limit) { return std::max(-limit, std::min(limit, v)); }

inline bool finite(const Measurement& m) {
  return std::isfinite(m.time) && m.force.allFinite() && m.torque.allFinite() && m.pose.allFinite();
}

/// The task fails with `why`; the robot stops.
inline StepResult fail(const char* why) {
  StepResult r;
  r.outcome = Outcome::failed;
  r.command = Command::stop();
  r.reason = why;
  return r;
}

/// The task ends with `o` and `reason` (taken); the robot stops.
inline StepResult end(Outcome o, std::string& reason) {
  StepResult r;
  r.outcome = o;
  r.command = Command::stop();
  r.reason.swap(reason);
  return r;
}

/// A 0/1 parameter. @throw ParameterError
inline bool flag(const Parameters& p, const char* name, const char* context) {
  const double v = p.get(name);
  if (v != 0.0 && v != 1.0) throw ParameterError(std::string(context) + ": parameter '" + name + "' must be 0 or 1");
  return v == 1.0;
}

inline ParameterSpecs concat(std::initializer_list<const ParameterSpecs*> parts) {
  ParameterSpecs s;
  for (const ParameterSpecs* part : parts) s.insert(s.end(), part->begin(), part->end());
  return s;
}

}  // namespace cell::control::detail
