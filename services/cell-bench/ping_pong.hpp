#pragma once
// The latency floor: a bare Fast DDS ping-pong between cell-bench and a copy of it
// (--pingpong-peer), with the cell's own sample types and QoS profiles.

#include <cstdint>
#include <string>
#include <vector>

#include "cell/dds/participant.hpp"

namespace cell::bench {

/// --pingpong-peer: answers every ping at once with a pong carrying the ping's seq, the
/// moment it took it (header.stamp_ns) and how long it took to answer (pose[0], ns).
int run_peer(int domain, const std::string& profiles);

struct PingPong {
  std::vector<double> one_hop, back_hop, two_hop;  // [us]
  uint64_t lost = 0;
  std::string error;
};

/// `count` round trips at 1 kHz through `p` with a peer started from `exe` (its output in
/// `log`), after a warm-up.
PingPong ping_pong(cell::dds::Participant& p, const std::string& exe, const std::string& profiles, int count,
                   const std::string& log);

}  // namespace cell::bench
