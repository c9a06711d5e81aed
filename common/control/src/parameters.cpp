#include "cell/control/parameters.hpp"

#include <cmath>
#include <sstream>

namespace cell::control {
namespace {

std::string range_of(const ParameterSpec& s) {
  std::ostringstream range;
  range << "[" << s.lo << ", " << s.hi << "] " << s.unit;
  return range.str();
}

void apply(const ParameterSpecs& specs, const NamedValues& values, const std::string& context,
           std::map<std::string, double>& out) {
  for (const auto& [name, value] : values) {
    const ParameterSpec* spec = find_parameter(specs, name);
    if (!spec)
      throw ParameterError(context + ": unknown parameter '" + name + "'; allowed: " + allowed_parameters(specs));
    if (!std::isfinite(value))
      throw ParameterError(context + ": parameter '" + name + "' is not finite; allowed: " + range_of(*spec));
    if (value < spec->lo || value > spec->hi) {
      std::ostringstream m;
      m << context << ": parameter '" << name << "' = " << value << " is out of range; allowed: " << range_of(*spec);
      throw ParameterError(m.str());
    }
    out[spec->name] = value;  // an alias sets the parameter it names
  }
}

}  // namespace

const ParameterSpec* find_parameter(const ParameterSpecs& specs, const std::string& name) {
  for (const auto& s : specs) {
    if (s.name == name) return &s;
    for (const auto& a : s.aliases)
      if (a == name) return &s;
  }
  return nullptr;
}

std::string allowed_parameters(const ParameterSpecs& specs) {
  std::string allowed;
  for (const auto& s : specs) allowed += (allowed.empty() ? "" : ", ") + s.name + " " + range_of(s);
  return allowed;
}

Parameters Parameters::resolve(const ParameterSpecs& specs, const NamedValues& defaults, const NamedValues& request,
                               const std::string& context) {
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

double Parameters::get(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end())
    throw std::logic_error("a strategy reads parameter '" + name + "', which it does not declare");
  return it->second;
}

bool Parameters::given(const std::string& name) const { return !std::isnan(get(name)); }

}  // namespace cell::control
