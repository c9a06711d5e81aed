#include "cell/control/force_config.hpp"

#include "cell/control/strategy.hpp"

namespace cell::control {

ForceConfig force_config_from_config(const ConfigNode& s) {
  ForceConfig c;
  c.wrench_timeout = s.number("wrench_timeout", 1e-3, 1.0);
  c.state_timeout = s.number("state_timeout", 1e-3, 1.0);
  ConfigNode limits = s.section("limits");
  c.limits.force_limit = limits.number("force", 1.0, 5000.0);
  c.limits.torque_limit = limits.number("torque", 0.01, 500.0);
  c.limits.timeout = limits.number("task_timeout", 0.1, 3600.0);
  limits.finish();
  if (s.has("strategies")) {
    ConfigNode strategies = s.section("strategies");
    for (const auto& name : strategies.keys()) {
      const ParameterSpecs* specs = nullptr;
      try {
        specs = &strategy_parameters(name);
      } catch (const ParameterError& e) {
        strategies.fail(name, e.what());
      }
      ConfigNode one = strategies.section(name);
      NamedValues values;
      for (const auto& key : one.keys()) {
        const ParameterSpec* spec = find_parameter(*specs, key);
        if (!spec) one.fail(key, "unknown parameter of " + name + "; allowed: " + allowed_parameters(*specs));
        // null: a variant unsets what its base set; the strategy's own default applies
        if (!one.has(key)) continue;
        values.emplace_back(spec->name, one.number(key, spec->lo, spec->hi));
      }
      c.defaults[name] = values;
    }
  }
  return c;
}

}  // namespace cell::control
