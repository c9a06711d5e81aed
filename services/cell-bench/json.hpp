#pragma once
// cell-bench's JSON output (--json), through nlohmann's JSON. No DDS here.

#include <nlohmann/json.hpp>

#include "statistics.hpp"

namespace cell::bench {

/// Nested JSON from dotted keys: "a.b.c_us" -> {"a": {"b": {"c_us": v}}}, in the order the keys
/// first appear. A key's last dotted part holding a dot (p99.9) stays whole: splitting stops at
/// a part that starts with a digit. A figure that is not finite is null. A repeated key keeps
/// its place and its last value; a key that is also another's prefix becomes that one's object.
nlohmann::ordered_json figures_json(const Figures& f);

}  // namespace cell::bench
