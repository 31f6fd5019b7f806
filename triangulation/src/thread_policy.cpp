#include "molar/triangulation/thread_policy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <thread>

#include "molar/triangulation/bounding_box.hpp"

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
  const BoundingBox box = BoundingBox::of(points.xyz);
  const double volume = box.side(0) * box.side(1) * box.side(2);
  const double thinnest = std::min({box.side(0), box.side(1), box.side(2)}) / double(cores);
  // A flat or degenerate box (volume 0) has no slab to speak of: one thread.
  c.spacing_share = volume > 0 && thinnest > 0 ? std::cbrt(volume / double(n)) / thinnest : 1.0 / 0.0;
  if (c.spacing_share >= max_spacing_share) {
    std::snprintf(line, sizeof line,
                  "1 thread: the point spacing is %.2f of the thinnest slab at %u threads (>= %.2f)",
                  c.spacing_share, cores, max_spacing_share);
  } else {
    c.threads = cores;
    std::snprintf(line, sizeof line, "%u threads: the point spacing is %.3f of the thinnest slab", cores,
                  c.spacing_share);
  }
  c.reason = line;
  return c;
}

}  // namespace molar::triangulation
