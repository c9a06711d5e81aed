// The b-CAP arm driver against a scripted fake DENSO controller on the loopback: the set-up
// sequence (connect, robot, kinematics check, CurJnt, TakeArm, Motor, slave mode), the newest
// set-point streamed each cycle and limited to what one cycle allows, the measured joints
// delivered, the shut-down sequence; then each error the link can have (a failed HRESULT, a
// reply of another serial, a malformed reply, no reply, the connection dropped), each ending
// with the driver failed, the servo fed by it stopped in fault with FAULT_DRIVER_STALE and the
// reason, and nothing more sent to the arm.
#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "cell/core/periodic.hpp"
#include "cell/drivers/bcap.hpp"
#include "cell/motion/servo.hpp"

using namespace cell;
using namespace cell::drivers;
using namespace cell::drivers::bcap;
using namespace std::chrono_literals;

namespace {

constexpr double kDeg = 180.0 / M_PI;

/// What the fake does with the n-th slvMove (from 1). late_reply: first a reply with the
/// previous serial (a late datagram), then the right one.
enum class Fault { none, hresult, wrong_serial, malformed, silent, drop, late_reply };

/// A DENSO controller on 127.0.0.1 that answers the subset the driver uses, as scripted,
/// over TCP or UDP.
class FakeController {
 public:
  explicit FakeController(Transport transport = Transport::tcp) : udp_(transport == Transport::udp) {
    listen_fd_ = socket(AF_INET, (udp_ ? SOCK_DGRAM : SOCK_STREAM) | SOCK_CLOEXEC, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(bind(listen_fd_, reinterpret_cast<sockaddr*>(&a), sizeof a), 0);
    if (!udp_) {
      EXPECT_EQ(listen(listen_fd_, 1), 0);
    }
    socklen_t len = sizeof a;
    getsockname(listen_fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { serve(); });
  }
  ~FakeController() {
    done_ = true;
    thread_.join();
    ::close(listen_fd_);
  }
  uint16_t port() const { return port_; }

  // the script, set before the driver connects
  Fault fault = Fault::none;
  int fault_at = 5;                              ///< which slvMove gets the fault
  std::vector<double> arm_length{450.0, 350.0};  ///< [mm]
  std::vector<double> low{-132.0, -149.0, 0.0, -360.0}, high{132.0, 149.0, 420.0, 360.0};  // J-type
  std::vector<double> joints{10.0, 20.0, 100.0, 30.0};  ///< CurJnt, and the measured joints before any slvMove
  std::vector<int> lost;  ///< UDP: the requests (counted from 1, every datagram) left unanswered, as lost

  /// Every request's function id, and the command of a Robot_Execute ("64 slvMove").
  std::vector<std::string> log() {
    std::lock_guard<std::mutex> lock(mutex_);
    return log_;
  }
  std::vector<std::vector<double>> slv_moves() {
    std::lock_guard<std::mutex> lock(mutex_);
    return moves_;
  }
  bool client_closed() const { return closed_; }
  bool wait_closed(std::chrono::milliseconds timeout) const {
    const auto until = std::chrono::steady_clock::now() + timeout;
    while (!closed_ && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(5ms);
    return closed_;
  }

  /// The reserved field of every request received, in order (UDP: a retry's names the first try).
  std::vector<uint16_t> reserved() {
    std::lock_guard<std::mutex> lock(mutex_);
    return reserved_;
  }

 private:
  void serve_udp() {
    fd_ = listen_fd_;
    Packet request;
    std::string error;
    int count = 0;
    while (!done_) {
      pollfd c{fd_, POLLIN, 0};
      if (poll(&c, 1, 20) <= 0) continue;
      uint8_t datagram[65536];
      socklen_t len = sizeof peer_;
      const ssize_t n = recvfrom(fd_, datagram, sizeof datagram, 0, reinterpret_cast<sockaddr*>(&peer_), &len);
      if (n <= 0 || !decode(datagram, static_cast<std::size_t>(n), request, error)) continue;
      ++count;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        reserved_.push_back(request.reserved);
      }
      if (std::find(lost.begin(), lost.end(), count) != lost.end()) {
        std::lock_guard<std::mutex> lock(mutex_);
        log_.push_back("lost");
        continue;
      }
      answer(request);
    }
  }

  void serve() {
    if (udp_) return serve_udp();
    pollfd p{listen_fd_, POLLIN, 0};
    while (!done_ && poll(&p, 1, 20) <= 0) {
    }
    if (done_) return;
    fd_ = accept4(listen_fd_, nullptr, nullptr, SOCK_CLOEXEC);
    StreamDecoder stream;
    Packet request;
    std::string error;
    while (!done_) {
      pollfd c{fd_, POLLIN, 0};
      if (poll(&c, 1, 20) <= 0) continue;
      uint8_t buffer[4096];
      const ssize_t n = recv(fd_, buffer, sizeof buffer, 0);
      if (n <= 0) break;
      stream.feed(buffer, static_cast<std::size_t>(n));
      while (stream.next(request, error) == StreamDecoder::Status::packet)
        if (!answer(request)) {
          ::close(fd_);
          closed_ = true;
          return;
        }
    }
    closed_ = true;
    ::close(fd_);
  }

  void send_bytes(const uint8_t* data, std::size_t size) {
    if (udp_)
      sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&peer_), sizeof peer_);
    else
      send(fd_, data, size, MSG_NOSIGNAL);
  }
  void reply(uint16_t serial, int32_t hr, std::vector<Variant> args) {
    Packet p;
    p.serial = serial;
    p.id = hr;
    p.args = std::move(args);
    std::vector<uint8_t> out;
    encode(p, out);
    send_bytes(out.data(), out.size());
  }

