#include "cell/drivers/bcap.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <pthread.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <stdexcept>

#include "cell/core/periodic.hpp"

namespace cell::drivers::bcap {
namespace {

constexpr double kDeg = 180.0 / M_PI;

std::string fmt(const char* f, double a, double b) {
  char buf[128];
  std::snprintf(buf, sizeof buf, f, a, b);
  return buf;
}

void sleep_ns(int64_t ns) {
  const timespec t = from_ns(ns);
  nanosleep(&t, nullptr);
}

}  // namespace

Config config_from_config(const ConfigNode& motion_section, const ScaraGeometry& robot) {
  Config c;
  c.robot_geometry = robot;
  const ConfigNode s = motion_section.section("bcap");
  c.address = s.text("address");
  in_addr parsed{};
  if (inet_pton(AF_INET, c.address.c_str(), &parsed) != 1)
    s.fail("address",
           "expected the controller's IPv4 address, such as 192.168.0.1 (a name would need a lookup at "
           "start-up), got '" +
               c.address + "'");
  c.port = static_cast<uint16_t>(s.integer_or("port", kDefaultPort, 1, 65535));
  c.transport = s.text_or("transport", "tcp", {"tcp", "udp"}) == "udp" ? Transport::udp : Transport::tcp;
  c.udp_retries = static_cast<int>(s.integer_or("udp_retries", 3, 1, 7));
  c.provider = s.text_or("provider", c.provider);
  c.robot = s.text_or("robot", c.robot);
  c.cycle = s.number_or("cycle", 0.008, 0.001, 0.1);
  c.reply_margin = s.number_or("reply_margin", 0.004, 0.0005, 0.5);
  c.setup_timeout = s.number_or("setup_timeout", 2.0, 0.05, 60.0);
  c.arm_length_variable = s.text_or("arm_length_variable", c.arm_length_variable);
  c.lower_limit_variable = s.text_or("lower_limit_variable", c.lower_limit_variable);
  c.upper_limit_variable = s.text_or("upper_limit_variable", c.upper_limit_variable);
  c.j3_sign = static_cast<int>(s.integer_or("j3_sign", 1, -1, 1));
  if (c.j3_sign == 0) s.fail("j3_sign", "expected 1 (J3 grows upward, as q3) or -1 (downward), got 0");
  c.j3_offset = s.number_or("j3_offset", 0.0, -1.0, 1.0);
  s.finish();
  return c;
}

std::vector<double> to_wire(const Joints& q, const Config& c) {
  return {q(0) * kDeg, q(1) * kDeg, c.j3_sign * (q(2) - c.j3_offset) * 1e3, q(3) * kDeg};
}

Joints from_wire(const std::vector<double>& j, const Config& c) {
  return Joints(j[0] / kDeg, j[1] / kDeg, c.j3_sign * j[2] * 1e-3 + c.j3_offset, j[3] / kDeg);
}

Joints limit_step(const Joints& target, const Joints& previous, const ScaraGeometry& g, double cycle) {
  Joints q = target.cwiseMax(g.q_min).cwiseMin(g.q_max);
  const Joints step = g.qd_max * cycle;
  return q.cwiseMax(previous - step).cwiseMin(previous + step);
}

Arm::Arm(const Config& config) : config_(config), endpoint_(config.address + ":" + std::to_string(config.port)) {
  sockaddr_in controller{};
  controller.sin_family = AF_INET;
  controller.sin_port = htons(config_.port);
  if (inet_pton(AF_INET, config_.address.c_str(), &controller.sin_addr) != 1)
    throw std::runtime_error("bcap: '" + config_.address + "' is not an IPv4 address");
  // bounded by setup_timeout, and tried again while refused: a controller (or cell-sim)
  // still starting up is waited for, an unplugged one does not hang the service
  const int64_t deadline = monotonic_ns() + static_cast<int64_t>(config_.setup_timeout * 1e9);
  std::string why;
  const bool udp = config_.transport == Transport::udp;
  for (;;) {
    fd_ = socket(AF_INET, (udp ? SOCK_DGRAM : SOCK_STREAM) | SOCK_CLOEXEC | SOCK_NONBLOCK, 0);
    if (fd_ < 0)
      throw std::runtime_error(std::string("bcap: cannot open a ") + (udp ? "UDP" : "TCP") +
                               " socket: " + std::strerror(errno));
    int so_error = 0;
    if (connect(fd_, reinterpret_cast<const sockaddr*>(&controller), sizeof controller) != 0) {
      so_error = errno;
      if (so_error == EINPROGRESS) {
        pollfd p{fd_, POLLOUT, 0};
        const int64_t left_ms = std::max<int64_t>(1, (deadline - monotonic_ns()) / 1000000);
        if (poll(&p, 1, static_cast<int>(left_ms)) <= 0) {
          so_error = ETIMEDOUT;
        } else {
          socklen_t len = sizeof so_error;
          getsockopt(fd_, SOL_SOCKET, SO_ERROR, &so_error, &len);
        }
      }
    }
    if (so_error == 0) break;
    close_socket();
    why = std::strerror(so_error);
    if (so_error != ECONNREFUSED || monotonic_ns() + 100000000 > deadline)
      throw std::runtime_error("bcap: cannot connect to the controller at " + endpoint_ + " within " +
                               fmt("%.2f s", config_.setup_timeout, 0) + ": " + why +
                               " (is it powered and reachable, with b-CAP enabled on that port?)");
    sleep_ns(100000000);
  }
  const int on = 1;
  if (!udp) setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &on, sizeof on);  // one packet a cycle: no Nagle delay

