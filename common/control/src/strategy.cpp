#include "cell/control/strategy.hpp"

#include "cell/control/active_compliance.hpp"
#include "cell/control/guarded.hpp"
#include "cell/control/move.hpp"

namespace cell::control {

const std::vector<std::string>& strategy_names() {
  static const std::vector<std::string> names = {"move", "guarded", "active-compliance"};
  return names;
}

const ParameterSpecs& strategy_parameters(const std::string& name) {
  if (name == "move") return MoveStrategy::specs();
  if (name == "guarded") return GuardedStrategy::specs();
  if (name == "active-compliance") return ActiveComplianceStrategy::specs();
  std::string allowed;
  for (const auto& n : strategy_names()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw ParameterError("unknown strategy '" + name + "'; allowed: " + allowed);
}

std::unique_ptr<Strategy> make_strategy(const std::string& name, const NamedValues& defaults,
                                        const NamedValues& request, const std::string& context) {
  const Parameters p = Parameters::resolve(strategy_parameters(name), defaults, request, context);
  if (name == "move") return std::make_unique<MoveStrategy>(p);
  if (name == "guarded") return std::make_unique<GuardedStrategy>(p);
  return std::make_unique<ActiveComplianceStrategy>(p);
}

}  // namespace cell::control
