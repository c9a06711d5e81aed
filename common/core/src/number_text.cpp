#include "cell/core/number_text.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>

namespace cell {

std::string number_text(double v, int significant_digits) {
  std::ostringstream s;
  s << std::setprecision(significant_digits) << v;
  return s.str();
}

bool parse_integer(const std::string& text, long long& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtoll(text.c_str(), &end, 10);
  return !text.empty() && end != text.c_str() && *end == '\0' && errno == 0;
}

bool parse_finite_number(const std::string& text, double& out) {
  char* end = nullptr;
  errno = 0;
  out = std::strtod(text.c_str(), &end);
  return !text.empty() && end == text.c_str() + text.size() && errno == 0 && std::isfinite(out);
}

}  // namespace cell
