#include "molar/experiments/predicate_inputs.hpp"

#include <cmath>
#include <limits>

#include "molar/experiments/families.hpp"

namespace molar::experiments {
namespace {

using predicates::Predicate;

double uniform(triangulation::SplitMix64& rng, double lo, double hi) {
  return lo + (hi - lo) * rng.uniform();
}
std::int64_t integer(triangulation::SplitMix64& rng, std::int64_t lo, std::int64_t hi) {
  return lo + static_cast<std::int64_t>(rng.below(static_cast<std::uint64_t>(hi - lo) + 1));
}

/// k distinct indices in [0, n).
void distinct(triangulation::SplitMix64& rng, int n, int k, int* out) {
  for (int i = 0; i < k; ++i) {
    bool again = true;
    while (again) {
      out[i] = static_cast<int>(integer(rng, 0, n - 1));
      again = false;
      for (int j = 0; j < i; ++j) again = again || out[j] == out[i];
    }
  }
}

// Radii² with many lattice points (products of primes ≡ 1 mod 4 for circles; for spheres any n
// not of the form 4^a(8b+7) has points, and these have hundreds).
constexpr std::int64_t circle_n = 5525;  // 5²·13·17: 48 lattice points
constexpr std::int64_t sphere_n = 2310;  // 2·3·5·7·11

const std::vector<double>& cached_circle() {
  static const std::vector<double> pts = lattice_circle(circle_n);
  return pts;
}
const std::vector<double>& cached_sphere() {
  static const std::vector<double> pts = lattice_sphere(sphere_n).xyz;
  return pts;
}

void nudge_all(double* x, int n, triangulation::SplitMix64& rng) {
  for (int i = 0; i < n; ++i) x[i] = nudge(x[i], static_cast<int>(integer(rng, -4, 4)));
}

void near_degenerate(Predicate p, triangulation::SplitMix64& rng, double* out) {
  switch (p) {
    case Predicate::orient2d: {  // c on the line through a, b (up to rounding)
      for (int i = 0; i < 4; ++i) out[i] = uniform(rng, -1, 1);
      const double t = uniform(rng, -2, 2);
      out[4] = out[0] + t * (out[2] - out[0]);
      out[5] = out[1] + t * (out[3] - out[1]);
      break;
    }
    case Predicate::incircle: {  // four points on one circle
      const double cx = uniform(rng, -1, 1), cy = uniform(rng, -1, 1), r = uniform(rng, 0.1, 1);
      for (int k = 0; k < 4; ++k) {
        const double t = uniform(rng, 0, 2 * M_PI);
        out[2 * k] = cx + r * std::cos(t);
        out[2 * k + 1] = cy + r * std::sin(t);
      }
      break;
    }
    case Predicate::orient3d: {  // d in the plane of a, b, c
      for (int i = 0; i < 9; ++i) out[i] = uniform(rng, -1, 1);
      const double s = uniform(rng, -1, 1), t = uniform(rng, -1, 1);
      for (int c = 0; c < 3; ++c) out[9 + c] = out[c] + s * (out[3 + c] - out[c]) + t * (out[6 + c] - out[c]);
      break;
    }
    case Predicate::insphere: {  // five points on one sphere
      const double cx = uniform(rng, -1, 1), cy = uniform(rng, -1, 1), cz = uniform(rng, -1, 1);
      const double r = uniform(rng, 0.1, 1);
      for (int k = 0; k < 5; ++k) {
        double v[3] = {rng.normal(), rng.normal(), rng.normal()};
        const double len = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
        out[3 * k] = cx + r * v[0] / len;
        out[3 * k + 1] = cy + r * v[1] / len;
        out[3 * k + 2] = cz + r * v[2] / len;
      }
      break;
    }
  }
  nudge_all(out, doubles_per_call(p), rng);
}

void degenerate(Predicate p, triangulation::SplitMix64& rng, double* out) {
  switch (p) {
    case Predicate::orient2d: {  // a + k·v for integer a, v, k
      const std::int64_t ax = integer(rng, -1000, 1000), ay = integer(rng, -1000, 1000);
      const std::int64_t vx = integer(rng, -50, 50), vy = integer(rng, -50, 50);
      for (int i = 0; i < 3; ++i) {
        const std::int64_t k = integer(rng, -20, 20);
        out[2 * i] = static_cast<double>(ax + k * vx);
        out[2 * i + 1] = static_cast<double>(ay + k * vy);
      }
      break;
    }
    case Predicate::incircle: {  // lattice points of x² + y² = 5525 around an integer centre
      const auto& pts = cached_circle();
      int idx[4];
      distinct(rng, static_cast<int>(pts.size() / 2), 4, idx);
      const double cx = static_cast<double>(integer(rng, -1000, 1000));
      const double cy = static_cast<double>(integer(rng, -1000, 1000));
      for (int k = 0; k < 4; ++k) {
        out[2 * k] = cx + pts[2 * idx[k]];
        out[2 * k + 1] = cy + pts[2 * idx[k] + 1];
      }
      break;
    }
    case Predicate::orient3d: {  // a + i·u + j·v for integer a, u, v, i, j
      std::int64_t a[3], u[3], v[3];
      for (int c = 0; c < 3; ++c) {
        a[c] = integer(rng, -1000, 1000);
        u[c] = integer(rng, -50, 50);
        v[c] = integer(rng, -50, 50);
      }
      for (int k = 0; k < 4; ++k) {
        const std::int64_t i = integer(rng, -20, 20), j = integer(rng, -20, 20);
        for (int c = 0; c < 3; ++c) out[3 * k + c] = static_cast<double>(a[c] + i * u[c] + j * v[c]);
      }
      break;
    }
    case Predicate::insphere: {  // lattice points of x² + y² + z² = 2310 around an integer centre
      const auto& pts = cached_sphere();
      int idx[5];
      distinct(rng, static_cast<int>(pts.size() / 3), 5, idx);
      double c[3];
      for (double& x : c) x = static_cast<double>(integer(rng, -1000, 1000));
      for (int k = 0; k < 5; ++k)
        for (int d = 0; d < 3; ++d) out[3 * k + d] = c[d] + pts[3 * idx[k] + d];
      break;
    }
  }
}

}  // namespace

std::string_view to_string(InputFamily f) noexcept {
  constexpr std::string_view names[] = {"uniform", "near-degenerate", "degenerate"};
  return names[static_cast<int>(f)];
}

double nudge(double x, int ulps) noexcept {
  const double towards =
      ulps > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  for (int k = 0; k < (ulps > 0 ? ulps : -ulps); ++k) x = std::nextafter(x, towards);
  return x;
}

std::vector<double> lattice_circle(std::int64_t n) {
  std::vector<double> pts;
  const auto r = static_cast<std::int64_t>(std::sqrt(static_cast<double>(n))) + 1;
  for (std::int64_t x = -r; x <= r; ++x)
    for (std::int64_t y = -r; y <= r; ++y)
      if (x * x + y * y == n) {
        pts.push_back(static_cast<double>(x));
        pts.push_back(static_cast<double>(y));
      }
  return pts;
}

void make_call(Predicate p, InputFamily f, triangulation::SplitMix64& rng, double* out) {
  switch (f) {
    case InputFamily::uniform:
      for (int i = 0; i < doubles_per_call(p); ++i) out[i] = uniform(rng, -1, 1);
      break;
    case InputFamily::near_degenerate:
      near_degenerate(p, rng, out);
      break;
    case InputFamily::degenerate:
      degenerate(p, rng, out);
      break;
  }
}

std::vector<double> make_calls(Predicate p, InputFamily f, std::size_t count, std::uint64_t seed) {
  triangulation::SplitMix64 rng(seed);
  std::vector<double> v(count * static_cast<std::size_t>(doubles_per_call(p)));
  for (std::size_t i = 0; i < count; ++i) make_call(p, f, rng, v.data() + i * doubles_per_call(p));
  return v;
}

}  // namespace molar::experiments
