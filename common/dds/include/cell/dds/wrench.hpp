#pragma once
// What a wrench sample's flags (idl/cell.idl, Wrench.flags) mean to those who use it.

#include <cstdint>
#include <string>

#include "cell.h"

namespace cell::dds {

/// False for a sample that is no measurement: a stale notice (no reading came in time, stamped
/// when the sensor gave up waiting) or a reading taken before the tare. A saturated sample
/// is a measurement, of a load beyond the sensor's range: it is for the consumer to judge.
inline bool is_measurement(const msg::Wrench& w) {
  return (w.flags() & (msg::WRENCH_STALE | msg::WRENCH_UNTARED)) == 0;
}

/// The flags set, as words: "stale saturated untared".
inline std::string flags_text(uint32_t flags) {
  std::string t;
  if (flags & msg::WRENCH_STALE) t += "stale ";
  if (flags & msg::WRENCH_SATURATED) t += "saturated ";
  if (flags & msg::WRENCH_UNTARED) t += "untared ";
  if (!t.empty()) t.pop_back();
  return t;
}

}  // namespace cell::dds