  // false: the connection is to be dropped
  bool answer(const Packet& r) {
    std::string entry = std::to_string(r.id);
    if (r.id == kRobotExecute && r.args.size() >= 2) entry += " " + r.args[1].text;
    if (r.id == kRobotExecute && r.args.size() >= 3 && r.args[1].text == "slvChangeMode")
      entry += " " + std::to_string(r.args[2].integer);
    if (r.id == kRobotExecute && r.args.size() >= 3 && r.args[1].text == "Motor" && !r.args[2].integers.empty())
      entry += " " + std::to_string(r.args[2].integers[0]);
    {
      std::lock_guard<std::mutex> lock(mutex_);
      log_.push_back(entry);
    }
    switch (r.id) {
      case kControllerConnect:
        reply(r.serial, kOk, {Variant::ui4(11)});
        return true;
      case kControllerGetRobot:
        reply(r.serial, kOk, {Variant::ui4(22)});
        return true;
      case kRobotGetVariable:
        variable_ = r.args.size() > 1 ? r.args[1].text : "";
        reply(r.serial, kOk, {Variant::ui4(33)});
        return true;
      case kVariableGetValue:
        if (variable_ == "@ARM_LENGTH")
          reply(r.serial, kOk, {Variant::r8_array(arm_length)});
        else if (variable_ == "@SOFT_LIMIT_LOW")
          reply(r.serial, kOk, {Variant::r8_array(low)});
        else if (variable_ == "@SOFT_LIMIT_HIGH")
          reply(r.serial, kOk, {Variant::r8_array(high)});
        else
          reply(r.serial, static_cast<int32_t>(0x80000204u), {});
        return true;
      case kRobotExecute:
        break;
      default:
        reply(r.serial, kOk, {});
        return true;
    }
    const std::string command = r.args.size() > 1 ? r.args[1].text : "";
    if (command == "CurJnt") {
      reply(r.serial, kOk, {Variant::r8_array(joints)});
      return true;
    }
    if (command != "slvMove") {
      reply(r.serial, kOk, {});
      return true;
    }
    int k;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      moves_.push_back(r.args[2].reals);
      k = static_cast<int>(moves_.size());
    }
    if (k == fault_at && fault != Fault::none) {
      switch (fault) {
        case Fault::hresult:
          reply(r.serial, static_cast<int32_t>(kESpeedLimitOver), {Variant::bstr("J2 command speed limit over")});
          return true;
        case Fault::wrong_serial:
          reply(static_cast<uint16_t>(r.serial + 7), kOk, {Variant::r8_array(joints)});
          return true;
        case Fault::malformed: {
          const uint8_t junk[] = {0x01, 0x10, 0x00, 0x00, 0x00, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0x07};
          send_bytes(junk, sizeof junk);
          return true;
        }
        case Fault::late_reply:
          reply(static_cast<uint16_t>(r.serial - 1), kOk, {Variant::r8_array({0.0, 0.0, 0.0, 0.0})});
          break;
        case Fault::silent:
          return true;
        case Fault::drop:
          return false;
        case Fault::none:
          break;
      }
    }
    joints = r.args[2].reals;  // the arm follows its set-point exactly
    reply(r.serial, kOk, {Variant::r8_array(joints)});
    return true;
  }

  const bool udp_;
  int listen_fd_ = -1, fd_ = -1;
  sockaddr_in peer_{};
  std::vector<uint16_t> reserved_;
  uint16_t port_ = 0;
  std::thread thread_;
  std::atomic<bool> done_{false}, closed_{false};
  std::mutex mutex_;
  std::vector<std::string> log_;
  std::vector<std::vector<double>> moves_;
  std::string variable_;
};

