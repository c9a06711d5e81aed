#include "json.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <vector>

namespace cell::bench {

void json_string(std::ostream& out, const std::string& s) {
  out << '"';
  for (char c : s) {
    if (c == '"' || c == '\\')
      out << '\\' << c;
    else if (static_cast<unsigned char>(c) < 0x20)
      out << ' ';
    else
      out << c;
  }
  out << '"';
}

void json_number(std::ostream& out, double v) {
  if (!std::isfinite(v)) {
    out << "null";
    return;
  }
  char b[64];
  std::snprintf(b, sizeof b, "%.6g", v);
  out << b;
}

void json_figures(std::ostream& out, const Figures& f, int indent) {
  struct Node {
    std::vector<std::string> order;
    std::map<std::string, Node> children;
    double value = NAN;
    bool leaf = false;
  };
  Node root;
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
    Node* n = &root;
    for (const auto& p : parts) {
      if (!n->children.count(p)) n->order.push_back(p);
      n = &n->children[p];
    }
    n->leaf = true;
    n->value = v;
  }
  std::function<void(const Node&, int)> emit = [&](const Node& n, int ind) {
    if (n.leaf && n.children.empty()) return json_number(out, n.value);
    out << "{";
    bool first = true;
    for (const auto& k : n.order) {
      out << (first ? "\n" : ",\n") << std::string(size_t(ind + 2), ' ');
      first = false;
      json_string(out, k);
      out << ": ";
      emit(n.children.at(k), ind + 2);
    }
    out << "\n" << std::string(size_t(ind), ' ') << "}";
  };
  emit(root, indent);
}

}  // namespace cell::bench
