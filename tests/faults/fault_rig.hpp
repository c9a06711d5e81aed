#pragma once
// The fault suite's rig: a cell of the five services on a private domain (CellProcesses),
// an operator (CellClient), and a recorder of the wire that keeps every robot state, joint
// state, task status and learning status with its arrival time, so that a row measures from
// the wire what an integrator would: who noticed the fault and how, when the robot stopped,
// what the task reported, what cell-learn had acknowledged and what is on disk. Each row
// writes its measurements as one JSON object, collected into the table by scripts/faults.

#include <algorithm>
#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "cell/core/config.hpp"
#include "support/cell_processes.hpp"

namespace cell::faults {

using namespace std::chrono_literals;
namespace fs = std::filesystem;

const std::vector<std::string> kServices = {"cell-sim", "cell-sensor", "cell-motion", "cell-force", "cell-learn"};
// deploy/scenes/phase1/scene.xml: the pins' axis, the seated plug's TCP height, the start height.
constexpr double kPinsX = 0.55, kPinsY = 0.0, kSeatZ = 0.04, kStartZ = 0.065;

/// The deadlines the bounds are made of, from the cell's configuration.
struct Deadlines {
  double command_timeout, state_timeout, stale_timeout, servo_period, sensor_period;
  static Deadlines load(const std::string& config) {
    ConfigNode root = ConfigNode::load_file(config);
    Deadlines d{};
    ConfigNode motion = root.section("motion");
    d.command_timeout = motion.number("command_timeout", 0, 10);
    d.state_timeout = motion.number("state_timeout", 0, 10);
    d.servo_period = 1.0 / motion.number("rate_hz", 1, 1e5);
    ConfigNode sensor = root.section("sensor");
    d.stale_timeout = sensor.number("stale_timeout", 0, 10);
    d.sensor_period = 1.0 / sensor.number("rate_hz", 1, 1e5);
    return d;
  }
};

/// Everything the cell says on the topics a row judges by, with arrival times.
class WireRecorder {
 public:
  explicit WireRecorder(cell::dds::Participant& p)
      : states_(p, topics::kRobotState, qos::kStreamReader),
        joints_(p, topics::kSimJointState, qos::kStreamReader),
        tasks_(p, topics::kTaskStatus, qos::kStatusReader),
        learn_(p, topics::kLearnStatus, qos::kStatusReader),
        thread_([this] { run(); }) {}
  ~WireRecorder() {
    stop_ = true;
    thread_.join();
  }

  template <class T>
  struct Stamped {
    int64_t rx_ns;  // CLOCK_REALTIME at arrival
    T sample;
  };

  std::vector<Stamped<msg::RobotState>> states() {
    std::lock_guard<std::mutex> l(mutex_);
    return robot_;
  }
  std::vector<Stamped<msg::JointState>> joints() {
    std::lock_guard<std::mutex> l(mutex_);
    return joint_;
  }
  std::vector<Stamped<msg::TaskStatus>> tasks() {
    std::lock_guard<std::mutex> l(mutex_);
    return task_;
  }
  std::vector<Stamped<msg::LearnStatus>> learn() {
    std::lock_guard<std::mutex> l(mutex_);
    return learn_status_;
  }
  /// Drops what was recorded so far (a row's recording starts at its task).
  void clear() {
    std::lock_guard<std::mutex> l(mutex_);
    robot_.clear();
    joint_.clear();
    task_.clear();
  }
  /// The most rows cell-learn acknowledged as durable for `task`.
  uint64_t rows_acknowledged(uint32_t task) {
    std::lock_guard<std::mutex> l(mutex_);
    uint64_t n = 0;
    for (const auto& s : learn_status_)
      if (s.sample.recording_task_id() == task) n = std::max<uint64_t>(n, s.sample.rows_durable());
    return n;
  }

 private:
  void run() {
    msg::RobotState s;
    msg::JointState j;
    msg::TaskStatus t;
    msg::LearnStatus l;
    while (!stop_) {
      states_.wait(std::chrono::milliseconds(2));
      std::lock_guard<std::mutex> lock(mutex_);
      while (states_.take(s)) robot_.push_back({realtime_ns(), s});
      while (joints_.take(j)) joint_.push_back({realtime_ns(), j});
      while (tasks_.take(t)) task_.push_back({realtime_ns(), t});
      while (learn_.take(l)) learn_status_.push_back({realtime_ns(), l});
    }
  }