ScaraGeometry geometry() {
  ScaraGeometry g;  // the defaults: 450 + 350 mm, joint limits inside the fake's
  g.q_min = Joints(-2.30, -2.60, 0.0, -6.28);
  g.q_max = Joints(2.30, 2.60, 0.42, 6.28);
  return g;
}

Config config_for(const FakeController& fake, Transport transport = Transport::tcp) {
  Config c;
  c.address = "127.0.0.1";
  c.port = fake.port();
  c.transport = transport;
  c.cycle = 0.008;
  c.reply_margin = 0.05;  // loose: a loaded test machine must not make a timeout of a late reply
  c.setup_timeout = 2.0;
  c.robot_geometry = geometry();
  return c;
}

template <class P>
bool wait_until(P&& pred, std::chrono::milliseconds timeout) {
  const auto until = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < until) {
    if (pred()) return true;
    std::this_thread::sleep_for(2ms);
  }
  return pred();
}

}  // namespace

TEST(BcapDriver, SetsUpSlaveModeStreamsTheNewestSetPointAndGivesTheArmBack) {
  FakeController fake;
  {
    Arm arm(config_for(fake));
    // the first state: the joints CurJnt gave, held
    ArmState s;
    ASSERT_TRUE(wait_until([&] { return arm.read_state(s); }, 2000ms));
    EXPECT_NEAR(s.q(0), 10.0 / kDeg, 1e-12);
    EXPECT_NEAR(s.q(2), 0.100, 1e-12) << "J3 in mm";
    const Joints target(10.5 / kDeg, 20.0 / kDeg, 0.1005, 30.0 / kDeg);  // within one cycle's reach
    EXPECT_TRUE(arm.write_setpoint(target, Joints::Zero()));
    ASSERT_TRUE(wait_until([&] { return arm.read_state(s) && std::abs(s.q(0) - target(0)) < 1e-12; }, 2000ms))
        << "the measured joints of the reply are the arm's state";
    EXPECT_NEAR(s.q(2), 0.1005, 1e-12);
    EXPECT_GT(s.stamp_ns, realtime_ns() - 1000000000LL);
    std::string reason;
    EXPECT_FALSE(arm.failed(reason));
    EXPECT_EQ(arm.clamped(), 0u);
  }
  const std::vector<std::string> log = fake.log();
  const std::vector<std::string> setup(log.begin(), log.begin() + std::min<std::size_t>(log.size(), 16));
  const std::vector<std::string> expected_setup = {
      "3",         "7",         "62",         "101",        "111",
      "62",        "101",       "111",        "62",         "101",
      "111",       "64 CurJnt", "64 TakeArm", "64 Motor 1", "64 slvChangeMode 2",
      "64 slvMove"};
  EXPECT_EQ(setup, expected_setup);
  ASSERT_GE(log.size(), 5u);
  const std::vector<std::string> teardown(log.end() - 5, log.end());
  const std::vector<std::string> expected_teardown = {"64 slvChangeMode 0", "64 Motor 0", "64 GiveArm", "84", "4"};
  EXPECT_EQ(teardown, expected_teardown);
  // every slvMove: 4 J-type values
  for (const auto& m : fake.slv_moves()) ASSERT_EQ(m.size(), 4u);
  EXPECT_TRUE(fake.wait_closed(1000ms));
}

