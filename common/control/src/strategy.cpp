#include "cell/control/strategy.hpp"

#include "cell/control/active_compliance.hpp"
#include "cell/control/c_surface.hpp"
#include "cell/control/follow.hpp"
#include "cell/control/guarded.hpp"
#include "cell/control/hybrid.hpp"
#include "cell/control/move.hpp"
#include "cell/control/screw.hpp"

namespace cell::control {

namespace {
template <class S>
std::unique_ptr<Strategy> make(const Parameters& p, const StrategyInputs&) {
  return std::make_unique<S>(p);
}
std::unique_ptr<Strategy> make_follow(const Parameters& p, const StrategyInputs& inputs) {
  return std::make_unique<FollowStrategy>(p, inputs.reference);
}
}  // namespace

const std::vector<StrategyInfo>& strategy_registry() {
  static const std::vector<StrategyInfo> registry = {
      {"move", "free move to a pose at bounded speed; fails on an unexpected contact", &MoveStrategy::specs,
       &make<MoveStrategy>},
      {"guarded", "guarded move along an axis until a force (paper 2.3.1)", &GuardedStrategy::specs,
       &make<GuardedStrategy>},
      {"active-compliance", "active compliance with a fixed compliance frame (paper 2.3.2)",
       &ActiveComplianceStrategy::specs, &make<ActiveComplianceStrategy>},
      {"c-surface", "the C-surface law, equations 1-8 (paper 2.4)", &CSurfaceStrategy::specs, &make<CSurfaceStrategy>},
      {"hybrid-fixed", "hybrid force/position control in a fixed compliance frame (compared with in 2.4)",
       &HybridFixedStrategy::specs, &make<HybridFixedStrategy>},
      {"hybrid-tool", "hybrid force/position control in the tool frame (compared with in 2.4)",
       &HybridToolStrategy::specs, &make<HybridToolStrategy>},
      {"follow", "follows the learnt reference trajectory, open loop or guided (paper 2.4, Figure 9)",
       &FollowStrategy::specs, &make_follow},
      {"screw", "screwing the plug: axial force, C-surface laterally, rotation (paper Phase 4)", &ScrewStrategy::specs,
       &make<ScrewStrategy>},
  };
  return registry;
}

const StrategyInfo& find_strategy(const std::string& name) {
  for (const auto& s : strategy_registry())
    if (name == s.name) return s;
  std::string allowed;
  for (const auto& s : strategy_registry()) allowed += (allowed.empty() ? "" : ", ") + std::string(s.name);
  throw ParameterError("unknown strategy '" + name + "'; allowed: " + allowed);
}

const std::vector<std::string>& strategy_names() {
  static const std::vector<std::string> names = [] {
    std::vector<std::string> n;
    for (const auto& s : strategy_registry()) n.emplace_back(s.name);
    return n;
  }();
  return names;
}

const ParameterSpecs& strategy_parameters(const std::string& name) { return find_strategy(name).parameters(); }

std::unique_ptr<Strategy> make_strategy(const std::string& name, const NamedValues& defaults,
                                        const NamedValues& request, const std::string& context,
                                        const StrategyInputs& inputs) {
  const StrategyInfo& s = find_strategy(name);
  return s.make(Parameters::resolve(s.parameters(), defaults, request, context), inputs);
}

}  // namespace cell::control
