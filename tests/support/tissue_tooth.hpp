#pragma once
/// \file tissue_tooth.hpp
/// A small cylindrical "tooth" as closed triangle surfaces of revolution, in the two conventions of
/// tooth/tissue_convention.hpp, generated in the tests rather than committed:
///
/// - tissue: an enamel cap (outer radius 5, cavity radius 4, from the CEJ at z = 0 up to 6, cavity
///   roof at 4.5); a dentine body of radius 4 from z = −8 to 4.6 with a tunnel of radius 1.2 bored
///   from below up to z = 2.5, its axis shifted 0.1 along x (so it overlaps the enamel by 0.1 mm on
///   +x and leaves a 0.1 mm gap on −x); a pulp of radius 1.2 from z = −8.6 to 2.5, shifted a further
///   0.1 along y (overlapping the tunnel wall by 0.1 on +y, a 0.1 gap on −y), whose canal leaves the
///   root's bottom at z = −8 (the apical foramen) and goes on 0.6 mm;
/// - nested: the same tooth as the slice model has it — the outer crown surface (radius 5, z 0 to 6),
///   the dentine's outer surface (radius 4, z −8 to 4.5), the pulp (radius 1.2, z −7.5 to 2.5).
#include <array>
#include <cmath>
#include <cstddef>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

namespace molar::test_support {

struct TriangleSurface {
  std::vector<std::array<double, 3>> points;
  std::vector<std::array<std::size_t, 3>> triangles;
};

/// The surface swept by revolving a profile polyline (r, z) about the vertical line through (cx, cy)
/// with `n` segments; the profile starts and ends on the axis (r = 0) and has r > 0 in between, so
/// the surface is a closed sphere-like shell.
inline TriangleSurface revolved(const std::vector<std::array<double, 2>>& profile, double cx, double cy,
                                std::size_t n = 64) {
  TriangleSurface s;
  const std::size_t m = profile.size();  // rings 1 … m − 2, poles 0 and m − 1
  s.points.push_back({cx, cy, profile.front()[1]});
  for (std::size_t j = 1; j + 1 < m; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      const double t = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(n);
      s.points.push_back({cx + profile[j][0] * std::cos(t), cy + profile[j][0] * std::sin(t), profile[j][1]});
    }
  s.points.push_back({cx, cy, profile.back()[1]});
  auto id = [&](std::size_t j, std::size_t i) { return 1 + (j - 1) * n + (i % n); };
  const std::size_t last = s.points.size() - 1;
  for (std::size_t i = 0; i < n; ++i) s.triangles.push_back({0, id(1, i + 1), id(1, i)});
  for (std::size_t j = 1; j + 2 < m; ++j)
    for (std::size_t i = 0; i < n; ++i) {
      s.triangles.push_back({id(j, i), id(j, i + 1), id(j + 1, i + 1)});
      s.triangles.push_back({id(j, i), id(j + 1, i + 1), id(j + 1, i)});
    }
  for (std::size_t i = 0; i < n; ++i) s.triangles.push_back({last, id(m - 2, i), id(m - 2, i + 1)});
  return s;
}

/// enamel, dentine, pulp of the tissue-convention tooth (see the file comment).
inline std::vector<TriangleSurface> tissue_tooth() {
  return {revolved({{0, 4.5}, {4, 4.5}, {4, 0}, {5, 0}, {5, 6}, {0, 6}}, 0, 0),
          revolved({{0, 2.5}, {1.2, 2.5}, {1.2, -8}, {4, -8}, {4, 4.6}, {0, 4.6}}, 0.1, 0),
          revolved({{0, -8.6}, {1.2, -8.6}, {1.2, 2.5}, {0, 2.5}}, 0.1, 0.1)};
}

/// enamel, dentine, pulp of the nested-convention tooth.
inline std::vector<TriangleSurface> nested_tooth() {
  return {revolved({{0, 0}, {5, 0}, {5, 6}, {0, 6}}, 0, 0),
          revolved({{0, -8}, {4, -8}, {4, 4.5}, {0, 4.5}}, 0, 0),
          revolved({{0, -7.5}, {1.2, -7.5}, {1.2, 2.5}, {0, 2.5}}, 0, 0)};
}

inline void write_off(const std::filesystem::path& file, const TriangleSurface& s) {
  std::ofstream os(file);
  os.precision(17);
  os << "OFF\n" << s.points.size() << ' ' << s.triangles.size() << " 0\n";
  for (const auto& p : s.points) os << p[0] << ' ' << p[1] << ' ' << p[2] << '\n';
  for (const auto& t : s.triangles) os << "3 " << t[0] << ' ' << t[1] << ' ' << t[2] << '\n';
}

}  // namespace molar::test_support