TEST(BcapDriver, ASetPointJumpIsLimitedToWhatTheJointSpeedAllowsInOneCycle) {
  FakeController fake;
  const Config c = config_for(fake);
  Arm arm(c);
  ArmState s;
  ASSERT_TRUE(wait_until([&] { return arm.read_state(s); }, 2000ms));
  const Joints start = s.q;
  Joints target = start;
  target(0) += 0.5;  // rad: 0.5 / (7.3 rad/s * 8 ms) = 8.6 cycles at the speed limit
  target(2) = 5.0;   // beyond q_max (0.42 m)
  ASSERT_TRUE(arm.write_setpoint(target, Joints::Zero()));
  // J3 at 1.1 m/s: 8.8 mm a cycle, from 100 to 420 mm in 37 cycles
  ASSERT_TRUE(wait_until(
      [&] { return arm.read_state(s) && std::abs(s.q(0) - target(0)) < 1e-9 && std::abs(s.q(2) - 0.42) < 1e-9; },
      5000ms));
  EXPECT_GT(arm.clamped(), 30u);
  const auto moves = fake.slv_moves();
  double previous = start(0) * kDeg;
  for (const auto& m : moves) {
    EXPECT_LE(std::abs(m[0] - previous), 7.3 * 0.008 * kDeg + 1e-9) << "J1 jumped more than one cycle allows";
    EXPECT_LE(m[2], 420.0 + 1e-9) << "J3 beyond q_max";
    previous = m[0];
  }
  EXPECT_NEAR(moves.back()[2], 420.0, 1e-9) << "J3 held at its limit, not beyond";
}

TEST(BcapDriver, AControllerThatIsNotTheConfiguredArmIsRefusedNamingBothValues) {
  FakeController fake;
  fake.arm_length = {400.0, 350.0};
  fake.high[2] = 300.0;  // a shorter Z stroke than the configured 420 mm
  try {
    Arm arm(config_for(fake));
    FAIL() << "connected to a controller with other kinematics";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("robot.l1 is 450.0 mm, the controller's 400.0 mm"), std::string::npos) << what;
    EXPECT_NE(what.find("joint 3 [0.0, 420.0] mm exceed the controller's soft limits [0.0, 300.0] mm"),
              std::string::npos)
        << what;
    EXPECT_EQ(what.find("robot.l2"), std::string::npos) << "l2 matches: " << what;
  }
  const auto log = fake.log();
  for (const auto& entry : log) EXPECT_EQ(entry.find("TakeArm"), std::string::npos) << "the arm was taken";
  ASSERT_GE(log.size(), 2u);
  EXPECT_EQ(log[log.size() - 2], "84") << "the robot handle released";
  EXPECT_EQ(log.back(), "4") << "disconnected";
}

TEST(BcapDriver, NoControllerAtTheAddressIsAnErrorNamingIt) {
  uint16_t port = 0;
  {
    FakeController gone;
    port = gone.port();
  }
  Config c;
  c.address = "127.0.0.1";
  c.port = port;
  c.setup_timeout = 0.5;
  c.robot_geometry = geometry();
  try {
    Arm arm(c);
    FAIL() << "connected to nothing";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("127.0.0.1:" + std::to_string(port)), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("refused"), std::string::npos) << e.what();
  }
}