  try {
    const std::vector<Variant> connect_args = {Variant::bstr(""), Variant::bstr(config_.provider),
                                               Variant::bstr(config_.address), Variant::bstr("")};
    // over UDP a controller not listening yet shows as a refused datagram: waited for, as a
    // refused TCP connection is above
    while (!call(kControllerConnect, connect_args, static_cast<int64_t>(config_.setup_timeout * 1e9))) {
      if (!refused_ || monotonic_ns() + 100000000 > deadline)
        throw std::runtime_error("bcap: Controller_Connect: " + error_ +
                                 (refused_ ? " (is it powered and reachable, with b-CAP enabled on that port?)" : ""));
      sleep_ns(100000000);
    }
    if (reply_.args.empty() || !reply_.args[0].is_integer())
      throw std::runtime_error("bcap: Controller_Connect's reply carries no handle");
    controller_ = static_cast<uint32_t>(reply_.args[0].integer);
    have_controller_ = true;
    call_or_throw(kControllerGetRobot, {Variant::ui4(controller_), Variant::bstr(config_.robot), Variant::bstr("")},
                  "Controller_GetRobot(" + config_.robot + ")");
    if (reply_.args.empty() || !reply_.args[0].is_integer())
      throw std::runtime_error("bcap: Controller_GetRobot's reply carries no handle");
    robot_ = static_cast<uint32_t>(reply_.args[0].integer);
    have_robot_ = true;
    check_kinematics();
    const int64_t timeout = static_cast<int64_t>(config_.setup_timeout * 1e9);
    if (!execute("CurJnt", Variant::empty(), timeout)) throw std::runtime_error("bcap: CurJnt: " + error_);
    if (reply_.args.empty() || reply_.args[0].reals.size() < 4)
      throw std::runtime_error("bcap: CurJnt's reply is not the joints (VT_R8|VT_ARRAY of at least 4)");
    state_.q = from_wire(reply_.args[0].reals, config_);
    setpoint_ = state_.q;
    if (!state_.q.allFinite()) throw std::runtime_error("bcap: CurJnt gave joints that are not finite");
    if (!execute("TakeArm", Variant::i4_array({0, 1}), timeout)) throw std::runtime_error("bcap: TakeArm: " + error_);
    arm_taken_ = true;
    if (!execute("Motor", Variant::i4_array({1, 0}), timeout)) throw std::runtime_error("bcap: Motor on: " + error_);
    motor_on_ = true;
    if (!execute("slvChangeMode", Variant::i4(kSlaveModeJoint0), timeout))
      throw std::runtime_error("bcap: slvChangeMode 0x002: " + error_ + " (is the slave mode licence enabled?)");
    slave_ = true;
  } catch (...) {
    shut_down();
    throw;
  }
  thread_ = std::thread([this] { loop(); });
}

