#pragma once
// Fixed-rate loop timing: sleeps to absolute deadlines on CLOCK_MONOTONIC, so the period
// does not drift with the work done in each cycle. Never allocates after construction.

#include <cstdint>
#include <ctime>
#include <string>

#include "cell/core/config.hpp"

namespace cell {

/// CLOCK_REALTIME now [ns]: the stamp carried by samples (comparable across hosts).
int64_t realtime_ns();
/// CLOCK_MONOTONIC now [ns]: for deadlines and intervals within one host.
int64_t monotonic_ns();
/// timespec <-> ns, for clock and timer system calls.
inline int64_t to_ns(const timespec& t) { return int64_t(t.tv_sec) * 1000000000LL + t.tv_nsec; }
inline timespec from_ns(int64_t ns) {
  timespec t;
  t.tv_sec = static_cast<time_t>(ns / 1000000000LL);
  t.tv_nsec = static_cast<long>(ns % 1000000000LL);
  return t;
}

class PeriodicTimer {
 public:
  /// @param period_ns loop period [ns], > 0
  explicit PeriodicTimer(int64_t period_ns);
  /// Sleeps until the next deadline. If the loop is late by more than a whole period,
  /// the schedule is reset to now (cycles are skipped, not bunched) and counted.
  void wait();
  int64_t period_ns() const { return period_ns_; }
  /// Lateness of the latest wake-up with respect to its deadline [ns].
  int64_t last_lateness_ns() const { return last_lateness_ns_; }
  uint64_t cycles() const { return cycles_; }
  uint64_t overruns() const { return overruns_; }

 private:
  int64_t period_ns_;
  timespec next_{};
  int64_t last_lateness_ns_ = 0;
  uint64_t cycles_ = 0;
  uint64_t overruns_ = 0;
};

/// Real-time options of a service loop (all off by default).
struct RealtimeOptions {
  int fifo_priority = 0;     ///< SCHED_FIFO priority 1..99, 0 = keep the default scheduler
  bool lock_memory = false;  ///< mlockall(MCL_CURRENT | MCL_FUTURE)
  int cpu = -1;              ///< pin the calling thread to this CPU, -1 = any
  bool enforce = true;       ///< a requested option that cannot be applied stops the service
};

/// Reads the optional `realtime` mapping of a service's section (keys fifo_priority
/// 0..99, lock_memory, cpu -1..1023); all off when absent. @throw ConfigError
RealtimeOptions realtime_options_from_config(const ConfigNode& service_section);

/// Applies `o` and logs the result; throws std::runtime_error if an option failed and
/// `o.enforce` is set, else logs a warning.
void apply_realtime_or_throw(const RealtimeOptions& o);

/// Applies the options to the calling thread/process. Returns an empty string on
/// success or a message naming what failed (the caller decides whether that is fatal).
std::string apply_realtime(const RealtimeOptions& options);

}  // namespace cell
