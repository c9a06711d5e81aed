#pragma once
// cell-bench's JSON output (--json). No DDS here.

#include <ostream>
#include <string>

#include "statistics.hpp"

namespace cell::bench {

/// `s` as a JSON string: '"' and '\' escaped, control characters written as spaces.
void json_string(std::ostream& out, const std::string& s);

/// `v` as a JSON number (6 significant digits), null if not finite.
void json_number(std::ostream& out, double v);

/// Nested JSON from dotted keys: "a.b.c_us" -> {"a": {"b": {"c_us": v}}}. A key's last
/// dotted part holding a dot (p99.9) stays whole: splitting stops at a part that starts
/// with a digit.
void json_figures(std::ostream& out, const Figures& f, int indent);

}  // namespace cell::bench
