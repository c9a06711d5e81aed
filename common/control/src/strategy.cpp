#include "cell/control/strategy.hpp"

#include "cell/control/active_compliance.hpp"
#include "cell/control/c_surface.hpp"
#include "cell/control/follow.hpp"
#include "cell/control/guarded.hpp"
#include "cell/control/move.hpp"
#include "cell/control/screw.hpp"

namespace cell::control {

const std::vector<std::string>& strategy_names() {
  static const std::vector<std::string> names = {"move", "guarded", "active-compliance",
                                                "c-surface", "hybrid-fixed", "hybrid-tool", "follow", "screw"};
  return names;
}

const ParameterSpecs& strategy_parameters(const std::string& name) {
  if (name == "move") return MoveStrategy::specs();
  if (name == "guarded") return GuardedStrategy::specs();
  if (name == "active-compliance") return ActiveComplianceStrategy::specs();
  if (name == "c-surface") return CSurfaceStrategy::specs();
  if (name == "hybrid-fixed") return HybridFixedStrategy::specs();
  if (name == "hybrid-tool") return HybridToolStrategy::specs();
  if (name == "follow") return FollowStrategy::specs();
  if (name == "screw") return ScrewStrategy::specs();
  std::string allowed;
  for (const auto& n : strategy_names()) allowed += (allowed.empty() ? "" : ", ") + n;
  throw ParameterError("unknown strategy '" + name + "'; allowed: " + allowed);
}

std::unique_ptr<Strategy> make_strategy(const std::string& name, const NamedValues& defaults,
                                        const NamedValues& request, const std::string& context,
                                        const StrategyInputs& inputs) {
  const Parameters p = Parameters::resolve(strategy_parameters(name), defaults, request, context);
  if (name == "follow") return std::make_unique<FollowStrategy>(p, inputs.reference);
  if (name == "move") return std::make_unique<MoveStrategy>(p);
  if (name == "guarded") return std::make_unique<GuardedStrategy>(p);
  if (name == "c-surface") return std::make_unique<CSurfaceStrategy>(p);
  if (name == "hybrid-fixed") return std::make_unique<HybridFixedStrategy>(p);
  if (name == "hybrid-tool") return std::make_unique<HybridToolStrategy>(p);
  if (name == "screw") return std::make_unique<ScrewStrategy>(p);
  return std::make_unique<ActiveComplianceStrategy>(p);
}

}  // namespace cell::control
