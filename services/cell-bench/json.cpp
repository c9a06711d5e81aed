#include "json.hpp"

#include <cctype>
#include <cmath>
#include <string>
#include <vector>

namespace cell::bench {

nlohmann::ordered_json figures_json(const Figures& f) {
  nlohmann::ordered_json root = nlohmann::ordered_json::object();
  for (const auto& [key, v] : f) {
    std::vector<std::string> parts;
    std::string cur;
    for (size_t i = 0; i < key.size(); ++i) {
      if (key[i] == '.' && !(i + 1 < key.size() && std::isdigit(static_cast<unsigned char>(key[i + 1])))) {
        parts.push_back(cur);
        cur.clear();
      } else {
        cur += key[i];
      }
    }
    parts.push_back(cur);
    nlohmann::ordered_json* node = &root;
    for (size_t i = 0; i + 1 < parts.size(); ++i) {
      nlohmann::ordered_json& child = (*node)[parts[i]];
      if (!child.is_object()) child = nlohmann::ordered_json::object();
      node = &child;
    }
    nlohmann::ordered_json& leaf = (*node)[parts.back()];
    if (leaf.is_object() && !leaf.empty()) continue;  // the longer keys' object wins
    leaf = std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  }
  return root;
}

}  // namespace cell::bench