struct ErrorCase {
  Fault fault;
  const char* reason;  ///< in the driver's reason and the servo's
  bool orderly;        ///< slave mode left and the arm given back over the link (else: closed)
};

void PrintTo(const ErrorCase& e, std::ostream* os) { *os << e.reason; }

class BcapDriverError : public ::testing::TestWithParam<ErrorCase> {};

std::string error_case_name(const ::testing::TestParamInfo<ErrorCase>& p) {
  static const char* const kNames[] = {"None",    "FailedHresult",     "WrongSerial", "MalformedReply",
                                       "NoReply", "DroppedConnection", "LateReply"};
  return kNames[static_cast<int>(p.param.fault)];
}

TEST_P(BcapDriverError, StopsTheRobotAndReportsTheReason) {
  const ErrorCase e = GetParam();
  FakeController fake;
  fake.fault = e.fault;
  fake.fault_at = 6;
  Config c = config_for(fake);
  c.reply_margin = 0.1;  // the silent controller: a timeout after 108 ms
  ScaraKinematics kinematics(c.robot_geometry);
  motion::ServoConfig sc;
  sc.state_timeout = 1.0;  // longer than the test: the fault must come from the driver's report
  motion::Servo servo(kinematics, sc);
  Arm arm(c);
  // cell-motion's cycle, as its MotionCycle runs it
  std::string reason;
  bool failed = false;
  ArmState s;
  motion::SetPoint sp;
  const auto until = std::chrono::steady_clock::now() + 3s;
  while (std::chrono::steady_clock::now() < until && !failed) {
    const int64_t now = monotonic_ns();
    failed = arm.failed(reason);
    if (failed) servo.on_driver_failed(reason);
    if (arm.read_state(s)) servo.on_joint_state(s.q, s.qd, now);
    sp = servo.cycle(now);
    if (sp.valid) arm.write_setpoint(sp.q, sp.qd);
    std::this_thread::sleep_for(1ms);
  }
  ASSERT_TRUE(failed) << "the driver did not report the error";
  EXPECT_NE(reason.find(e.reason), std::string::npos) << reason;
  EXPECT_NE(reason.find("robot stopped"), std::string::npos) << reason;
  // the robot stopped: the servo in fault with the driver's reason, sending nothing
  sp = servo.cycle(monotonic_ns());
  EXPECT_FALSE(sp.valid);
  EXPECT_EQ(servo.mode(), motion::Mode::fault);
  EXPECT_TRUE(servo.faults() & motion::kFaultDriverStale);
  EXPECT_EQ(servo.reason(), reason);
  EXPECT_FALSE(arm.write_setpoint(Joints::Zero(), Joints::Zero())) << "a failed driver takes no set-point";
  EXPECT_FALSE(arm.read_state(s)) << "a failed driver delivers no state";
  const std::size_t moves = fake.slv_moves().size();
  EXPECT_EQ(moves, 6u) << "slvMove sent after the error";
  if (e.orderly) {
    ASSERT_TRUE(wait_until([&] { return fake.log().size() >= 5 && fake.log().back() == "4"; }, 2000ms));
    const auto log = fake.log();
    const std::vector<std::string> teardown(log.end() - 5, log.end());
    const std::vector<std::string> expected = {"64 slvChangeMode 0", "64 Motor 0", "64 GiveArm", "84", "4"};
    EXPECT_EQ(teardown, expected);
  } else {
    EXPECT_TRUE(fake.wait_closed(2000ms)) << "the connection was not closed";
  }
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(fake.slv_moves().size(), moves) << "nothing more sent";
}

