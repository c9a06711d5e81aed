#include "cell/core/progress.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>

namespace cell {
namespace {
double steady_seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}
}  // namespace

Progress::Progress(std::string what, std::string unit, std::size_t total, Options options, std::ostream& out,
                   Clock clock)
    : what_(std::move(what)),
      unit_(std::move(unit)),
      total_(total),
      options_(options),
      out_(out),
      clock_(clock ? std::move(clock) : Clock(steady_seconds)),
      start_(clock_()) {}

Progress::Progress(std::string what, std::string unit, std::size_t total, bool quiet)
    : Progress(std::move(what), std::move(unit), total, Options{quiet, ::isatty(2) == 1}, std::cerr) {}

Progress::~Progress() { finish(); }

void Progress::advance(std::size_t n) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ += n;
  write_locked(false);
}

void Progress::set(std::size_t done) {
  std::lock_guard<std::mutex> lock(mutex_);
  done_ = done;
  write_locked(false);
}

void Progress::finish() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (finished_) return;
  write_locked(true);
  finished_ = true;
}

void Progress::write_locked(bool final) {
  if (options_.quiet || finished_) return;
  const double now = clock_();
  const double interval = (options_.terminal ? options_.update_interval : options_.plain_interval).count();
  if (!final && now - last_write_ < interval) return;
  last_write_ = now;
  const std::string line = format(what_, unit_, done_, total_, now - start_);
  if (options_.terminal) {
    // pad over what is left of a longer previous line
    const std::size_t pad = last_length_ > line.size() ? last_length_ - line.size() : 0;
    out_ << '\r' << line << std::string(pad, ' ');
    if (final) out_ << '\n';
    last_length_ = line.size();
  } else {
    out_ << line << '\n';
  }
  out_.flush();
}

std::string Progress::format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) seconds = 0;
  const long s = std::lround(seconds);
  char buf[64];
  if (s < 60)
    std::snprintf(buf, sizeof buf, "%ld s", s);
  else if (s < 3600)
    std::snprintf(buf, sizeof buf, "%ld min %02ld s", s / 60, s % 60);
  else
    std::snprintf(buf, sizeof buf, "%ld h %02ld min", s / 3600, (s % 3600) / 60);
  return buf;
}

std::string Progress::format(const std::string& what, const std::string& unit, std::size_t done, std::size_t total,
                             double elapsed) {
  std::string line = what + ": " + std::to_string(done);
  if (total > 0) line += "/" + std::to_string(total);
  line += " " + unit + ", " + format_duration(elapsed) + " elapsed";
  if (total > 0 && done >= total) {
    line += ", done";
  } else if (total > 0 && done > 0) {
    line += ", about " + format_duration(elapsed / double(done) * double(total - done)) + " left";
  }
  return line;
}

}  // namespace cell
