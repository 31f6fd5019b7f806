#include "molar/experiments/families.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace molar::experiments {

PointSet uniform_cube(std::size_t n, std::uint64_t seed) {
  Random r(seed);
  PointSet p;
  p.reserve(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double x = r.uniform(), y = r.uniform(), z = r.uniform();
    p.push_back(x, y, z);
  }
  return p;
}

PointSet grid(int k) {
  PointSet p;
  p.reserve(std::size_t(k) * k * k);
  for (int x = 0; x < k; ++x)
    for (int y = 0; y < k; ++y)
      for (int z = 0; z < k; ++z) p.push_back(x, y, z);
  return p;
}

PointSet random_sphere(std::size_t n, std::uint64_t seed) {
  Random r(seed);
  PointSet p;
  p.reserve(n);
  while (p.size() < n) {
    const double x = r.normal(), y = r.normal(), z = r.normal();
    const double l = std::sqrt(x * x + y * y + z * z);
    if (l > 0) p.push_back(x / l, y / l, z / l);
  }
  return p;
}

PointSet lattice_sphere(long r2) {
  PointSet p;
  const long r = static_cast<long>(std::sqrt(double(r2))) + 1;
  for (long x = -r; x <= r; ++x)
    for (long y = -r; y <= r; ++y) {
      const long rest = r2 - x * x - y * y;
      if (rest < 0) continue;
      const long z = static_cast<long>(std::llround(std::sqrt(double(rest))));
      if (z * z != rest) continue;
      p.push_back(double(x), double(y), double(z));
      if (z != 0) p.push_back(double(x), double(y), double(-z));
    }
  return p;
}

PointSet integer_rings(int rings, long r2, bool vary) {
  // Radii² with many representations as sums of two squares (products of primes ≡ 1 mod 4).
  static const long varied[] = {25, 65, 85, 125, 145, 169, 185, 205, 221, 265, 325};
  PointSet p;
  for (int k = 0; k < rings; ++k) {
    const long q = vary ? varied[k % (sizeof(varied) / sizeof(varied[0]))] : r2;
    const long r = static_cast<long>(std::sqrt(double(q))) + 1;
    for (long x = -r; x <= r; ++x) {
      const long rest = q - x * x;
      if (rest < 0) continue;
      const long y = static_cast<long>(std::llround(std::sqrt(double(rest))));
      if (y * y != rest) continue;
      p.push_back(double(x), double(y), double(k));
      if (y != 0) p.push_back(double(x), double(-y), double(k));
    }
  }
  return p;
}

PointSet stacked_contours(std::size_t slices, std::size_t per_slice, double a, double b, double spacing) {
  PointSet p;
  p.reserve(slices * per_slice);
  for (std::size_t s = 0; s < slices; ++s) {
    const double t = slices > 1 ? double(s) / double(slices - 1) : 0.0;
    const double scale = 1.0 - 0.3 * t * t;  // narrowing towards the root, as a crown does
    for (std::size_t i = 0; i < per_slice; ++i) {
      const double phi = 2.0 * std::numbers::pi * double(i) / double(per_slice);
      p.push_back(a * scale * std::cos(phi), b * scale * std::sin(phi), spacing * double(s));
    }
  }
  return p;
}

PointSet cube_vertices(double s) {
  PointSet p;
  for (int c = 0; c < 8; ++c) p.push_back(s * (c & 1), s * ((c >> 1) & 1), s * ((c >> 2) & 1));
  return p;
}

PointSet octahedron_vertices(double s) {
  PointSet p;
  for (int k = 0; k < 3; ++k)
    for (int sign : {-1, 1}) {
      double q[3] = {0, 0, 0};
      q[k] = s * sign;
      p.push_back(q[0], q[1], q[2]);
    }
  return p;
}

PointSet with_duplicates(const PointSet& base, std::size_t every) {
  PointSet p = base;
  for (std::size_t i = 0; i < base.size(); i += std::max<std::size_t>(every, 1))
    p.push_back(base[i][0], base[i][1], base[i][2]);
  return p;
}

PointSet translated(const PointSet& base, double dx, double dy, double dz) {
  PointSet p = base;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p[i][0] += dx;
    p[i][1] += dy;
    p[i][2] += dz;
  }
  return p;
}

PointSet family(const std::string& name, std::size_t n, std::uint64_t seed) {
  if (name == "uniform") return uniform_cube(n, seed);
  if (name == "grid") return grid(std::max(2, static_cast<int>(std::llround(std::cbrt(double(n))))));
  if (name == "sphere") return random_sphere(n, seed);
  if (name == "lattice-sphere") return lattice_sphere(static_cast<long>(n));
  if (name == "rings") return integer_rings(static_cast<int>(std::max<std::size_t>(n / 12, 2)), 325, true);
  if (name == "contours") {
    const std::size_t per = std::max<std::size_t>(static_cast<std::size_t>(std::sqrt(double(n) * 20.0)), 8);
    return stacked_contours(std::max<std::size_t>(n / per, 2), per);
  }
  std::string expected;
  for (const auto& n : family_names()) expected += (expected.empty() ? "" : "|") + n;
  throw std::invalid_argument("unknown point family '" + name + "' (expected " + expected + ")");
}

std::vector<std::string> family_names() {
  std::vector<std::string> v;
  for (const auto& f : family_table) v.push_back(f.name);
  return v;
}

}  // namespace molar::experiments
