#pragma once
// Recording of a run to disk, so that nothing acknowledged is lost if the recorder dies.
//
// Format: a CSV file, one sample a line:
//   # cell run recording, task <id>, strategy <name>
//   t,x,y,z,theta,fx,fy,fz,mx,my,mz
//   0.000,0.55,0,0.065,0,0.01,...
//   # end <state> <reason>                  (only when the task ended while recording)
// Rows are written with write(2) as they come (nothing waits in a user-space buffer) and
// the file is fsync'd at most every `sync_period`; `durable_rows()` is the count of rows
// known to be on disk, which the recorder publishes as its acknowledgement. A reader
// ignores a truncated last line (the one a kill can cut).

#include <cstdint>
#include <string>
#include <vector>

#include "cell/learning/reference_trajectory.hpp"

namespace cell::learning {

struct RecordedSample {
  double t = 0.0;
  double pose[4] = {0, 0, 0, 0};
  double force[3] = {0, 0, 0};
  double torque[3] = {0, 0, 0};
};

/// Writes `s` as one CSV row, "t,x,y,z,theta,fx,fy,fz,mx,my,mz", without the newline, into
/// `buf`; returns its length (0 if it does not fit). t to the microsecond: two samples can come
/// well under 0.1 ms apart (a tick late by most of a period, then the next on time).
std::size_t format_run_row(const RecordedSample& s, char* buf, std::size_t size);

class RunRecorder {
 public:
  /// Creates (truncates) `path`. @throw LearningError if it cannot.
  RunRecorder(const std::string& path, const std::string& header_comment, double sync_period = 0.05);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  /// Appends one row (formatted on the stack, one write(2)). False on an I/O error.
  bool append(const RecordedSample& s, int64_t now_ns);
  /// fsync now if the sync period has passed since the last one (or `force`).
  bool sync(int64_t now_ns, bool force = false);
  /// Writes the end line and syncs.
  bool close(const std::string& end_comment, int64_t now_ns);

  uint64_t rows() const { return rows_; }
  uint64_t durable_rows() const { return durable_rows_; }
  const std::string& path() const { return path_; }

 private:
  std::string path_;
  int fd_ = -1;
  int64_t sync_period_ns_;
  int64_t last_sync_ns_ = 0;
  uint64_t rows_ = 0, durable_rows_ = 0;
};

/// Reads a recording (a truncated last line is ignored). Line numbers in errors.
/// @throw LearningError
std::vector<RunSample> load_run(const std::string& path);

}  // namespace cell::learning
