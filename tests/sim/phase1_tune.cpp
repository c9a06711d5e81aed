// Phase-1 tuning tool: runs both strategies over a range of lateral offsets and prints the
// outcome, time, peak forces, final plug position and the simulation's speed.
//   phase1_tune [trace_file strategy(g|a) offset_mm]
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>

#include "harness.hpp"

using namespace cell::sim;
using namespace cell::sim::harness;

int main(int argc, char** argv) {
  try {
    auto scene = std::make_shared<const SceneModel>(scene_path());
    const SimConfig sc = default_sim_config();
    if (argc >= 4) {
      RunParams p;
      p.strategy = argv[2][0] == 'a' ? Strategy::active_compliance : Strategy::guarded;
      p.offset_x = std::atof(argv[3]) * 1e-3;
      p.record_trace = true;
      const RunResult r = run_phase1(scene, p, sc);
      FILE* f = std::fopen(argv[1], "w");
      if (!f) return 1;
      std::fprintf(f, "t fx fy fz cx cy cz px py pz wx wy pa pb\n");
      for (const auto& s : r.trace)
        std::fprintf(f, "%.4f %.3f %.3f %.3f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n",
                     s.t, s.force.x(), s.force.y(), s.force.z(), s.tool_cmd.x(), s.tool_cmd.y(),
                     s.tool_cmd.z(), s.plug.x(), s.plug.y(), s.plug.z(), s.wrist_x, s.wrist_y,
                     s.pin_a, s.pin_b);
      std::fclose(f);
      std::printf("%s: %s t=%.2f peakFz(before seat)=%.1f\n", argv[1], r.outcome.c_str(), r.time,
                  r.peak_fz_before_seat);
      return 0;
    }
    double sim_total = 0.0, wall_total = 0.0;
    for (int s = 0; s < 2; ++s) {
      for (double d_mm : {0.0, 1.0, 2.0, 3.0, 4.0, 5.0}) {
        RunParams p;
        p.strategy = s == 0 ? Strategy::guarded : Strategy::active_compliance;
        p.offset_x = d_mm * 1e-3;
        const RunResult r = run_phase1(scene, p, sc);
        sim_total += r.time + p.tare_time;
        wall_total += r.wall_time;
        std::printf(
            "%-8s d=%.1f mm  %-7s %-34s t=%6.2f s  peak |F|=(%5.1f %5.1f %6.1f) N  "
            "peak Fz above seat=%6.1f N  plug=(%.4f %.4f %.4f)  x%.1f real time\n",
            s == 0 ? "guarded" : "AC", d_mm, r.success ? "SUCCESS" : "FAIL", r.outcome.c_str(),
            r.time, r.peak_force.x(), r.peak_force.y(), r.peak_force.z(), r.peak_fz_before_seat,
            r.final_plug.x(), r.final_plug.y(), r.final_plug.z(),
            (r.time + p.tare_time) / r.wall_time);
      }
    }
    std::printf("total: %.1f s simulated in %.1f s wall: %.1fx real time\n", sim_total,
                wall_total, sim_total / wall_total);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "phase1_tune: %s\n", e.what());
    return 1;
  }
  return 0;
}
