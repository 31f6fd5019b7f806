#pragma once
/// \file generators.hpp
/// RapidCheck generators of adversarial point sets for Delaunay properties. Header-only;
/// included only by tests and fuzz tools, so it may depend on RapidCheck.
///
/// Every generated `Cloud` is built by plain C++ (`make_cloud`) from one 64-bit seed drawn from
/// RapidCheck's random source, so a cloud is reproducible without RapidCheck (scripts, experiments).
/// Shrinking only *removes points* (halves, quarters, … down to single points, QuickCheck's list
/// shrinking with chunk-aligned starts, O(n log n) candidates): coordinates are never nudged, so a
/// cospherical subset stays cospherical and a near-degenerate one stays exactly as near. A shrink
/// candidate is skipped when it would leave fewer than 5 distinct points or make the set all
/// coplanar (exact orient3d), so every cloud — generated or shrunk — has a 3D triangulation.
///
/// Families (`Kind`), each optionally transformed (see `make_cloud`):
/// - exactly degenerate (integer coordinates, every difference and product exact):
///   `lattice_sphere` (x²+y²+z² = N, N with many representations), `pythagorean` (quadruples
///   a²+b²+c² = d² scaled onto the sphere of radius R, d | R), `grid` (k×k×k and sub-grids: every
///   unit cell cospherical), `rings` (x²+y² = N in parallel planes, equal or different radii),
///   `polyhedra` (cube and octahedron vertices, subdivided and nested), `flats` (collinear and
///   coplanar integer subsets inside a 3D set), `duplicates` (any exact family with exact copies);
/// - near-degenerate (computed with sqrt/cos/sin, within rounding of the degeneracy):
///   `random_sphere` (random directions normalised onto a sphere), `contours` (cos/sin circles and
///   ellipses in parallel planes), `kettner` (a grid of adjacent doubles near a sphere point, after
///   Kettner et al., "Classroom examples of robustness problems in geometric computations",
///   CGTA 40(1), 2008, whose orientation failures are found on such grids).
/// Transforms: translation by an exactly representable large offset (10^5…10^15: an integer below
/// 2^53 minus the extent for the integer families, so the shift is exact), scaling by 2^k, a few-ulp
/// perturbation of some coordinates, mixing with uniform random points.
/// Sizes: 5 … `max_points` (default ~3000), growing with RapidCheck's size parameter.
#include <rapidcheck.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <limits>
#include <memory>
#include <numeric>
#include <ostream>
#include <set>
#include <span>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "molar/experiments/families.hpp"
#include "molar/predicates/adaptive.hpp"
#include "molar/triangulation/mesh_data.hpp"

