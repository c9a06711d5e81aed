#pragma once
// Runs one strategy as a task and enforces what holds for every strategy: a force and a
// torque limit (exceeding either aborts the task and stops the robot), a time limit, and
// the peak forces reported with the result. DDS-free.

#include <memory>

#include "cell/control/strategy.hpp"

namespace cell::control {

struct SafetyLimits {
  double force_limit = 200.0;  ///< [N] any |F_i| above this aborts
  double torque_limit = 20.0;  ///< [N*m] any |M_i| above this aborts
  double timeout = 60.0;       ///< [s] a task still running after this fails
};

class TaskSupervisor {
 public:
  TaskSupervisor(std::unique_ptr<Strategy> strategy, const SafetyLimits& limits);

  /// First measurement of the task; its time is taken as t = 0 by the caller.
  void start(const Measurement& m);
  /// One cycle. Limits are checked before the strategy runs, so an excessive force stops
  /// the robot whatever the strategy would have done.
  StepResult step(const Measurement& m);

  const Strategy& strategy() const { return *strategy_; }
  const Eigen::Vector3d& peak_force() const { return peak_force_; }
  const Eigen::Vector3d& peak_torque() const { return peak_torque_; }
  bool finished() const { return finished_; }

 private:
  std::unique_ptr<Strategy> strategy_;
  SafetyLimits limits_;
  Eigen::Vector3d peak_force_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d peak_torque_ = Eigen::Vector3d::Zero();
  bool finished_ = false;
};

}  // namespace cell::control
