#pragma once
// Active compliance with a fixed compliance frame (paper, section 2.3.2): hybrid control
// in which all three axes of the base frame are force-controlled, zero force desired
// along x and y and a positive force along z above the pins' deformation force, with a
// proportional law from force error to velocity.

#include "cell/control/strategy.hpp"

namespace cell::control {

/// v = K (F_measured - F_desired), each axis saturated at max_speed.
/// Sign: F is the force of the environment on the tool, so pushing down on a surface
/// reads +Fz; F_desired = (0, 0, +force_z) drives the tool down until it pushes with
/// force_z, and a lateral reaction moves the tool away from the obstacle.
struct ActiveComplianceLaw {
  Eigen::Vector3d desired{0, 0, 100.0};    ///< [N]
  Eigen::Vector3d gain{2e-3, 2e-3, 1e-4};  ///< [m/s/N] per axis
  double max_speed = 0.01;                 ///< [m/s] per axis
  Eigen::Vector4d velocity(const Eigen::Vector3d& f) const {
    Eigen::Vector4d v = Eigen::Vector4d::Zero();
    for (int i = 0; i < 3; ++i) {
      double vi = gain(i) * (f(i) - desired(i));
      v(i) = vi > max_speed ? max_speed : (vi < -max_speed ? -max_speed : vi);
    }
    return v;
  }
};

class ActiveComplianceStrategy : public Strategy {
 public:
  static const ParameterSpecs& specs();
  explicit ActiveComplianceStrategy(const Parameters& p);
  const char* name() const override { return "active-compliance"; }
  void start(const Measurement& m) override;
  StepResult step(const Measurement& m) override;

 private:
  ActiveComplianceLaw law_;
  double seat_z_, seat_tolerance_, force_tolerance_, settle_time_, stall_time_;
  double settled_since_ = -1.0;  ///< since when regulated and seated, -1 if not
  double stalled_since_ = -1.0;  ///< since when regulated but not seated, -1 if not
};

}  // namespace cell::control