namespace molar::experiments {

enum class Kind : std::uint8_t {
  lattice_sphere,
  pythagorean,
  grid,
  rings,
  polyhedra,
  flats,
  duplicates,
  random_sphere,
  contours,
  kettner,
};

inline constexpr Kind exact_kinds[] = {Kind::lattice_sphere, Kind::pythagorean, Kind::grid,      Kind::rings,
                                       Kind::polyhedra,      Kind::flats,       Kind::duplicates};
inline constexpr Kind near_degenerate_kinds[] = {Kind::random_sphere, Kind::contours, Kind::kettner};
inline constexpr Kind all_kinds[] = {
    Kind::lattice_sphere, Kind::pythagorean, Kind::grid,          Kind::rings,    Kind::polyhedra,
    Kind::flats,          Kind::duplicates,  Kind::random_sphere, Kind::contours, Kind::kettner};

inline std::string to_string(Kind k) {
  // The family vocabulary of families.hpp where a kind is one of its families.
  constexpr const char* names[] = {"lattice-sphere", "pythagorean", "grid",   "rings",    "polyhedra",
                                   "flats",          "duplicates",  "sphere", "contours", "kettner"};
  return names[static_cast<int>(k)];
}

/// Which transforms make_cloud may apply (all on by default).
struct Transforms {
  bool translate = true;
  bool scale = true;
  bool perturb = true;
  bool mix_uniform = true;
};

/// A generated point set with the recipe that made it (for messages and regression headers).
struct Cloud {
  std::string recipe;  ///< e.g. "lattice-sphere N=225 subset=0.5 translate=(…)"; "shrunk" appended
  std::uint64_t seed = 0;
  triangulation::PointSet points;
  std::size_t size() const noexcept { return points.size(); }
};

/// The cloud as `.xyz` text with a `#` header (the recipe), every coordinate round-trip exact.
inline std::string to_xyz(const Cloud& c) {
  std::ostringstream os;
  os << "# " << c.recipe << " (seed " << c.seed << ", " << c.size() << " points)\n";
  os << std::setprecision(17);
  for (std::size_t i = 0; i < c.size(); ++i)
    os << c.points[i][0] << ' ' << c.points[i][1] << ' ' << c.points[i][2] << '\n';
  return os.str();
}

/// RapidCheck's printer (found by ADL): the recipe and, for small clouds, every point.
inline void showValue(const Cloud& c, std::ostream& os) {
  if (c.size() <= 200) {
    os << to_xyz(c);
  } else {
    os << c.recipe << " (seed " << c.seed << ", " << c.size() << " points; too many to print)";
  }
}

namespace generators_detail {

using Point = std::array<double, 3>;
using Points = std::vector<Point>;

inline triangulation::PointSet to_point_set(const Points& p) {
  triangulation::PointSet s;
  s.reserve(p.size());
  for (const auto& q : p) s.push_back(q[0], q[1], q[2]);
  return s;
}
inline Points from_point_set(const triangulation::PointSet& s) {
  Points p(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) p[i] = {s[i][0], s[i][1], s[i][2]};
  return p;
}

/// Exactly: at least 4 distinct points, not all coplanar (Adaptive is exact).
inline bool has_3d_triangulation(const triangulation::PointSet& s) {
  using predicates::Adaptive;
  using predicates::Sign;
  const std::size_t n = s.size();
  if (n < 4) return false;
  std::size_t b = n;
  for (std::size_t i = 1; i < n && b == n; ++i)
    if (s[i][0] != s[0][0] || s[i][1] != s[0][1] || s[i][2] != s[0][2]) b = i;
  if (b == n) return false;
  // A third point not collinear with 0 and b: some 2D projection's orient2d is non-zero.
  std::size_t c = n;
  for (std::size_t i = b + 1; i < n && c == n; ++i) {
    for (int ax = 0; ax < 3 && c == n; ++ax) {
      const int u = (ax + 1) % 3, v = (ax + 2) % 3;
      const double p0[2] = {s[0][u], s[0][v]}, p1[2] = {s[b][u], s[b][v]}, p2[2] = {s[i][u], s[i][v]};
      if (Adaptive::orient2d(p0, p1, p2) != Sign::zero) c = i;
    }
  }
  if (c == n) return false;
  for (std::size_t i = 0; i < n; ++i)
    if (Adaptive::orient3d(s[0], s[b], s[c], s[i]) != Sign::zero) return true;
  return false;
}

inline std::size_t distinct_count(const triangulation::PointSet& s) {
  std::set<std::tuple<double, double, double>> seen;
  for (std::size_t i = 0; i < s.size(); ++i) seen.emplace(s[i][0], s[i][1], s[i][2]);
  return seen.size();
}

/// A cloud shrinks to a smaller one only if it keeps ≥ 5 distinct points and a 3D triangulation.
inline bool acceptable(const triangulation::PointSet& s) {
  return s.size() >= 5 && has_3d_triangulation(s) && distinct_count(s) >= 5;
}

/// Integer points with x²+y²+z² = n.
inline Points sphere_points(long n) { return from_point_set(lattice_sphere(n)); }

/// Integer points with x²+y² = n.
inline std::vector<std::array<long, 2>> circle_points(long n) {
  std::vector<std::array<long, 2>> c;
  const long m = static_cast<long>(std::sqrt(double(n))) + 1;
  for (long x = -m; x <= m; ++x)
    for (long y = -m; y <= m; ++y)
      if (x * x + y * y == n) c.push_back({x, y});
  return c;
}

/// Keeps each point with probability `keep` (at least `at_least` of them if possible, in order).
inline Points random_subset(const Points& p, double keep, std::size_t at_least,
                            triangulation::SplitMix64& rng) {
  if (keep >= 1 || p.size() <= at_least) return p;
  std::vector<std::size_t> idx(p.size());
  std::iota(idx.begin(), idx.end(), 0);
  triangulation::shuffle(std::span(idx), rng);
  const std::size_t k = std::max(at_least, static_cast<std::size_t>(keep * double(p.size())));
  idx.resize(std::min(k, p.size()));
  std::sort(idx.begin(), idx.end());
  Points q;
  for (auto i : idx) q.push_back(p[i]);
  return q;
}

inline double extent(const Points& p) {
  double e = 0;
  for (const auto& q : p)
    for (double x : q) e = std::max(e, std::abs(x));
  return e;
}

/// The largest integer 10^a·m offsets, drawn between 1e5 and 1e15, whose sum with every coordinate
/// of magnitude ≤ `ext` (integers) stays below 2^53, so integer + offset is exact.
inline double exact_integer_offset(double ext, triangulation::SplitMix64& rng) {
  const double limit = 0x1p53 - ext - 1;
  const double e10 = 5 + 10 * rng.uniform();
  double o = std::floor(std::pow(10.0, e10));
  o = std::min(o, limit);
  return (rng() & 1) ? o : -o;
}

/// The exactly degenerate families: integer coordinates. `target` is the wished size.
inline Points make_exact_family(Kind kind, std::size_t target, triangulation::SplitMix64& rng,
                                std::string& recipe) {
  std::ostringstream r;
  Points p;
  auto pick = [&](std::initializer_list<long> v) { return *(v.begin() + rng.below(v.size())); };
  switch (kind) {
    case Kind::lattice_sphere: {
      // Sums of three squares with many representations: 3·3^k, 81, 225, 1089 = 33², 325 = 5²·13,
      // 1105 = 5·13·17 and its multiples (primes ≡ 1 mod 4 multiply the count).
      const long n = target < 60    ? pick({3, 9, 11, 27, 81})
                     : target < 300 ? pick({81, 225, 325, 1089})
                                    : pick({1105, 5525, 9945});
      p = sphere_points(n);
      r << "lattice-sphere N=" << n;
      break;
    }
    case Kind::pythagorean: {
      // Quadruples (a,b,c,d), a²+b²+c² = d², for every divisor d of R, scaled by R/d onto radius R.
      const long R = target < 100 ? pick({6, 9, 12, 15}) : pick({30, 42, 45, 63});
      for (long d = 1; d <= R; ++d) {
        if (R % d) continue;
        for (const auto& q : sphere_points(d * d)) {
          const double s = double(R / d);
          p.push_back({q[0] * s, q[1] * s, q[2] * s});
        }
      }
      std::sort(p.begin(), p.end());
      p.erase(std::unique(p.begin(), p.end()), p.end());
      r << "pythagorean R=" << R;
      break;
    }
    case Kind::grid: {
      const int k = std::clamp(static_cast<int>(std::cbrt(double(target))), 2, 14);
      const int kx = k, ky = std::max(2, k - int(rng() % 2)), kz = std::max(2, k - int(rng() % 3));
      const int step = 1 + int(rng() % 3);  // sub-grid: every step-th lattice point
      for (int x = 0; x < kx; ++x)
        for (int y = 0; y < ky; ++y)
          for (int z = 0; z < kz; ++z) p.push_back({double(x * step), double(y * step), double(z * step)});
      r << "grid " << kx << "x" << ky << "x" << kz << " step=" << step;
      break;
    }
    case Kind::rings: {
      const bool equal = rng() & 1;
      const long base = pick({25, 65, 325, 1105});
      const std::size_t per = std::max<std::size_t>(4, circle_points(base).size());
      const int rings = std::clamp(static_cast<int>(target / per), 2, 40);
      constexpr long radii[] = {25, 50, 65, 85, 125, 130, 169, 325, 425, 625, 1105};
      const long spacing = 1 + long(rng() % 4);
      for (int z = 0; z < rings; ++z) {
        const long n = equal ? base : radii[rng() % std::size(radii)];
        for (const auto& c : circle_points(n)) p.push_back({double(c[0]), double(c[1]), double(z * spacing)});
      }
      r << "rings " << rings << (equal ? " equal N=" : " different radii, first N=") << base
        << " spacing=" << spacing;
      break;
    }
    case Kind::polyhedra: {
      // Cube (±s)³ and octahedron ±s·e_k vertices, nested at radii 1..m and subdivided cube faces
      // (the cube's edge midpoints are cospherical too).
      const int shells = std::clamp(static_cast<int>(target / 26), 1, 60);
      for (int s = 1; s <= shells; ++s) {
        const double h = 2.0 * s;
        for (int x = -1; x <= 1; ++x)
          for (int y = -1; y <= 1; ++y)
            for (int z = -1; z <= 1; ++z) {
              const int nz = (x != 0) + (y != 0) + (z != 0);
              if (nz == 3 || (nz == 2 && (rng() & 1)) || nz == 1) p.push_back({x * h, y * h, z * h});
            }
      }
      r << "polyhedra shells=" << shells;
      break;
    }
    case Kind::flats: {
      // Random integer points plus a collinear run and a coplanar lattice patch inside them.
      const std::size_t m = std::max<std::size_t>(5, target / 3);
      auto u = [&] { return double(std::int64_t(rng.below(101)) - 50); };
      for (std::size_t i = 0; i < m; ++i) p.push_back({u(), u(), u()});
      const int d[3] = {1 + int(rng() % 3), int(rng() % 3), int(rng() % 2)};
      for (std::size_t i = 0; i < m; ++i)
        p.push_back(
            {-20.0 + d[0] * double(i % 40), -20.0 + d[1] * double(i % 40), double(d[2]) * double(i % 40)});
      const int a[3] = {1, 2, 2}, b[3] = {2, 1, -2};  // orthogonal, |a| = |b| = 3: cocircular points too
      const int side = std::max(2, static_cast<int>(std::sqrt(double(m))));
      for (int i = 0; i < side; ++i)
        for (int j = 0; j < side; ++j)
          p.push_back(
              {double(i * a[0] + j * b[0]), double(i * a[1] + j * b[1]), double(i * a[2] + j * b[2])});
      r << "flats m=" << m << " line=(" << d[0] << "," << d[1] << "," << d[2] << ") plane " << side << "x"
        << side;
      break;
    }
    case Kind::duplicates: {
      const Kind inner[] = {Kind::lattice_sphere, Kind::grid, Kind::rings};
      std::string sub;
      p = make_exact_family(inner[rng() % 3], target * 2 / 3 + 5, rng, sub);
      const std::size_t k = std::max<std::size_t>(1, p.size() / 3);
      for (std::size_t i = 0; i < k; ++i) p.push_back(p[rng() % p.size()]);
      triangulation::shuffle(std::span(p), rng);
      r << "duplicates of (" << sub << ") +" << k;
      break;
    }
    default:
      break;
  }
  recipe = r.str();
  return p;
}

inline Points make_near_family(Kind kind, std::size_t target, triangulation::SplitMix64& rng,
                               std::string& recipe) {
  std::ostringstream r;
  Points p;
  switch (kind) {
    case Kind::random_sphere: {
      const std::size_t n = std::max<std::size_t>(8, target);
      p = from_point_set(random_sphere(n, rng()));
      r << "sphere n=" << n;
      break;
    }
    case Kind::contours: {
      // Equal circles, or ellipses varying with height (a tooth's slice contours), from cos/sin.
      const bool circles = rng() & 1;
      const std::size_t per = 8 + rng() % 40;
      const std::size_t slices = std::clamp<std::size_t>(target / per, 2, 60);
      if (circles) {
        const double rad = 1.0 + double(rng() % 8);
        for (std::size_t s = 0; s < slices; ++s)
          for (std::size_t i = 0; i < per; ++i) {
            const double t = 2.0 * M_PI * double(i) / double(per);
            p.push_back({rad * std::cos(t), rad * std::sin(t), double(s)});
          }
      } else {
        p = from_point_set(stacked_contours(slices, per, 4.0 + double(rng() % 4), 3.0 + double(rng() % 3)));
      }
      r << "contours " << (circles ? "circles " : "ellipses ") << slices << "x" << per;
      break;
    }
    case Kind::kettner: {
      // A k×k×k grid of adjacent doubles around one point of a near-cospherical set.
      const std::size_t m = std::max<std::size_t>(8, target / 2);
      p = from_point_set(random_sphere(m, rng()));
      const Point c = p[rng() % p.size()];
      const int k = std::clamp(static_cast<int>(std::cbrt(double(target - m + 1))), 2, 10);
      for (int i = 0; i < k; ++i)
        for (int j = 0; j < k; ++j)
          for (int l = 0; l < k; ++l) {
            Point q = c;
            const int off[3] = {i, j, l};
            for (int a = 0; a < 3; ++a)
              for (int s = 0; s < off[a]; ++s)
                q[a] = std::nextafter(q[a], std::numeric_limits<double>::infinity());
            p.push_back(q);
          }
      std::sort(p.begin(), p.end());
      p.erase(std::unique(p.begin(), p.end()), p.end());
      r << "kettner sphere=" << m << " + adjacent-doubles grid " << k << "^3";
      break;
    }
    default:
      break;
  }
  recipe = r.str();
  return p;
}

/// Lazy shrink sequence: remove chunks of size n/2, n/4, …, 1 at chunk-aligned starts.
class RemovalSeq {
 public:
  explicit RemovalSeq(std::shared_ptr<const Cloud> c) : c_(std::move(c)), n_(c_->size()), chunk_(n_ / 2) {}

