#include "cell/control/parameters.hpp"

#include <cmath>
#include <sstream>

namespace cell::control {
namespace {

const ParameterSpec* find(const ParameterSpecs& specs, const std::string& name) {
  for (const auto& s : specs)
    if (s.name == name) return &s;
  return nullptr;
}

void apply(const ParameterSpecs& specs, const NamedValues& values, const std::string& context,
           std::map<std::string, double>& out) {
  for (const auto& [name, value] : values) {
    const ParameterSpec* spec = find(specs, name);
    if (!spec) {
      std::string allowed;
      for (const auto& s : specs) allowed += (allowed.empty() ? "" : ", ") + s.name;
      throw ParameterError(context + ": unknown parameter '" + name + "'; allowed: " + allowed);
    }
    std::ostringstream range;
    range << "[" << spec->lo << ", " << spec->hi << "] " << spec->unit;
    if (!std::isfinite(value))
      throw ParameterError(context + ": parameter '" + name + "' is not finite; allowed: " + range.str());
    if (value < spec->lo || value > spec->hi) {
      std::ostringstream m;
      m << context << ": parameter '" << name << "' = " << value << " is out of range; allowed: " << range.str();
      throw ParameterError(m.str());
    }
    out[name] = value;
  }
}

}  // namespace

Parameters Parameters::resolve(const ParameterSpecs& specs, const NamedValues& defaults,
                               const NamedValues& request, const std::string& context) {
  Parameters p;
  for (const auto& s : specs) p.values_[s.name] = s.fallback;
  apply(specs, defaults, context + " configuration", p.values_);
  apply(specs, request, context, p.values_);
  for (const auto& s : specs)
    if (!s.optional && std::isnan(p.values_[s.name]))
      throw ParameterError(context + ": parameter '" + s.name + "' is required (" + s.help + ")");
  return p;
}

void Parameters::check(const ParameterSpecs& specs, const NamedValues& values, const std::string& context) {
  std::map<std::string, double> scratch;
  apply(specs, values, context, scratch);
}

double Parameters::get(const std::string& name) const { return values_.at(name); }

bool Parameters::given(const std::string& name) const { return !std::isnan(values_.at(name)); }

}  // namespace cell::control
