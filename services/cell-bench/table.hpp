#pragma once
// cell-bench's text table: every figure of every transport, with its ratio to its floor,
// and the targets. No DDS here.

#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "cyclictest.hpp"
#include "statistics.hpp"

namespace cell::bench {

/// `v` with `prec` decimals, "-" if NaN.
std::string fmt(double v, int prec = 1);

/// The table of `runs` (by transport), in the transports' `order`, after the idle jitter
/// floor measured by cyclictest and the `machine`'s description.
void print_table(std::ostream& out, const std::map<std::string, Figures>& runs, const std::vector<std::string>& order,
                 const Cyclictest& idle, const std::string& machine);

}  // namespace cell::bench