Arm::~Arm() {
  stopping_ = true;
  if (thread_.joinable()) thread_.join();
  shut_down();
}

std::string Arm::description() const {
  char buf[96];
  std::snprintf(buf, sizeof buf, ", slave mode J-type, cycle %.1f ms", config_.cycle * 1e3);
  return std::string("bcap (DENSO b-CAP over ") + (config_.transport == Transport::udp ? "UDP" : "TCP") + " to " +
         endpoint_ + ", " + config_.provider + buf + ")";
}

bool Arm::read_state(ArmState& out) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (!new_state_) return false;
  out = state_;
  new_state_ = false;
  return true;
}

bool Arm::write_setpoint(const Joints& q, const Joints& qd) {
  (void)qd;  // slave mode J-type takes positions; the controller derives its own velocity
  if (failed_.load(std::memory_order_relaxed) || !q.allFinite()) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  setpoint_ = q;
  return true;
}

bool Arm::failed(std::string& reason) const {
  if (!failed_.load(std::memory_order_acquire)) return false;
  std::lock_guard<std::mutex> lock(mutex_);
  reason = reason_;
  return true;
}

void Arm::fail(const std::string& reason) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    reason_ = reason;
    new_state_ = false;
  }
  failed_.store(true, std::memory_order_release);
  log_error(reason);
}

uint16_t Arm::next_serial() {
  serial_ = serial_ == 0xffff ? 1 : serial_ + 1;  // 1..0xffff, as bcapclient.py counts
  return serial_;
}

bool Arm::accept_reply() {
  last_hresult_ = reply_.id;
  if (reply_.id >= 0) return true;
  error_ = "HRESULT " + hresult_hex(reply_.id);
  const std::string meaning = hresult_meaning(reply_.id);
  if (!meaning.empty()) error_ += " (" + meaning + ")";
  for (const Variant& a : reply_.args)
    if (a.vt == kVtBstr && !a.text.empty()) error_ += ": " + a.text;
  return false;
}

bool Arm::call(int32_t id, const std::vector<Variant>& args, int64_t timeout_ns, int tries) {
  if (fd_ < 0) {
    error_ = "the connection is closed";
    return false;
  }
  request_.serial = next_serial();
  request_.reserved = 0;
  request_.id = id;
  if (&request_.args != &args) request_.args = args;
  if (config_.transport == Transport::udp) return call_udp(tries > 0 ? tries : config_.udp_retries, timeout_ns);
  encode(request_, out_);
  for (std::size_t sent = 0; sent < out_.size();) {
    const ssize_t n = ::send(fd_, out_.data() + sent, out_.size() - sent, MSG_NOSIGNAL);
    if (n < 0 && (errno == EAGAIN || errno == EINTR)) {
      pollfd p{fd_, POLLOUT, 0};
      poll(&p, 1, 1);
      continue;
    }
    if (n <= 0) {
      error_ = "sending to " + endpoint_ + " failed: " + std::strerror(errno) + " (the connection dropped)";
      return false;
    }
    sent += static_cast<std::size_t>(n);
  }
  const int64_t deadline = monotonic_ns() + timeout_ns;
  for (;;) {
    std::string why;
    const StreamDecoder::Status st = stream_.next(reply_, why);
    if (st == StreamDecoder::Status::malformed) {
      error_ = "malformed reply from " + endpoint_ + ": " + why;
      return false;
    }
    if (st == StreamDecoder::Status::packet) {
      if (reply_.serial != request_.serial) {
        error_ = "reply with serial " + std::to_string(reply_.serial) + " to the request of serial " +
                 std::to_string(request_.serial) + " (the link is out of step)";
        return false;
      }
      if (reply_.id == kExecuting) continue;  // the final reply follows
      return accept_reply();
    }
    const int64_t left = deadline - monotonic_ns();
    if (left <= 0) {
      char buf[64];
      std::snprintf(buf, sizeof buf, "%.1f ms", double(timeout_ns) * 1e-6);
      error_ = "no reply from " + endpoint_ + " within " + buf;
      return false;
    }
    pollfd p{fd_, POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::max<int64_t>(1, (left + 999999) / 1000000)));
    if (ready <= 0) continue;
    uint8_t buffer[4096];
    const ssize_t n = ::recv(fd_, buffer, sizeof buffer, 0);
    if (n == 0) {
      error_ = "the controller at " + endpoint_ + " closed the connection";
      return false;
    }
    if (n < 0) {
      if (errno == EAGAIN || errno == EINTR) continue;
      error_ = "receiving from " + endpoint_ + " failed: " + std::strerror(errno) + " (the connection dropped)";
      return false;
    }
    stream_.feed(buffer, static_cast<std::size_t>(n));
  }
}

