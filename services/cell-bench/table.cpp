#include "table.hpp"

#include <cmath>
#include <cstdio>
#include <utility>

namespace cell::bench {

std::string fmt(double v, int prec) {
  if (std::isnan(v)) return "-";
  char b[64];
  std::snprintf(b, sizeof b, "%.*f", prec, v);
  return b;
}

void print_table(std::ostream& out, const std::map<std::string, Figures>& runs, const std::vector<std::string>& order,
                 const Cyclictest& idle, const std::string& machine) {
  out << "\ncell-bench on " << machine << "\n";
  out << "cyclictest (1 kHz, SCHED_OTHER, idle): p50 " << fmt(idle.lateness.p50, 0) << " us, p99 "
      << fmt(idle.lateness.p99, 0) << " us, max " << fmt(idle.lateness.max, 0) << " us, " << idle.late_1ms << " of "
      << idle.lateness.n << " wake-ups > 1 ms late\n\n";
  char line[512];
  std::snprintf(line, sizeof line, "%-50s", "figure [us]");
  out << line;
  for (const auto& t : order) {
    std::snprintf(line, sizeof line, " | %10s %7s", t.c_str(), "x floor");
    out << line;
  }
  out << "\n" << std::string(50 + order.size() * 21, '-') << "\n";
  struct Row {
    std::string label, key, ratio_key;
    int prec;
  };
  const std::vector<Row> rows = {
      {"floor one hop (Wrench) p50", "floor.one_hop.p50_us", "", 1},
      {"floor one hop (Wrench) p99", "floor.one_hop.p99_us", "", 1},
      {"floor two hops (round trip) p50", "floor.two_hop.p50_us", "", 1},
      {"floor two hops (round trip) p99", "floor.two_hop.p99_us", "", 1},
      {"end to end p50", "end_to_end.p50_us", "end_to_end.ratio_p50", 1},
      {"end to end p90", "end_to_end.p90_us", "end_to_end.ratio_p90", 1},
      {"end to end p99", "end_to_end.p99_us", "end_to_end.ratio_p99", 1},
      {"end to end p99.9", "end_to_end.p99.9_us", "end_to_end.ratio_p99.9", 1},
      {"end to end max", "end_to_end.max_us", "end_to_end.ratio_max", 0},
      {"end to end samples", "end_to_end.n", "", 0},
      {"sensor->controller p50 (sim->sensor->force)", "hop.sensor_to_controller.p50_us",
       "hop.sensor_to_controller.ratio_p50", 1},
      {"sensor->controller p99", "hop.sensor_to_controller.p99_us", "hop.sensor_to_controller.ratio_p99", 1},
      {"controller compute p50", "hop.controller_compute.p50_us", "", 1},
      {"controller compute p99", "hop.controller_compute.p99_us", "", 1},
      {"controller->motion p50 (vs one hop)", "hop.controller_to_motion.p50_us", "hop.controller_to_motion.ratio_p50",
       1},
      {"controller->motion p99", "hop.controller_to_motion.p99_us", "hop.controller_to_motion.ratio_p99", 1},
      {"commands superseded/missed (count)", "commands.superseded_or_missed", "", 0},
  };
  auto print_row = [&](const std::string& label, const std::string& key, const std::string& ratio_key, int prec) {
    std::snprintf(line, sizeof line, "%-50s", label.c_str());
    out << line;
    for (const auto& t : order) {
      const Figures& f = runs.at(t);
      std::snprintf(line, sizeof line, " | %10s %7s", fmt(get(f, key), prec).c_str(),
                    ratio_key.empty() ? "" : (fmt(get(f, ratio_key), 2) + "x").c_str());
      out << line;
    }
    out << "\n";
  };
  for (const auto& r : rows) print_row(r.label, r.key, r.ratio_key, r.prec);
  for (const char* l : {"sim", "motion", "sensor"}) {
    const std::string k = std::string("loop.") + l;
    print_row(std::string("loop ") + l + " |period-1ms| p50", k + ".p50_us", "", 1);
    print_row(std::string("loop ") + l + " |period-1ms| p99 (vs cyclictest p99)", k + ".p99_us", k + ".ratio_p99", 1);
    print_row(std::string("loop ") + l + " |period-1ms| max", k + ".max_us", "", 0);
    print_row(std::string("loop ") + l + " periods > 1 ms late (count)", k + ".late_1ms", "", 0);
    print_row(std::string("loop ") + l + " p99 without those", k + ".p99_without_late_us", "", 1);
  }
  print_row("sensor's wrench |period-1ms| p99 where it arrives", "arrival.sensor.p99_us", "arrival.sensor.ratio_p99",
            1);
  print_row("load average (1 min) at the window's start", "machine.loadavg_1min_at_start", "", 2);
  print_row("load average (1 min) at the window's end", "machine.loadavg_1min_at_end", "", 2);
  print_row("cyclictest under the cell's load p99", "cyclictest_under_load.p99_us", "", 0);
  print_row("cyclictest under load > 1 ms late (count)", "cyclictest_under_load.late_1ms", "", 0);
  if (runs.count("bridged")) {
    print_row("bridge: channels a client subscribed to", "bridge.channels", "", 0);
    print_row("bridge: messages/s to the client", "bridge.client_messages_per_s", "", 0);
    print_row("bridge: kB/s to the client", "bridge.client_kbytes_per_s", "", 0);
    print_row("CPU cellctl bridge [% of one core]", "bridge.cpu_pct", "", 1);
  }
  out << std::string(50 + order.size() * 21, '-') << "\n";
  for (const char* n : {"cell-sim", "cell-sensor", "cell-motion", "cell-force"})
    print_row(std::string("CPU ") + n + " [% of one core]", std::string("cpu.") + n + "_pct", "", 1);
  print_row("CPU services other than cell-sim [%]", "cpu.others_total_pct", "", 1);
  print_row("CPU cell-bench itself [%]", "cpu.cell-bench_pct", "", 1);
  out << "\ntargets (issue 7):\n";
  const std::vector<std::pair<std::string, std::string>> targets = {
      {"end-to-end p50 <= 2.5 x two-hop floor p50", "target.end_to_end_p50_le_2.5x"},
      {"end-to-end p99 <= 3 x two-hop floor p99", "target.end_to_end_p99_le_3x"},
      {"sim loop jitter p99 <= 1.5 x cyclictest p99", "target.loop_sim_p99_le_1.5x"},
      {"motion loop jitter p99 <= 1.5 x cyclictest p99", "target.loop_motion_p99_le_1.5x"},
      {"sensor loop jitter p99 <= 1.5 x cyclictest p99", "target.loop_sensor_p99_le_1.5x"},
      {"services other than cell-sim < 30% of one core", "target.others_cpu_lt_30pct"},
  };
  for (const auto& [label, key] : targets) {
    std::snprintf(line, sizeof line, "  %-50s", label.c_str());
    out << line;
    for (const auto& t : order) out << " " << t << ": " << (get(runs.at(t), key) == 1 ? "met    " : "NOT met");
    out << "\n";
  }
}

}  // namespace cell::bench
