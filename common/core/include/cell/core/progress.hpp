#pragma once
// Progress of a long run (an evaluation's trials, a benchmark's steps, a calibration's
// contacts) on standard error, so that stdout keeps only the results:
//
//   cell-eval: 37/120 trials, 1 min 12 s elapsed, about 2 min 41 s left
//
// On a terminal, one line rewritten in place (\r) at most every update_interval; otherwise
// (a log file, a pipe, CI) plain lines at most every plain_interval, so that a log stays
// short. The last state is always written by finish(). Quiet: nothing at all.
// Thread-safe: worker threads may call advance() concurrently.

#include <chrono>
#include <cstddef>
#include <functional>
#include <iosfwd>
#include <mutex>
#include <string>

namespace cell {

class Progress {
 public:
  struct Options {
    bool quiet = false;
    /// The output is a terminal: rewrite one line. Default: isatty(stderr).
    bool terminal = false;
    std::chrono::duration<double> update_interval{0.2};  ///< terminal: least time between redraws
    std::chrono::duration<double> plain_interval{10.0};  ///< otherwise: least time between lines
  };
  /// Seconds on a monotonic clock; replaceable so that tests drive time.
  using Clock = std::function<double()>;

  /// @param what   the prefix, e.g. "cell-eval"
  /// @param unit   what is counted, e.g. "trials"
  /// @param total  how many there will be (0: unknown, no estimate of the time left)
  Progress(std::string what, std::string unit, std::size_t total, Options options, std::ostream& out, Clock clock = {});
  /// Writes to std::cerr, terminal = isatty(2).
  Progress(std::string what, std::string unit, std::size_t total, bool quiet);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  /// `n` more done; writes a line if the interval has passed.
  void advance(std::size_t n = 1);
  /// Sets the count (a step of a procedure whose steps are numbered).
  void set(std::size_t done);
  /// Writes the final state (once), ending the terminal line. Called by the destructor too.
  void finish();

  /// The line for `done` of `total` after `elapsed` seconds (without \r or newline).
  static std::string format(const std::string& what, const std::string& unit, std::size_t done, std::size_t total,
                            double elapsed);
  /// "4 s", "2 min 05 s", "1 h 03 min".
  static std::string format_duration(double seconds);

 private:
  void write_locked(bool final);

  std::string what_, unit_;
  std::size_t total_, done_ = 0;
  Options options_;
  std::ostream& out_;
  Clock clock_;
  double start_, last_write_ = -1e300;
  std::size_t last_length_ = 0;
  bool finished_ = false;
  std::mutex mutex_;
};

}  // namespace cell
