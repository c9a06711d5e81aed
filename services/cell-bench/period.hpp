#pragma once
// The cell's cycle, as cell-bench measures it.

#include <cstdint>

namespace cell::bench {

constexpr int64_t kPeriodNs = 1000000;  // every loop of the cell runs at 1 kHz
constexpr int64_t kLateNs = 1000000;    // a cycle more than 1 ms late is counted apart

}  // namespace cell::bench
