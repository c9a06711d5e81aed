#include "ping_pong.hpp"

#include <unistd.h>

#include <chrono>
#include <thread>

#include "cell/core/child_process.hpp"
#include "cell/core/periodic.hpp"
#include "cell/core/process.hpp"
#include "cell/dds/topics.hpp"
#include "cellPubSubTypes.h"
#include "period.hpp"

namespace cell::bench {

namespace {

constexpr const char* kPingTopic = "bench/ping";  // Wrench, stream profiles
constexpr const char* kPongTopic = "bench/pong";  // MotionCommand, command profiles

}  // namespace

int run_peer(int domain, const std::string& profiles) {
  cell::dds::Participant p(domain, "cell-bench-peer", profiles);
  cell::dds::Reader<msg::WrenchPubSubType> pings(p, kPingTopic, qos::kStreamReader);
  cell::dds::Writer<msg::MotionCommandPubSubType> pongs(p, kPongTopic, qos::kCommandWriter);
  msg::Wrench ping;
  msg::MotionCommand pong;
  uint64_t seq = 0;
  while (!stop_requested() && getppid() != 1) {
    if (!pings.wait(std::chrono::milliseconds(100))) continue;
    while (pings.take(ping)) {
      const int64_t rx = realtime_ns();
      pong.header().seq(++seq);
      pong.answers_wrench_seq(ping.header().seq());
      pong.header().stamp_ns(rx);
      pong.kind(msg::COMMAND_TWIST);
      pong.pose()[0] = double(realtime_ns() - rx);
      pongs.write(pong);
    }
  }
  return 0;
}

PingPong ping_pong(cell::dds::Participant& p, const std::string& exe, const std::string& profiles, int count,
                   const std::string& log) {
  PingPong r;
  cell::dds::Writer<msg::WrenchPubSubType> pings(p, kPingTopic, qos::kStreamWriter);
  cell::dds::Reader<msg::MotionCommandPubSubType> pongs(p, kPongTopic, qos::kCommandReader);
  cell::ChildProcess peer("pingpong-peer",
                          {exe, "--pingpong-peer", "--domain", std::to_string(p.domain()), "--profiles", profiles}, {},
                          log);
  msg::Wrench ping;
  msg::MotionCommand pong;
  uint64_t seq = 0;
  PeriodicTimer timer(kPeriodNs);
  // one exchange: true if its pong came back within 20 ms
  auto exchange = [&](bool record) {
    ping.header().seq(++seq);
    const int64_t sent = realtime_ns();
    ping.header().stamp_ns(sent);
    pings.write(ping);
    const int64_t until = monotonic_ns() + 20 * kPeriodNs;
    while (monotonic_ns() < until) {
      if (!pongs.wait(std::chrono::milliseconds(20))) continue;
      while (pongs.take(pong)) {
        if (pong.answers_wrench_seq() != seq) continue;
        const int64_t back = realtime_ns();
        if (record) {
          r.one_hop.push_back(double(pong.header().stamp_ns() - sent) * 1e-3);
          r.back_hop.push_back(double(back - pong.header().stamp_ns() - int64_t(pong.pose()[0])) * 1e-3);
          r.two_hop.push_back(double(back - sent) * 1e-3);
        }
        return true;
      }
    }
    return false;
  };
  // warm up: until 200 exchanges in a row came back (discovery done both ways)
  int in_a_row = 0;
  const int64_t give_up = monotonic_ns() + 20000 * kPeriodNs;
  while (in_a_row < 200 && !stop_requested()) {
    if (monotonic_ns() > give_up || !peer.running()) {
      r.error = "ping-pong peer not answering (see " + log + ")";
      return r;
    }
    if (pings.matched() == 0 || pongs.matched() == 0) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
      continue;
    }
    timer.wait();
    in_a_row = exchange(false) ? in_a_row + 1 : 0;
  }
  r.one_hop.reserve(size_t(count));
  r.back_hop.reserve(size_t(count));
  r.two_hop.reserve(size_t(count));
  for (int i = 0; i < count && !stop_requested(); ++i) {
    timer.wait();
    if (!exchange(true)) ++r.lost;
  }
  peer.stop();
  return r;
}

}  // namespace cell::bench
