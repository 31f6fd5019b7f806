// The checker's Delaunay and structure counts against a brute force on meshes broken by random
// flips: the Delaunay triangulation of an adversarial cloud (CGAL), then random 2-3 and 3-2 flips of
// convex bipyramids (each keeps a valid triangulation of the same hull, but may make faces
// non-Delaunay), then random orientation-keeping relabellings of every tetrahedron and a shuffle of
// the array. The brute force (tests/support/mesh_flips.hpp) rebuilds its own face map and takes
// every in-sphere sign from the GMP backend; the checker uses its own adjacency and CGAL. A checker
// that skips the in-sphere test for some local face index, or for faces seen from one side, or
// counts a cospherical (zero) sign as non-Delaunay, disagrees on some mesh.
#include <algorithm>
#include <random>

#include "check_counts.hpp"
#include "delaunay_support.hpp"
#include "mesh_flips.hpp"

namespace {

using namespace molar;
using namespace molar::test_support;
namespace xp = molar::experiments;

MOLAR_PROP(CheckerFlips, CountsMatchBruteForce, 60, 100, ()) {
  const Cloud c = *xp::gen_any_cloud(400);
  const auto flips = *rc::gen::inRange(0, 12);
  const auto seed = *rc::gen::arbitrary<std::uint64_t>();
  recorded(c, [&] {
    std::vector<Tet> tets = cgal_delaunay(c.points);
    RC_PRE(!tets.empty());  // all coplanar: nothing to flip
    for (Tet& t : tets) t = oriented(c.points, t);
    std::mt19937_64 rng(seed);
    int done = 0;
    for (int attempt = 0; done < flips && attempt < 20 * flips; ++attempt) {
      if (rng() % 2 == 0) {
        const auto faces = face_map(tets);
        auto it = faces.begin();
        std::advance(it, static_cast<std::ptrdiff_t>(rng() % faces.size()));
        if (it->second.size() != 2) continue;
        const auto [t1, f1] = it->second[0];
        const auto [t2, f2] = it->second[1];
        done += flip23(c.points, tets, t1, f1, t2, f2).has_value();
      } else {
        const auto edges = edges_of(tets);
        const auto [d, e] = edges[rng() % edges.size()];
        done += flip32(c.points, tets, d, e).has_value();
      }
    }
    const auto perms = even_permutations();
    for (Tet& t : tets) t = permuted(t, perms[rng() % perms.size()]);
    std::shuffle(tets.begin(), tets.end(), rng);
    RC_TAG(done == 0 ? "unflipped" : "flipped");

    const BruteDelaunay brute = brute_force_delaunay(c.points, tets);
    RC_ASSERT(brute.symmetric);
    const triangulation::CheckReport r = check_mesh_one_and_two_threads(c.points, tets);
    RC_ASSERT(r.counts.interior_faces == brute.interior_faces);
    RC_ASSERT(r.counts.non_delaunay_faces == brute.non_delaunay_faces);
    // Flips of convex bipyramids keep the mesh a valid triangulation of the same hull.
    RC_ASSERT(r.counts.flat == 0u);
    RC_ASSERT(r.counts.inverted == 0u);
    RC_ASSERT(r.counts.overlapping == 0u);
    RC_ASSERT(r.counts.overshared_faces == 0u);
    RC_ASSERT(r.counts.missing_points == 0u);
    RC_ASSERT(r.counts.winding_errors == 0u);
    RC_ASSERT(r.outcome == (brute.non_delaunay_faces == 0 ? triangulation::Outcome::valid_delaunay
                                                          : triangulation::Outcome::valid_not_delaunay));
  });
}

}  // namespace
