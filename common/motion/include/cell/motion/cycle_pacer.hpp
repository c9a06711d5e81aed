#pragma once
// When cell-motion's servo cycles, DDS-free.
//
// The arm wants a steady set-point stream; a command wants to be applied the moment it
// arrives (it answers a wrench measured moments ago). The pacer gives both within a bound:
// cycles sit on a grid of one servo period whose phase is locked to the arrival of the
// command stream, and cycle n runs inside its window [E_n - early, E_n + late]:
//   - at the arrival of a command inside the window (applied at once),
//   - at the window's opening for a command that came before it, early for this slot (it
//     waits: the period never shrinks by more than early + late),
//   - at the window's close without a command (the servo holds its course). A command that
//     comes after the close, nearer to it than to the next opening, is late for its slot: it
//     is applied in the next window with that slot's own command (or at its close if none
//     comes).
// So the period stays within P -/+ (early + late + slew), whatever the chain before
// cell-motion does; early = late = 0 is a strictly fixed-rate servo at the stream's phase.
// The grid's phase follows the `lock_quantile` of the arrival offsets (the median by
// default): each command applied moves it toward its arrival, at most `slew` a cycle (a
// quantile tracker: a late command moves it by slew * min(1, q / (1 - q)), an early one by
// slew * min(1, (1 - q) / q), so that a fraction q of the commands come before the grid
// point; two commands a slot, a 2 kHz stream, balance out). A strictly fixed-rate servo
// locked at a high quantile (0.95, say) makes most commands wait a little rather than some
// wait a whole period.
// Without commands for `unlock_after` cycles the grid runs free at the period; the next
// command then re-locks it at once (that one cycle may come early). A cycle later than its
// window by a period or more (the machine stalled) skips the grid ahead rather than bunching
// cycles. Never allocates.

#include <cstdint>

#include "cell/core/config.hpp"

namespace cell::motion {

struct CyclePacerConfig {
  int64_t period_ns = 1'000'000;
  int64_t early_ns = 200'000;  ///< window before the locked phase
  int64_t late_ns = 500'000;   ///< window after it
  int64_t slew_ns = 2'000;     ///< phase correction per cycle
  double lock_quantile = 0.5;  ///< fraction of the commands to arrive before the grid point
  int unlock_after = 50;       ///< cycles without a command before the grid runs free
};

/// Reads `phase_window_early` and `phase_window_late` [s] of the motion section, each in
/// [0, period / 2] (defaults 0.2 and 0.5 periods), for a servo of `period_s`, and
/// `phase_lock_quantile` in [0.05, 0.95] (default 0.5). @throw ConfigError naming the key,
/// the range and, for the windows, the rate it comes from
CyclePacerConfig cycle_pacer_config_from_config(const ConfigNode& motion_section, double period_s);

class CyclePacer {
 public:
  /// Unlocked, with the first window closing one period after `now_ns` (CLOCK_MONOTONIC).
  CyclePacer(const CyclePacerConfig& config, int64_t now_ns);

  /// Before this, a command that has arrived waits (while locked; unlocked, it runs at once).
  int64_t opens_ns() const { return grid_ns_ - config_.early_ns; }
  /// At this, the cycle runs without a command.
  int64_t closes_ns() const { return grid_ns_ + config_.late_ns; }
  /// When the cycle should run, the newest waiting command having arrived at `arrival_ns`
  /// (a newer arrival can make it due sooner: ask again).
  int64_t due_ns(int64_t arrival_ns) const;

  /// To be called for each command a cycle applies, with when it arrived, before cycle_done.
  void command_applied(int64_t arrival_ns);
  /// To be called after each cycle, run at `now_ns`.
  void cycle_done(int64_t now_ns);

  bool locked() const { return locked_; }
  /// Offset of the latest command's arrival from its slot's grid point [ns] (tests, statistics).
  int64_t last_offset_ns() const { return last_offset_ns_; }
  /// Times the grid skipped whole periods because a cycle ran later than its window.
  uint64_t skipped() const { return skipped_; }

 private:
  CyclePacerConfig config_;
  // a late command moves the grid later by slew_later_ns_, an early one earlier by
  // slew_earlier_ns_: in the ratio that balances them at the lock quantile
  int64_t slew_later_ns_, slew_earlier_ns_;
  int64_t grid_ns_;  ///< E_n of the next cycle
  bool locked_ = false;
  int cycles_without_command_ = 0;
  int64_t last_offset_ns_ = 0;
  uint64_t skipped_ = 0;
  // the commands of the cycle in progress
  int applied_ = 0;
  int64_t newest_ns_ = -1;
  int64_t slew_sum_ns_ = 0;

  /// The arrival's offset from the grid point of the slot it belongs to.
  int64_t slot_offset_ns(int64_t arrival_ns) const;
};

}  // namespace cell::motion