bool Arm::call_udp(int tries, int64_t timeout_ns) {
  refused_ = false;
  const uint16_t first = request_.serial;
  const int64_t per_try = timeout_ns / tries;
  for (int attempt = 0; attempt < tries; ++attempt) {
    if (attempt > 0) {
      request_.serial = next_serial();
      request_.reserved = first;  // a retry names the first try (bCAPConnectionUDP.cs)
    }
    encode(request_, out_);
    if (::send(fd_, out_.data(), out_.size(), MSG_NOSIGNAL) != static_cast<ssize_t>(out_.size())) {
      refused_ = errno == ECONNREFUSED;
      error_ = "sending to " + endpoint_ + " failed: " + std::strerror(errno);
      return false;
    }
    const int64_t deadline = monotonic_ns() + per_try;
    for (;;) {
      const int64_t left = deadline - monotonic_ns();
      if (left <= 0) break;
      pollfd p{fd_, POLLIN, 0};
      if (poll(&p, 1, static_cast<int>(std::max<int64_t>(1, (left + 999999) / 1000000))) <= 0) continue;
      uint8_t datagram[65536];
      const ssize_t n = ::recv(fd_, datagram, sizeof datagram, 0);
      if (n < 0) {
        if (errno == EAGAIN || errno == EINTR) continue;
        refused_ = errno == ECONNREFUSED;
        error_ = "receiving from " + endpoint_ + " failed: " + std::strerror(errno) +
                 (refused_ ? " (nothing listens on that UDP port)" : "");
        return false;
      }
      std::string why;
      if (!decode(datagram, static_cast<std::size_t>(n), reply_, why)) {
        error_ = "malformed reply from " + endpoint_ + ": " + why;
        return false;
      }
      if (reply_.serial != request_.serial) continue;  // a late reply to an earlier try
      if (reply_.id == kExecuting) continue;           // the final reply follows
      return accept_reply();
    }
  }
  char buf[96];
  std::snprintf(buf, sizeof buf, "%.1f ms (%d %s)", double(timeout_ns) * 1e-6, tries, tries == 1 ? "try" : "tries");
  error_ = "no reply from " + endpoint_ + " within " + buf;
  return false;
}

bool Arm::call_or_throw(int32_t id, const std::vector<Variant>& args, const std::string& step) {
  if (!call(id, args, static_cast<int64_t>(config_.setup_timeout * 1e9)))
    throw std::runtime_error("bcap: " + step + ": " + error_);
  return true;
}

bool Arm::execute(const std::string& command, const Variant& parameter, int64_t timeout_ns) {
  return call(kRobotExecute, {Variant::ui4(robot_), Variant::bstr(command), parameter}, timeout_ns);
}

