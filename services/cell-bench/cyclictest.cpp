#include "cyclictest.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>

namespace cell::bench {

Cyclictest parse_cyclictest(const std::string& path) {
  Cyclictest c;
  std::ifstream in(path);
  std::string line;
  std::vector<double> v;
  double max_reported = NAN;
  while (std::getline(in, line)) {
    if (line.rfind("# Max Latencies:", 0) == 0) max_reported = std::strtod(line.c_str() + 16, nullptr);
    if (line.rfind("# Histogram Overflows:", 0) == 0) c.overflows = std::strtoull(line.c_str() + 22, nullptr, 10);
    if (line.empty() || line[0] == '#') continue;
    unsigned long us = 0, count = 0;
    if (std::sscanf(line.c_str(), "%lu %lu", &us, &count) != 2) continue;
    for (unsigned long i = 0; i < count; ++i) v.push_back(double(us));
    if (us > 1000) c.late_1ms += count;
  }
  for (uint64_t i = 0; i < c.overflows; ++i) v.push_back(std::isnan(max_reported) ? 1e9 : max_reported);
  c.late_1ms += c.overflows;
  c.lateness = stats_of(v);
  if (!std::isnan(max_reported)) c.lateness.max = max_reported;
  c.ok = c.lateness.n > 0;
  if (!c.ok) c.error = "no histogram in " + path;
  return c;
}

Cyclictest median_cyclictest(const std::vector<Cyclictest>& rounds) {
  std::vector<const Cyclictest*> ok;
  for (const auto& c : rounds)
    if (c.ok) ok.push_back(&c);
  if (ok.empty()) return rounds.empty() ? Cyclictest{} : rounds.front();
  auto median = [&](auto field) {
    std::vector<double> v;
    for (const Cyclictest* c : ok) v.push_back(double(field(*c)));
    return stats_of(v).p50;
  };
  // the fields the table and the figures print
  Cyclictest m = *ok.front();
  m.lateness.n = size_t(median([](const Cyclictest& c) { return c.lateness.n; }));
  m.lateness.p50 = median([](const Cyclictest& c) { return c.lateness.p50; });
  m.lateness.p99 = median([](const Cyclictest& c) { return c.lateness.p99; });
  m.lateness.max = median([](const Cyclictest& c) { return c.lateness.max; });
  m.late_1ms = uint64_t(median([](const Cyclictest& c) { return c.late_1ms; }));
  return m;
}

std::vector<std::string> cyclictest_args(const std::string& exe, long loops) {
  // SCHED_OTHER (no -p), like the services by default; one thread; 1 kHz; histogram to 20 ms
  return {exe, "-q", "-t1", "-i1000", "-l", std::to_string(loops), "-h", "20000"};
}

void add_cyclictest(Figures& f, const std::string& key, const Cyclictest& c) {
  f.emplace_back(key + ".n", double(c.lateness.n));
  f.emplace_back(key + ".p50_us", c.lateness.p50);
  f.emplace_back(key + ".p99_us", c.lateness.p99);
  f.emplace_back(key + ".max_us", c.lateness.max);
  f.emplace_back(key + ".late_1ms", double(c.late_1ms));
}

}  // namespace cell::bench
