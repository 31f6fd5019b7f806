#pragma once
/// \file thread_policy.hpp
/// How many insertion threads to use when the user did not say (`molar delaunay` without
/// `--threads`). The parallel insertion (watson.hpp, "Parallel insertion") cuts space into slabs and
/// rolls back every insertion whose cavity reaches a tetrahedron with a vertex in another slab, so
/// it pays only when tetrahedra are small against a slab. Two inputs break that, and both were
/// slower with 2 threads than with 1 at 1M points (sphere 0.86x, integer rings 0.78x):
/// - points on a convex surface (sphere, stacked convex contours): the tetrahedra span the interior,
///   so a cut crosses a share of them that does not shrink as the points grow. Detected by the
///   share of a random sample of the points that are extreme points (vertices of the sample's
///   convex hull, exact predicates): about 3% for 4096 points filling a volume (uniform, grid,
///   rings), 100% on a convex surface;
/// - slabs only a few point spacings thick (a thin column cut lengthwise: rings, 36 wide and 83333
///   tall): the mean spacing (bounding-box volume / points)^(1/3) against the thinnest slab (the
///   bounding box's shortest side / threads), which the rounds cut along every axis in turn.
/// Everything else gets all cores. The rule only chooses a count: `--threads N` is always N.
#include <cstddef>
#include <string>

#include "molar/triangulation/mesh_data.hpp"

namespace molar::triangulation {

struct ThreadChoice {
  unsigned threads = 1;
  double hull_share = 0;     ///< extreme points / sampled points
  double spacing_share = 0;  ///< mean point spacing / thinnest slab at `cores` threads
  std::string reason;        ///< one line for a person (--stats, the summary)
};

/// The policy's limits: a sample at or above `max_hull_share` on its hull, or a spacing at or above
/// `max_spacing_share` of the thinnest slab, inserts on one thread.
inline constexpr double max_hull_share = 0.5;
inline constexpr double max_spacing_share = 0.1;
inline constexpr std::size_t hull_sample_size = 4096;

/// The thread count for inserting `points` on a machine with `cores` cores (0 = as many as
/// std::thread::hardware_concurrency reports). Deterministic: the sample is drawn with a fixed seed.
/// Cost: one pass over the points (bounding box) and the extreme points of 4096 of them (about a
/// millisecond).
ThreadChoice choose_insertion_threads(const PointSet& points, unsigned cores = 0);

}  // namespace molar::triangulation