std::vector<double> Arm::read_variable(const std::string& name) {
  call_or_throw(kRobotGetVariable, {Variant::ui4(robot_), Variant::bstr(name), Variant::bstr("")},
                "Robot_GetVariable(" + name + ")");
  if (reply_.args.empty() || !reply_.args[0].is_integer())
    throw std::runtime_error("bcap: Robot_GetVariable(" + name + ")'s reply carries no handle");
  const uint32_t handle = static_cast<uint32_t>(reply_.args[0].integer);
  const bool ok = call(kVariableGetValue, {Variant::ui4(handle)}, static_cast<int64_t>(config_.setup_timeout * 1e9));
  std::vector<double> values;
  std::string why = error_;
  if (ok && !reply_.args.empty()) {
    values = reply_.args[0].reals;
    if (reply_.args[0].vt == kVtR8 || reply_.args[0].vt == kVtR4) values = {reply_.args[0].real};
    if (values.empty()) why = "its value is " + reply_.args[0].type_name() + ", not numbers";
  }
  call(kVariableRelease, {Variant::ui4(handle)}, static_cast<int64_t>(config_.setup_timeout * 1e9));
  if (!ok || values.empty()) throw std::runtime_error("bcap: reading the robot variable " + name + ": " + why);
  return values;
}

// The configured arm must be the controller's: the same link lengths, and the cell's joint
// range inside the controller's soft limits (a cell that would command beyond them would
// have its set-points refused mid-task).
void Arm::check_kinematics() {
  const ScaraGeometry& g = config_.robot_geometry;
  const std::vector<double> lengths = read_variable(config_.arm_length_variable);
  const std::vector<double> low = read_variable(config_.lower_limit_variable);
  const std::vector<double> high = read_variable(config_.upper_limit_variable);
  std::string mismatch;
  if (lengths.size() < 2) {
    mismatch = config_.arm_length_variable + " holds " + std::to_string(lengths.size()) + " values, not (l1, l2)";
  } else {
    const double configured[2] = {g.l1, g.l2};
    for (int i = 0; i < 2; ++i)
      if (std::abs(lengths[i] * 1e-3 - configured[i]) > 0.0005)
        mismatch += " robot.l" + std::to_string(i + 1) + " is " +
                    fmt("%.1f mm, the controller's %.1f mm;", configured[i] * 1e3, lengths[i]);
  }
  if (low.size() < 4 || high.size() < 4) {
    mismatch += " the controller's soft limits have fewer than 4 joints;";
  } else {
    const Joints lo = from_wire(low, config_), hi = from_wire(high, config_);
    const Joints ctl_min = lo.cwiseMin(hi), ctl_max = lo.cwiseMax(hi);  // j3_sign -1 swaps them
    const double tol[4] = {1e-4, 1e-4, 1e-5, 1e-4};
    for (int i = 0; i < 4; ++i) {
      const bool linear = i == 2;
      const double unit = linear ? 1e3 : kDeg;
      const char* range = linear ? "[%.1f, %.1f] mm" : "[%.2f, %.2f] deg";
      if (g.q_min(i) < ctl_min(i) - tol[i] || g.q_max(i) > ctl_max(i) + tol[i])
        mismatch += " robot.q_min/q_max of joint " + std::to_string(i + 1) + " " +
                    fmt(range, g.q_min(i) * unit, g.q_max(i) * unit) + " exceed the controller's soft limits " +
                    fmt(range, ctl_min(i) * unit, ctl_max(i) * unit) + ";";
    }
  }
  if (!mismatch.empty())
    throw std::runtime_error("bcap: the controller at " + endpoint_ + " is not the configured arm:" + mismatch +
                             " fix the robot section (or point motion.bcap at the right controller)");
}

