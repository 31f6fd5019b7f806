#pragma once
/// \file markdown_table.hpp
/// Reading scripts/papers' Markdown tables in tests, and the numbers the tests recompute from the
/// records independently of papers.py (Wilson's interval).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

namespace molar::test_support {

inline std::string format(const char* fmt, double a, double b = 0, double c = 0) {
  char s[128];
  std::snprintf(s, sizeof s, fmt, a, b, c);
  return s;
}

/// The Markdown row of a table that starts with these cells.
inline std::string row_of(const std::string& table, const std::vector<std::string>& first) {
  std::string prefix = "|";
  for (const auto& c : first) prefix += " " + c + " |";
  std::istringstream in(table);
  for (std::string line; std::getline(in, line);)
    if (line.rfind(prefix, 0) == 0) return line;
  return {};
}

/// The k-th cell (0-based) of a Markdown row.
inline std::string cell(const std::string& row, std::size_t k) {
  std::vector<std::string> cells;
  std::istringstream in(row.substr(1));
  for (std::string c; std::getline(in, c, '|');) {
    const auto b = c.find_first_not_of(' '), e = c.find_last_not_of(' ');
    cells.push_back(b == std::string::npos ? "" : c.substr(b, e - b + 1));
  }
  return k < cells.size() ? cells[k] : "<no cell " + std::to_string(k) + ">";
}

/// The header's column index of `name` (999 when the table has no such column).
inline std::size_t column(const std::string& table, const std::string& name) {
  std::istringstream in(table);
  for (std::string line; std::getline(in, line);)
    if (line.rfind("| backend |", 0) == 0 || line.rfind("| family |", 0) == 0 ||
        line.rfind("| predicate |", 0) == 0)
      for (std::size_t k = 0;; ++k) {
        const auto c = cell(line, k);
        if (c.rfind("<no cell", 0) == 0) break;
        if (c == name) return k;
      }
  return 999;
}

/// Wilson's 95 % score interval, written independently of papers.py: "S % [L, H]".
inline std::string wilson_text(int k, int n) {
  const double z = 1.959963984540054, p = double(k) / n, z2 = z * z;
  const double centre = (p + z2 / (2 * n)) / (1 + z2 / n);
  const double half = z / (1 + z2 / n) * std::sqrt(p * (1 - p) / n + z2 / (4.0 * n * n));
  return format("%.1f %% [%.1f, %.1f]", 100 * p, 100 * std::max(0.0, centre - half),
                100 * std::min(1.0, centre + half));
}

}  // namespace molar::test_support
