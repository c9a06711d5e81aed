// The learning CSV corpus (tests/corpora/csv, the MANIFEST's load_run and load_trajectory
// lines): every bad run recording and reference trajectory is refused with a LearningError
// that names the file, the line and what is allowed, and nothing else escapes.

#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cell/learning/reference_trajectory.hpp"
#include "cell/learning/run_recording.hpp"

namespace {

struct Case {
  std::string file;
  std::vector<std::string> fragments;
};

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t");
  const auto e = s.find_last_not_of(" \t");
  return b == std::string::npos ? "" : s.substr(b, e - b + 1);
}

std::vector<Case> cases_for(const std::string& program) {
  std::ifstream in(std::string(CELL_CORPUS_DIR) + "/MANIFEST");
  EXPECT_TRUE(in) << "cannot read " << CELL_CORPUS_DIR << "/MANIFEST";
  std::vector<Case> out;
  for (std::string line; std::getline(in, line);) {
    line = trim(line.substr(0, line.find('#')));
    if (line.empty()) continue;
    std::vector<std::string> parts;
    std::stringstream s(line);
    for (std::string p; std::getline(s, p, '|');) parts.push_back(trim(p));
    if (parts.size() != 3 || parts[1] != program) continue;
    Case c{parts[0], {}};
    for (std::size_t at = 0; at <= parts[2].size();) {
      const auto next = parts[2].find("&&", at);
      const std::string f = trim(parts[2].substr(at, next == std::string::npos ? std::string::npos : next - at));
      if (!f.empty()) c.fragments.push_back(f);
      if (next == std::string::npos) break;
      at = next + 2;
    }
    out.push_back(c);
  }
  return out;
}

template <class Load>
void expect_each_refused(const std::string& program, Load load) {
  const auto cases = cases_for(program);
  ASSERT_GE(cases.size(), 5u) << "the corpus lost its " << program << " cases";
  for (const Case& c : cases) {
    SCOPED_TRACE(c.file);
    const std::string path = std::string(CELL_CORPUS_DIR) + "/" + c.file;
    try {
      load(path);
      ADD_FAILURE() << program << " accepted " << c.file;
    } catch (const cell::learning::LearningError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(c.file), std::string::npos) << "the file is not named: " << what;
      for (const auto& f : c.fragments) EXPECT_NE(what.find(f), std::string::npos) << "lacks '" << f << "': " << what;
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a LearningError: " << e.what();
    }
  }
}

TEST(LearningCsvCorpus, EveryBadRunRecordingIsRefusedNamingTheFileTheLineAndWhatIsAllowed) {
  expect_each_refused("load_run", [](const std::string& p) { cell::learning::load_run(p); });
}

TEST(LearningCsvCorpus, EveryBadReferenceTrajectoryIsRefusedNamingTheFileTheLineAndWhatIsAllowed) {
  expect_each_refused("load_trajectory",
                      [](const std::string& p) { cell::learning::ReferenceTrajectory::load_file(p); });
}

}  // namespace