  cell::dds::Reader<msg::RobotStatePubSubType> states_;
  cell::dds::Reader<msg::JointStatePubSubType> joints_;
  cell::dds::Reader<msg::TaskStatusPubSubType> tasks_;
  cell::dds::Reader<msg::LearnStatusPubSubType> learn_;
  std::mutex mutex_;
  std::vector<Stamped<msg::RobotState>> robot_;
  std::vector<Stamped<msg::JointState>> joint_;
  std::vector<Stamped<msg::TaskStatus>> task_;
  std::vector<Stamped<msg::LearnStatus>> learn_status_;
  std::atomic<bool> stop_{false};
  std::thread thread_;  // last: started once the rest is built
};

/// One row of the table, written as JSON for scripts/faults.
struct RowResult {
  std::string row, fault, bound_name;
  std::string detected_by = "nobody", signal;
  double stop_ms = -1, bound_ms = -1, task_end_ms = -1, at_rest_ms = -1;
  std::string task_state, task_reason;
  uint64_t rows_acknowledged = 0, rows_on_disk = 0;
  bool recovered = false;
  std::string notes;

  std::string json() const {
    std::ostringstream o;
    o << "{\"row\": " << quote(row) << ", \"fault\": " << quote(fault) << ", \"detected_by\": " << quote(detected_by)
      << ", \"signal\": " << quote(signal) << ", \"stop_ms\": " << num(stop_ms) << ", \"bound\": " << quote(bound_name)
      << ", \"bound_ms\": " << num(bound_ms) << ", \"task_end_ms\": " << num(task_end_ms)
      << ", \"at_rest_ms\": " << num(at_rest_ms) << ", \"task_state\": " << quote(task_state)
      << ", \"task_reason\": " << quote(task_reason) << ", \"rows_acknowledged\": " << rows_acknowledged
      << ", \"rows_on_disk\": " << rows_on_disk
      << ", \"rows_lost\": " << (rows_acknowledged > rows_on_disk ? rows_acknowledged - rows_on_disk : 0)
      << ", \"recovered\": " << (recovered ? "true" : "false") << ", \"notes\": " << quote(notes) << "}";
    return o.str();
  }
  void write(const std::string& dir) const {
    fs::create_directories(dir);
    std::ofstream(dir + "/" + row + ".json") << json() << "\n";
  }

 private:
  static std::string num(double v) {
    if (v < 0 || !std::isfinite(v)) return "null";
    std::ostringstream o;
    o.precision(1);
    o << std::fixed << v;
    return o.str();
  }
  static std::string quote(const std::string& s) {
    std::string out = "\"";
    for (char c : s) {
      if (c == '"' || c == '\\')
        out += '\\', out += c;
      else if (c == '\n')
        out += "\\n";
      else if (static_cast<unsigned char>(c) < 0x20)
        out += ' ';
      else
        out += c;
    }
    return out + "\"";
  }
};

/// Lines of `path` from line `from` (0-based) on that contain `needle`.
inline size_t count_lines(const std::string& path, const std::string& needle, size_t from = 0) {
  std::ifstream in(path);
  size_t n = 0, i = 0;
  for (std::string line; std::getline(in, line); ++i)
    if (i >= from && line.find(needle) != std::string::npos) ++n;
  return n;
}
inline size_t line_count(const std::string& path) { return count_lines(path, ""); }

/// Data rows of a cell-learn recording (not its comments nor its column header).
inline uint64_t recorded_rows(const fs::path& csv) {
  std::ifstream in(csv);
  uint64_t n = 0;
  for (std::string line; std::getline(in, line);)
    if (!line.empty() && line[0] != '#' && line[0] != 't') ++n;
  return n;
}

inline double tcp_speed(const msg::RobotState& s) {
  return std::sqrt(s.twist()[0] * s.twist()[0] + s.twist()[1] * s.twist()[1] + s.twist()[2] * s.twist()[2]);
}
/// The arm at rest by its own joint state: every joint slower than 1 mm/s at the TCP
/// (q1, q2 over the 0.8 m reach; q3 in m/s; q4 in rad/s, 0.01).
inline bool joints_at_rest(const msg::JointState& j) {
  return std::abs(j.velocity()[0]) * 0.8 < 1e-3 && std::abs(j.velocity()[1]) * 0.35 < 1e-3 &&
         std::abs(j.velocity()[2]) < 1e-3 && std::abs(j.velocity()[3]) < 1e-2;
}

}  // namespace cell::faults
