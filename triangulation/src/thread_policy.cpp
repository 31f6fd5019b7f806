#include "molar/triangulation/thread_policy.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/convex_hull_3.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <thread>
#include <vector>

#include "molar/triangulation/bounding_box.hpp"
#include "molar/triangulation/random.hpp"

namespace molar::triangulation {

ThreadChoice choose_insertion_threads(const PointSet& points, unsigned cores) {
  ThreadChoice c;
  if (cores == 0) cores = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t n = points.size();
  char line[200];
  if (cores == 1 || n < 4) {
    c.reason = cores == 1 ? "one core" : "fewer than 4 points";
    return c;
  }
  // The sample: distinct indices drawn with a fixed seed (the input's own order may be a lattice's).
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  std::vector<K::Point_3> sample;
  if (n <= hull_sample_size) {
    for (std::size_t i = 0; i < n; ++i) sample.emplace_back(points[i][0], points[i][1], points[i][2]);
  } else {
    SplitMix64 rng(0x5EED);
    std::vector<std::size_t> pick(hull_sample_size);
    for (std::size_t& i : pick) i = static_cast<std::size_t>(rng.below(n));
    std::sort(pick.begin(), pick.end());
    pick.erase(std::unique(pick.begin(), pick.end()), pick.end());
    for (std::size_t i : pick) sample.emplace_back(points[i][0], points[i][1], points[i][2]);
  }
  std::vector<K::Point_3> extreme;
  CGAL::extreme_points_3(sample, std::back_inserter(extreme));
  c.hull_share = double(extreme.size()) / double(sample.size());

  const BoundingBox box = BoundingBox::of(points.xyz);
  const double volume = box.side(0) * box.side(1) * box.side(2);
  const double thinnest = std::min({box.side(0), box.side(1), box.side(2)}) / double(cores);
  c.spacing_share = volume > 0 && thinnest > 0 ? std::cbrt(volume / double(n)) / thinnest : 1.0 / 0.0;

  if (c.hull_share >= max_hull_share) {
    std::snprintf(line, sizeof line, "1 thread: %.0f%% of a %zu-point sample on its convex hull (>= %.0f%%)",
                  100 * c.hull_share, sample.size(), 100 * max_hull_share);
  } else if (c.spacing_share >= max_spacing_share) {
    std::snprintf(line, sizeof line,
                  "1 thread: the point spacing is %.2f of the thinnest slab at %u threads (>= %.2f)",
                  c.spacing_share, cores, max_spacing_share);
  } else {
    c.threads = cores;
    std::snprintf(line, sizeof line,
                  "%u threads: %.1f%% of a %zu-point sample on its hull, spacing %.3f of the thinnest slab",
                  cores, 100 * c.hull_share, sample.size(), c.spacing_share);
  }
  c.reason = line;
  return c;
}

}  // namespace molar::triangulation
