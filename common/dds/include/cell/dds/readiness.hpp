#pragma once
// When the cell is ready for a task, as an operator's tool sees it: one rule for cellctl's
// wait-ready and the tests' clients.

#include <string>

#include "cell.h"

namespace cell::dds {

/// Fed with the newest samples a tool receives; ready once the robot state is not in fault,
/// the wrench is unflagged and cell-force's latest status says it hears both itself (what
/// the tool hears is no proof that cell-force does: discovery is pairwise).
class CellReadiness {
 public:
  void on_state(const msg::RobotState& s) { robot_ = s.mode() != msg::MODE_FAULT; }
  void on_wrench(const msg::Wrench& w) { sensor_ = w.flags() == 0; }
  /// The status is transient local and published again on every change of `ready`: the
  /// latest one received is cell-force's view now.
  void on_status(const msg::TaskStatus& t) {
    force_seen_ = true;
    force_ready_ = t.ready();
  }

  bool ready() const { return robot_ && sensor_ && force_ready_; }

  /// What is missing, each with the processes that provide it; empty when ready.
  std::string missing() const {
    std::string m;
    if (!robot_) m += " no robot state out of fault (cell-motion, cell-sim);";
    if (!sensor_) m += " no unflagged wrench (cell-sensor, cell-sim);";
    if (!force_seen_)
      m += " no task status (cell-force);";
    else if (!force_ready_)
      m += " cell-force does not hear a fresh wrench and robot state yet;";
    return m;
  }

 private:
  bool robot_ = false, sensor_ = false, force_seen_ = false, force_ready_ = false;
};

}  // namespace cell::dds