INSTANTIATE_TEST_SUITE_P(
    EachLinkError, BcapDriverError,
    ::testing::Values(ErrorCase{Fault::hresult,
                                "HRESULT 0x84201482 (command speed limit over): J2 command speed limit over", true},
                      ErrorCase{Fault::wrong_serial, "reply with serial", false},
                      ErrorCase{Fault::malformed, "malformed reply", false},
                      ErrorCase{Fault::silent, "no reply from 127.0.0.1", false},
                      ErrorCase{Fault::drop, "closed the connection", false}),
    error_case_name);

// Over UDP (motion.bcap.transport: udp): a lost datagram of the set-up is sent again with
// the first try's serial in the reserved field, a late reply of an earlier serial is dropped,
// the arm streams and is given back as over TCP.
TEST(BcapDriverUdp, SetsUpThroughLostDatagramsIgnoresALateReplyAndGivesTheArmBack) {
  FakeController fake(Transport::udp);
  fake.lost = {1, 13};  // the first Controller_Connect and the first CurJnt
  fake.fault = Fault::late_reply;
  fake.fault_at = 5;
  {
    Arm arm(config_for(fake, Transport::udp));
    EXPECT_NE(arm.description().find("over UDP"), std::string::npos) << arm.description();
    ArmState s;
    ASSERT_TRUE(wait_until([&] { return arm.read_state(s); }, 2000ms));
    const Joints target(10.5 / kDeg, 20.0 / kDeg, 0.1005, 30.0 / kDeg);
    EXPECT_TRUE(arm.write_setpoint(target, Joints::Zero()));
    ASSERT_TRUE(wait_until([&] { return arm.read_state(s) && std::abs(s.q(0) - target(0)) < 1e-12; }, 2000ms));
    ASSERT_TRUE(wait_until([&] { return fake.slv_moves().size() >= 8; }, 2000ms));
    std::string reason;
    EXPECT_FALSE(arm.failed(reason)) << "a late reply of an earlier serial failed the driver: " << reason;
    for (int i = 0; i < 20; ++i) {
      if (arm.read_state(s)) {
        EXPECT_GT(s.q(2), 0.05) << "the late reply's zeros were taken as the arm's joints";
      }
      std::this_thread::sleep_for(2ms);
    }
  }
  const std::vector<std::string> log = fake.log();
  const std::vector<std::string> setup(log.begin(), log.begin() + std::min<std::size_t>(log.size(), 18));
  const std::vector<std::string> expected_setup = {"lost",
                                                   "3",
                                                   "7",
                                                   "62",
                                                   "101",
                                                   "111",
                                                   "62",
                                                   "101",
                                                   "111",
                                                   "62",
                                                   "101",
                                                   "111",
                                                   "lost",
                                                   "64 CurJnt",
                                                   "64 TakeArm",
                                                   "64 Motor 1",
                                                   "64 slvChangeMode 2",
                                                   "64 slvMove"};
  EXPECT_EQ(setup, expected_setup);
  const std::vector<uint16_t> reserved = fake.reserved();
  ASSERT_GE(reserved.size(), 14u);
  EXPECT_EQ(reserved[0], 0u);
  EXPECT_EQ(reserved[1], 1u) << "the retry of Controller_Connect names the first try's serial";
  EXPECT_EQ(reserved[13], 13u) << "the retry of CurJnt names its first try's serial";
  ASSERT_GE(log.size(), 5u);
  const std::vector<std::string> teardown(log.end() - 5, log.end());
  const std::vector<std::string> expected_teardown = {"64 slvChangeMode 0", "64 Motor 0", "64 GiveArm", "84", "4"};
  EXPECT_EQ(teardown, expected_teardown);
}

