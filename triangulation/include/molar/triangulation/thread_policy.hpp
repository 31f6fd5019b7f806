#pragma once
/// \file thread_policy.hpp
/// How many insertion threads to use when the user did not say (`molar delaunay` without
/// `--threads`). The parallel insertion (watson.hpp, "Parallel insertion") cuts space into slabs and
/// rolls back every insertion whose cavity reaches a tetrahedron with a vertex in another slab, so
/// it pays only when tetrahedra are small against a slab; its rounds skip axes whose cuts cross too
/// many tetrahedra and stop when one thread would be faster (session 12), so most inputs lose
/// nothing on every core. One kind of input is still cut too thin: slabs only a few point spacings
/// thick (a thin column cut lengthwise), detected by the mean spacing (bounding-box volume /
/// points)^(1/3) against the thinnest slab (the bounding box's shortest side / threads), which the
/// rounds cut along every axis in turn. Measured at 2 cores (1M points, 2 threads against 1,
/// session 16): uniform 1.7x, grid 1.7x, integer rings 1.76x (spacing 0.24 of the thinnest slab;
/// 1.6x at 300k, the same wall time at 100k), stacked contours 1.45x, a sphere 1.02x (the rounds
/// stop early: the same CPU time as one thread). Points on a convex surface used to get one thread
/// (sphere 0.86x, contours 1.10x, rings 0.78x at session 8); they no longer lose.
/// Everything at or above `max_spacing_share` gets one thread, the rest all cores. The rule only
/// chooses a count: `--threads N` is always N.
#include <cstddef>
#include <string>

#include "molar/triangulation/mesh_data.hpp"

namespace molar::triangulation {

struct ThreadChoice {
  unsigned threads = 1;
  double spacing_share = 0;  ///< mean point spacing / thinnest slab at `cores` threads
  std::string reason;        ///< one line for a person (--stats, the summary)
};

/// The policy's limit: a mean spacing at or above `max_spacing_share` of the thinnest slab (a slab
/// under two spacings thick) inserts on one thread. Rings at 2 cores, 0.24, gain; nothing thinner
/// was measured to gain.
inline constexpr double max_spacing_share = 0.5;

/// The thread count for inserting `points` on a machine with `cores` cores (0 = as many as
/// std::thread::hardware_concurrency reports). Deterministic. Cost: one pass over the points (the
/// bounding box).
ThreadChoice choose_insertion_threads(const PointSet& points, unsigned cores = 0);

}  // namespace molar::triangulation
