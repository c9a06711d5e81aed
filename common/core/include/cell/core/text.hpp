#pragma once
// Text helpers for the files people write and the cell reads: CSV lines, key lists.

#include <string>
#include <vector>

namespace cell {

/// `s` without leading and trailing blanks (space, tab, the '\r' of a CRLF line).
inline std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r");
  return s.substr(b, e - b + 1);
}

/// The fields of `line` between the separators `sep`, as written (n separators, n + 1
/// fields; an empty line is one empty field). `trimmed`: each field trimmed.
inline std::vector<std::string> split(const std::string& line, char sep, bool trimmed = false) {
  std::vector<std::string> out;
  std::string::size_type start = 0;
  while (true) {
    const auto pos = line.find(sep, start);
    std::string field = line.substr(start, pos == std::string::npos ? std::string::npos : pos - start);
    out.push_back(trimmed ? trim(field) : field);
    if (pos == std::string::npos) break;
    start = pos + 1;
  }
  return out;
}

}  // namespace cell
