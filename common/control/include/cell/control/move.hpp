#pragma once
// "move": free-space motion to a pose target, streamed as pose commands. Fails on any
// contact force above `contact_force` (an unexpected contact is a fault, not something
// to push through).

#include "cell/control/strategy.hpp"

namespace cell::control {

class MoveStrategy : public Strategy {
 public:
  static const ParameterSpecs& specs();
  explicit MoveStrategy(const Parameters& p);
  const char* name() const override { return "move"; }
  void start(const Measurement& m) override;
  StepResult step(const Measurement& m) override;

 private:
  Pose goal_;
  double speed_, angular_speed_, tolerance_, angular_tolerance_, contact_force_;
};

}  // namespace cell::control
