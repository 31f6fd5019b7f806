#pragma once
/// \file families.hpp
/// Point-set families for Delaunay runs, shared by tests, benchmarks, the demo and experiments.
/// Exactly degenerate families use small integers, so every coordinate difference and product is
/// exact in double; near-degenerate families are computed with sqrt/cos/sin and are therefore only
/// approximately cospherical — those are what break floating-point code.
#include <cstdint>
#include <string>
#include <vector>

#include "molar/triangulation/mesh_data.hpp"
#include "molar/triangulation/random.hpp"

namespace molar::experiments {

using triangulation::PointSet;

/// The families' generator: molar's one splitmix64 (random.hpp), its seed spread so that small seeds
/// 1, 2, 3 start far apart in the stream.
class Random : public triangulation::SplitMix64 {
 public:
  explicit Random(std::uint64_t seed) : SplitMix64(seed * 0x9E3779B97F4A7C15ull + 0x632BE59BD9B4E019ull) {}
};

/// n points uniform in the unit cube.
PointSet uniform_cube(std::size_t n, std::uint64_t seed);
/// k×k×k integer grid (every unit cell cospherical).
PointSet grid(int k);
/// n random directions normalised onto the unit sphere (near-cospherical).
PointSet random_sphere(std::size_t n, std::uint64_t seed);
/// All integer points with x²+y²+z² = r2 (exactly cospherical).
PointSet lattice_sphere(long r2);
/// `rings` parallel planes z = 0..rings−1 (scaled by `spacing`), each holding the integer points of
/// x²+y² = r2 (exactly cocircular); if `vary` the radius² changes per ring (from a list of values
/// with many representations).
PointSet integer_rings(int rings, long r2, bool vary = false);
/// Stacked contours computed with cos/sin: `slices` planes, `per_slice` points each on an ellipse
/// with semi-axes (a, b) varying with height — the shape of a tooth's slice contours.
PointSet stacked_contours(std::size_t slices, std::size_t per_slice, double a = 5.5, double b = 5.0,
                          double spacing = 1.0);
/// The 8 vertices of a cube and the 6 of an octahedron (all cospherical), scaled by s.
PointSet cube_vertices(double s = 1.0);
PointSet octahedron_vertices(double s = 1.0);
/// `base` with exact duplicates of every `every`-th point appended.
PointSet with_duplicates(const PointSet& base, std::size_t every);
/// `base` translated by the exactly representable offset (dx, dy, dz).
PointSet translated(const PointSet& base, double dx, double dy, double dz);

/// The one vocabulary of point families: the command line (`--family`), the bench (`--families`), the
/// property generators (generators.hpp names its kinds the same where they coincide) and experiment
/// configs use these names.
struct FamilyInfo {
  const char* name;
  const char* description;
};
inline constexpr FamilyInfo family_table[] = {
    {"uniform", "n points uniform in the unit cube"},
    {"grid", "k×k×k integer grid, k = round(cbrt n): every unit cell cospherical"},
    {"sphere", "n random directions normalised onto the unit sphere (near-cospherical)"},
    {"lattice-sphere", "all integer points with x²+y²+z² = n (exactly cospherical)"},
    {"rings", "n/12 stacked planes of exactly cocircular integer points"},
    {"contours", "stacked cos/sin ellipses, the shape of a tooth's slice contours"},
};
std::vector<std::string> family_names();

/// A family by name with a size parameter (family_table). `n` is the point count (grid: k = cbrt).
/// Throws std::invalid_argument for an unknown name.
PointSet family(const std::string& name, std::size_t n, std::uint64_t seed);

}  // namespace molar::experiments
