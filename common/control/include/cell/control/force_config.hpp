#pragma once
// The 'force' section of the cell's configuration, as cell-force reads it: freshness
// deadlines, the safety limits of every task and each strategy's default parameters.
// Shared by cell-force and the in-process cell (cell::evaluation), so both run a
// strategy with the same defaults.

#include <map>
#include <string>

#include "cell/control/parameters.hpp"
#include "cell/control/task_supervisor.hpp"
#include "cell/core/config.hpp"

namespace cell::control {

struct ForceConfig {
  double wrench_timeout = 0.01;  ///< [s] no wrench for this long: the task fails
  double state_timeout = 0.02;   ///< [s] no robot state for this long: the task fails
  SafetyLimits limits;
  std::map<std::string, NamedValues> defaults;  ///< per strategy name
};

/// Reads `section` (keys wrench_timeout, state_timeout, limits{force, torque,
/// task_timeout}, strategies{<name>{<parameter>: value}}): every strategy name and
/// parameter is checked against the strategies' declared parameters and ranges.
/// Does not call section.finish() (the caller does). @throw ConfigError
ForceConfig force_config_from_config(const ConfigNode& section);

}  // namespace cell::control