  rc::Maybe<Cloud> operator()() {
    while (chunk_ > 0) {
      const std::size_t start = start_;
      const std::size_t len = std::min(chunk_, n_ - start);
      start_ += chunk_;
      if (start_ >= n_) {
        start_ = 0;
        chunk_ /= 2;
      }
      if (n_ - len < 5) continue;
      Cloud out;
      out.seed = c_->seed;
      out.recipe = c_->recipe;
      if (out.recipe.find(" [shrunk]") == std::string::npos) out.recipe += " [shrunk]";
      out.points.xyz.reserve(3 * (n_ - len));
      out.points.xyz.insert(out.points.xyz.end(), c_->points.xyz.begin(), c_->points.xyz.begin() + 3 * start);
      out.points.xyz.insert(out.points.xyz.end(), c_->points.xyz.begin() + 3 * (start + len),
                            c_->points.xyz.end());
      if (!acceptable(out.points)) continue;
      return out;
    }
    return rc::Nothing;
  }

 private:
  std::shared_ptr<const Cloud> c_;
  std::size_t n_;
  std::size_t chunk_;
  std::size_t start_ = 0;
};

inline rc::Seq<Cloud> removal_shrinks(const Cloud& c) {
  return rc::Seq<Cloud>(RemovalSeq(std::make_shared<const Cloud>(c)));
}

}  // namespace generators_detail

/// Builds one cloud of family `kind` with about `target` points (≥ 5) from `seed`, applying each
/// allowed transform with some probability. Never all coplanar: if a random subset or a transform
/// made it so (or collapsed it), the untransformed full family is returned, and if even that has no
/// 3D triangulation (cannot happen for these families) a uniform point is added until it has one.
inline Cloud make_cloud(Kind kind, std::uint64_t seed, std::size_t target, const Transforms& allowed = {}) {
  using namespace generators_detail;
  triangulation::SplitMix64 rng(seed);
  target = std::max<std::size_t>(target, 5);
  std::string recipe;
  const bool exact = std::find(std::begin(exact_kinds), std::end(exact_kinds), kind) != std::end(exact_kinds);
  Points p =
      exact ? make_exact_family(kind, target, rng, recipe) : make_near_family(kind, target, rng, recipe);
  const Points full = p;
  std::ostringstream r;
  r << recipe;
  // Subset down towards the target (keeps the degeneracy: removal only).
  if (p.size() > target) {
    p = random_subset(p, double(target) / double(p.size()), 5, rng);
    r << " subset=" << p.size();
  }
  auto unit = [](triangulation::SplitMix64& r) { return r.uniform(); };
  if (allowed.mix_uniform && unit(rng) < 0.25) {
    // Uniform points in the bounding box, on a 2^-20 lattice of its extent so that a later exact
    // translation of the integer families stays exact.
    const double e = std::max(1.0, extent(p));
    const double q = std::ldexp(1.0, std::ilogb(e) - 20);
    const std::size_t m = 1 + p.size() / (4 + rng() % 8);
    for (std::size_t i = 0; i < m; ++i) {
      Point x;
      for (double& c : x) c = std::round((2 * unit(rng) - 1) * e / q) * q;
      p.push_back(x);
    }
    triangulation::shuffle(std::span(p), rng);
    r << " +uniform=" << m;
  }
  if (allowed.perturb && unit(rng) < 0.2) {
    // A few coordinates moved by 1..4 ulps: exactly degenerate becomes near-degenerate.
    const std::size_t m = 1 + rng() % std::max<std::size_t>(1, p.size() / 4);
    for (std::size_t i = 0; i < m; ++i) {
      double& c = p[rng() % p.size()][rng() % 3];
      // Zero stays zero: its ulp neighbours are subnormal, and subnormal products underflow, which
      // breaks the predicates' documented precondition (sign.hpp) rather than testing them.
      if (std::abs(c) < 0x1p-900) continue;
      const int ulps = 1 + int(rng() % 4);
      for (int u = 0; u < ulps; ++u) c = std::nextafter(c, (rng() & 1) ? 1e308 : -1e308);
    }
    r << " perturbed=" << m;
  }
  if (allowed.scale && unit(rng) < 0.3) {
    const int k = int(rng() % 81) - 40;
    for (auto& x : p)
      for (double& c : x) c = std::ldexp(c, k);
    r << " scale=2^" << k;
  }
  if (allowed.translate && unit(rng) < 0.3) {
    const double e = extent(p);
    const bool integral = std::all_of(p.begin(), p.end(), [](const Point& x) {
      return std::all_of(x.begin(), x.end(), [](double c) { return c == std::floor(c); });
    });
    double o[3];
    if (integral) {
      for (double& c : o) c = exact_integer_offset(e, rng);
    } else {
      // Inexact coordinates: an offset of 2^j·m rounds them to what they become at that magnitude.
      // Keep ~30 bits of the set's extent so it is still near-degenerate, not collapsed.
      const int je = std::ilogb(std::max(e, 1e-300)) + 30;
      for (double& c : o)
        c = std::ldexp(double(1 + rng() % 7), std::clamp(je, 17, 50)) * ((rng() & 1) ? 1 : -1);
    }
    for (auto& x : p)
      for (int a = 0; a < 3; ++a) x[a] += o[a];
    r << std::setprecision(17) << " translate=(" << o[0] << "," << o[1] << "," << o[2] << ")"
      << (integral ? " exact" : " rounding");
  }
  Cloud c;
  c.seed = seed;
  c.recipe = r.str();
  c.points = to_point_set(p);
  if (!acceptable(c.points)) {
    c.points = to_point_set(full);
    c.recipe = recipe + " (transform undone: it left no 3D triangulation)";
  }
  triangulation::SplitMix64 fix(seed ^ 0x5bd1e995u);
  while (!acceptable(c.points)) {
    c.points.push_back(unit(fix), unit(fix), unit(fix));
    c.recipe += " +fix";
  }
  return c;
}

/// RapidCheck generator over the given families: size 0..100 maps to 5..max_points points
/// (quadratically, so most cases stay small and fast). Shrinks by removing points only.
/// `min_points` raises the smallest wished size (shrinking may still go below it).
template <std::size_t N>
rc::Gen<Cloud> gen_cloud(const Kind (&kinds)[N], std::size_t max_points = 3000, Transforms allowed = {},
                         std::size_t min_points = 5) {
  std::vector<Kind> ks(kinds, kinds + N);
  min_points = std::clamp<std::size_t>(min_points, 5, max_points);
  return rc::Gen<Cloud>([ks, max_points, allowed, min_points](const rc::Random& random, int size) {
    rc::Random rnd(random);
    const std::uint64_t seed = rnd.next();
    const std::uint64_t pick = rnd.next();
    const double t = std::clamp(double(size) / 100.0, 0.0, 1.0);
    const std::size_t hi = min_points + static_cast<std::size_t>(t * t * double(max_points - min_points));
    const std::size_t target = min_points + static_cast<std::size_t>(rnd.next() % (hi - min_points + 1));
    Cloud c = make_cloud(ks[pick % ks.size()], seed, target, allowed);
    return rc::shrinkable::shrinkRecur(std::move(c), &generators_detail::removal_shrinks);
  });
}

inline rc::Gen<Cloud> gen_exact_cloud(std::size_t max_points = 3000) {
  return gen_cloud(exact_kinds, max_points);
}
inline rc::Gen<Cloud> gen_near_degenerate_cloud(std::size_t max_points = 3000) {
  return gen_cloud(near_degenerate_kinds, max_points);
}
inline rc::Gen<Cloud> gen_any_cloud(std::size_t max_points = 3000) {
  return gen_cloud(all_kinds, max_points);
}

}  // namespace molar::experiments