// A cyclic slvMove is never sent again: its reply lost is the driver failed, the robot stopped.
TEST(BcapDriverUdp, ALostSlvMoveReplyFailsTheDriverWithoutASecondTry) {
  FakeController fake(Transport::udp);
  fake.fault = Fault::silent;
  fake.fault_at = 6;
  Config c = config_for(fake, Transport::udp);
  c.reply_margin = 0.1;
  Arm arm(c);
  std::string reason;
  ASSERT_TRUE(wait_until([&] { return arm.failed(reason); }, 3000ms)) << "the driver did not report the lost reply";
  EXPECT_NE(reason.find("no reply from 127.0.0.1:" + std::to_string(fake.port()) + " within 108.0 ms (1 try)"),
            std::string::npos)
      << reason;
  EXPECT_NE(reason.find("robot stopped"), std::string::npos) << reason;
  std::this_thread::sleep_for(50ms);
  EXPECT_EQ(fake.slv_moves().size(), 6u) << "the slvMove was sent again, or another after the error";
}

TEST(BcapDriverUdp, AMalformedDatagramFailsTheDriver) {
  FakeController fake(Transport::udp);
  fake.fault = Fault::malformed;
  fake.fault_at = 6;
  Arm arm(config_for(fake, Transport::udp));
  std::string reason;
  ASSERT_TRUE(wait_until([&] { return arm.failed(reason); }, 3000ms));
  EXPECT_NE(reason.find("malformed reply from 127.0.0.1"), std::string::npos) << reason;
}

TEST(BcapDriverUdp, NothingListeningOnThePortIsAnErrorNamingItAfterTheSetUpTimeout) {
  uint16_t port = 0;
  {
    FakeController gone(Transport::udp);
    port = gone.port();
  }
  Config c;
  c.address = "127.0.0.1";
  c.port = port;
  c.transport = Transport::udp;
  c.setup_timeout = 0.5;
  c.robot_geometry = geometry();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    Arm arm(c);
    FAIL() << "connected to nothing";
  } catch (const std::runtime_error& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("Controller_Connect"), std::string::npos) << what;
    EXPECT_NE(what.find("127.0.0.1:" + std::to_string(port)), std::string::npos) << what;
    EXPECT_NE(what.find("nothing listens on that UDP port"), std::string::npos) << what;
  }
  EXPECT_GE(std::chrono::steady_clock::now() - t0, 350ms) << "a controller still starting was not waited for";
}

TEST(BcapDriverConfig, NamesTheFileTheFieldAndWhatIsAllowed) {
  const auto error_of = [](const std::string& bcap) {
    try {
      const ConfigNode root = ConfigNode::parse("motion:\n  bcap:\n" + bcap, "cell.yaml");
      config_from_config(root.section("motion"), ScaraGeometry{});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(
      error_of("    address: denso.local\n").find("cell.yaml: motion.bcap.address: expected the controller's IPv4"),
      std::string::npos)
      << error_of("    address: denso.local\n");
  const std::string cycle = error_of("    address: 192.168.0.1\n    cycle: 0.5\n");
  EXPECT_NE(cycle.find("motion.bcap.cycle"), std::string::npos) << cycle;
  EXPECT_NE(cycle.find("0.1"), std::string::npos) << cycle;
  const std::string sign = error_of("    address: 192.168.0.1\n    j3_sign: 0\n");
  EXPECT_NE(sign.find("motion.bcap.j3_sign"), std::string::npos) << sign;
  const std::string typo = error_of("    address: 192.168.0.1\n    cylce: 0.008\n");
  EXPECT_NE(typo.find("cylce"), std::string::npos) << typo;
  EXPECT_EQ(error_of("    address: 192.168.0.1\n    port: 5007\n    cycle: 0.008\n"), "no error");
  const std::string transport = error_of("    address: 192.168.0.1\n    transport: tcp6\n");
  EXPECT_NE(transport.find("motion.bcap.transport"), std::string::npos) << transport;
  EXPECT_NE(transport.find("udp"), std::string::npos) << "the allowed values listed: " << transport;
  EXPECT_NE(error_of("    address: 192.168.0.1\n    transport: udp\n    udp_retries: 9\n").find("udp_retries"),
            std::string::npos);
  EXPECT_EQ(error_of("    address: 192.168.0.1\n    transport: udp\n    udp_retries: 7\n"), "no error");
}