void Arm::loop() {
  pthread_setname_np(pthread_self(), "bcap-cycle");
  const int64_t timeout = static_cast<int64_t>((config_.cycle + config_.reply_margin) * 1e9);
  const int64_t min_period = static_cast<int64_t>(config_.cycle * 0.5e9);
  Joints sent = setpoint_, q_prev = state_.q;
  int64_t t_prev = 0, last_send = 0;
  request_.args = {Variant::ui4(robot_), Variant::bstr("slvMove"), Variant::r8_array(to_wire(sent, config_))};
  while (!stopping_) {
    // a controller that answers at once must not be flooded: at most two requests a cycle
    const int64_t wait = last_send + min_period - monotonic_ns();
    if (wait > 0) sleep_ns(wait);
    Joints target;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      target = setpoint_;
    }
    const Joints q = limit_step(target, sent, config_.robot_geometry, config_.cycle);
    if (!(q - target).isZero(1e-12)) {
      ++clamped_;
      if (clamp_log_.allow())
        log_warn("bcap: a set-point beyond the joint or speed limits for one cycle was limited (" +
                 std::to_string(clamped_.load()) + " so far)" + clamp_log_.note());
    }
    sent = q;
    std::vector<double>& wire = request_.args[2].reals;
    wire[0] = q(0) * kDeg;
    wire[1] = q(1) * kDeg;
    wire[2] = config_.j3_sign * (q(2) - config_.j3_offset) * 1e3;
    wire[3] = q(3) * kDeg;
    last_send = monotonic_ns();
    if (!call(kRobotExecute, request_.args, timeout, 1)) {  // never sent again: a late set-point is worse
      fail("bcap: slvMove: " + error_ + "; robot stopped");
      break;
    }
    const int64_t stamp = realtime_ns();
    if (reply_.args.empty() || reply_.args[0].reals.size() < 4) {
      fail("bcap: slvMove's reply is not the joints (" +
           (reply_.args.empty() ? std::string("no value") : reply_.args[0].type_name()) + "); robot stopped");
      break;
    }
    const std::vector<double>& j = reply_.args[0].reals;
    const Joints measured(j[0] / kDeg, j[1] / kDeg, config_.j3_sign * j[2] * 1e-3 + config_.j3_offset, j[3] / kDeg);
    if (!measured.allFinite()) {
      fail("bcap: slvMove's reply has joints that are not finite; robot stopped");
      break;
    }
    ++cycles_;
    std::lock_guard<std::mutex> lock(mutex_);
    state_.seq = cycles_.load();
    state_.stamp_ns = stamp;
    state_.qd = t_prev != 0 ? Joints((measured - q_prev) / (double(stamp - t_prev) * 1e-9)) : Joints::Zero();
    state_.q = measured;
    new_state_ = true;
    q_prev = measured;
    t_prev = stamp;
  }
  // the link in step after a failed HRESULT: leave slave mode and give the arm back now,
  // not when the service exits; after any other error nothing more can be trusted on it
  if (failed_ && last_hresult_ >= 0) close_socket();
  if (failed_) shut_down();
}

void Arm::shut_down() {
  const int64_t timeout = static_cast<int64_t>(config_.setup_timeout * 1e9);
  const auto step = [&](bool& flag, const char* what, auto&& request) {
    if (!flag) return;
    flag = false;
    if (fd_ >= 0 && !request()) log_warn(std::string("bcap: ") + what + " on shut-down: " + error_);
  };
  step(slave_, "slvChangeMode 0", [&] { return execute("slvChangeMode", Variant::i4(kSlaveModeOff), timeout); });
  step(motor_on_, "Motor off", [&] { return execute("Motor", Variant::i4_array({0, 0}), timeout); });
  step(arm_taken_, "GiveArm", [&] { return execute("GiveArm", Variant::empty(), timeout); });
  step(have_robot_, "Robot_Release", [&] { return call(kRobotRelease, {Variant::ui4(robot_)}, timeout); });
  step(have_controller_, "Controller_Disconnect",
       [&] { return call(kControllerDisconnect, {Variant::ui4(controller_)}, timeout); });
  close_socket();
}

void Arm::close_socket() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

}  // namespace cell::drivers::bcap
