#pragma once
/// \file mesh_flips.hpp
/// Breaking a valid triangulation on purpose, for the checker's Delaunay tests: 2-3 and 3-2 flips
/// (which keep the mesh a valid triangulation of the same region but make faces non-Delaunay),
/// orientation-keeping relabellings that move a face to any local index, and a brute-force count
/// of the non-Delaunay interior faces that shares no code with the checker: its own face map
/// (std::map on sorted triples) and the GMP backend (predicates/exact.hpp) for every sign.
#include <algorithm>
#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <utility>
#include <vector>

#include "molar/predicates/exact.hpp"
#include "molar/triangulation/mesh_data.hpp"

namespace molar::test_support {

using triangulation::Index;
using triangulation::PointSet;
using triangulation::Tet;

/// Exact orientation of (a, b, c, d) by GMP: +1, 0, −1.
inline int orient(const PointSet& p, Index a, Index b, Index c, Index d) {
  return predicates::to_int(predicates::Exact::orient3d(p[a], p[b], p[c], p[d]));
}

/// The tetrahedron with its first two vertices swapped if it is negatively oriented.
inline Tet oriented(const PointSet& p, Tet t) {
  if (orient(p, t[0], t[1], t[2], t[3]) < 0) std::swap(t[0], t[1]);
  return t;
}

/// The 12 even permutations of four positions: applied to a tetrahedron they keep its orientation,
/// and together they put any of its vertices at any index 0–3.
inline std::vector<std::array<int, 4>> even_permutations() {
  std::vector<std::array<int, 4>> out;
  std::array<int, 4> p{0, 1, 2, 3};
  do {
    int inversions = 0;
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) inversions += p[i] > p[j];
    if (inversions % 2 == 0) out.push_back(p);
  } while (std::next_permutation(p.begin(), p.end()));
  return out;
}

inline Tet permuted(const Tet& t, const std::array<int, 4>& perm) {
  return {t[perm[0]], t[perm[1]], t[perm[2]], t[perm[3]]};
}

/// `t` relabelled by an even permutation so that vertex `v` (one of its vertices) sits at index k:
/// the face opposite v becomes local face k, and the orientation is unchanged.
inline Tet with_vertex_at(const Tet& t, Index v, int k) {
  for (const auto& perm : even_permutations()) {
    const Tet u = permuted(t, perm);
    if (u[k] == v) return u;
  }
  return t;  // v is not a vertex of t
}

using FaceKey = std::array<Index, 3>;

inline FaceKey face_key(const Tet& t, int f) {
  FaceKey k{};
  int n = 0;
  for (int i = 0; i < 4; ++i)
    if (i != f) k[n++] = t[i];
  std::sort(k.begin(), k.end());
  return k;
}

/// Every face → the (tetrahedron, local face) slots that contain it.
inline std::map<FaceKey, std::vector<std::pair<std::size_t, int>>> face_map(const std::vector<Tet>& tets) {
  std::map<FaceKey, std::vector<std::pair<std::size_t, int>>> m;
  for (std::size_t t = 0; t < tets.size(); ++t)
    for (int f = 0; f < 4; ++f) m[face_key(tets[t], f)].emplace_back(t, f);
  return m;
}

struct BruteDelaunay {
  std::size_t interior_faces = 0;      ///< faces in exactly two tetrahedra
  std::size_t non_delaunay_faces = 0;  ///< of those, the ones whose far apex is strictly inside
  bool symmetric = true;               ///< the in-sphere sign was the same seen from both sides
};

/// For every face shared by two positively oriented tetrahedra: is the apex of the second strictly
/// inside the circumsphere of the first (GMP in-sphere)? Also evaluated the other way round; for a
/// valid pair the two answers agree (both lifted tetrahedra lie on one side of the other's plane).
inline BruteDelaunay brute_force_delaunay(const PointSet& p, const std::vector<Tet>& tets) {
  BruteDelaunay r;
  const auto inside = [&p](const Tet& t, Index e) {
    return predicates::Exact::insphere(p[t[0]], p[t[1]], p[t[2]], p[t[3]], p[e]) ==
           predicates::Sign::positive;
  };
  for (const auto& [key, slots] : face_map(tets)) {
    if (slots.size() != 2) continue;
    ++r.interior_faces;
    const auto [t1, f1] = slots[0];
    const auto [t2, f2] = slots[1];
    const bool a = inside(tets[t1], tets[t2][f2]), b = inside(tets[t2], tets[t1][f1]);
    r.non_delaunay_faces += a;
    r.symmetric = r.symmetric && a == b;
  }
  return r;
}

/// Whether the segment d–e crosses the triangle (a, b, c) in its relative interior, with d and e
/// strictly on either side of its plane: then {abcd, abce} and {abde, bcde, cade} are the two
/// triangulations of the same convex bipyramid, and a flip between them keeps a valid mesh valid.
inline bool crosses_inside(const PointSet& p, Index a, Index b, Index c, Index d, Index e) {
  const int s1 = orient(p, a, b, d, e), s2 = orient(p, b, c, d, e), s3 = orient(p, c, a, d, e);
  const int sd = orient(p, a, b, c, d), se = orient(p, a, b, c, e);
  return s1 != 0 && s1 == s2 && s2 == s3 && sd != 0 && sd == -se;
}

/// A flip's new tetrahedra, positively oriented, appended at the end of the mesh.
struct Flip {
  std::size_t first_new = 0;  ///< index of the first new tetrahedron
  Index a, b, c, d, e;        ///< the bipyramid: triangle abc, apexes d and e
};

/// 2-3 flip of the interior face shared by tetrahedra t1 and t2 ({abcd, abce} → {abde, bcde, cade}),
/// if the bipyramid is convex there; the two old tetrahedra are removed.
inline std::optional<Flip> flip23(const PointSet& p, std::vector<Tet>& tets, std::size_t t1, int f1,
                                  std::size_t t2, int f2) {
  const FaceKey k = face_key(tets[t1], f1);
  const Index d = tets[t1][f1], e = tets[t2][f2];
  if (!crosses_inside(p, k[0], k[1], k[2], d, e)) return std::nullopt;
  for (std::size_t t : {std::max(t1, t2), std::min(t1, t2)})
    tets.erase(tets.begin() + static_cast<std::ptrdiff_t>(t));
  Flip flip{tets.size(), k[0], k[1], k[2], d, e};
  tets.push_back(oriented(p, {k[0], k[1], d, e}));
  tets.push_back(oriented(p, {k[1], k[2], d, e}));
  tets.push_back(oriented(p, {k[2], k[0], d, e}));
  return flip;
}

/// 3-2 flip of the edge (d, e) if exactly three tetrahedra surround it, closing a ring around it
/// ({abde, bcde, cade} → {abcd, abce}), and the edge crosses the triangle of its link.
inline std::optional<Flip> flip32(const PointSet& p, std::vector<Tet>& tets, Index d, Index e) {
  std::vector<std::size_t> ring;
  std::set<Index> link;
  for (std::size_t t = 0; t < tets.size(); ++t) {
    const Tet& v = tets[t];
    if (std::find(v.begin(), v.end(), d) == v.end() || std::find(v.begin(), v.end(), e) == v.end()) continue;
    ring.push_back(t);
    for (Index u : v)
      if (u != d && u != e) link.insert(u);
  }
  if (ring.size() != 3 || link.size() != 3) return std::nullopt;  // not a closed ring of three
  const Index a = *link.begin(), b = *std::next(link.begin()), c = *link.rbegin();
  if (!crosses_inside(p, a, b, c, d, e)) return std::nullopt;
  std::sort(ring.rbegin(), ring.rend());
  for (std::size_t t : ring) tets.erase(tets.begin() + static_cast<std::ptrdiff_t>(t));
  Flip flip{tets.size(), a, b, c, d, e};
  tets.push_back(oriented(p, {a, b, c, d}));
  tets.push_back(oriented(p, {a, b, c, e}));
  return flip;
}

/// Every edge of the mesh, each once (ascending endpoints).
inline std::vector<std::pair<Index, Index>> edges_of(const std::vector<Tet>& tets) {
  std::set<std::pair<Index, Index>> s;
  for (const Tet& t : tets)
    for (int i = 0; i < 4; ++i)
      for (int j = i + 1; j < 4; ++j) s.emplace(std::min(t[i], t[j]), std::max(t[i], t[j]));
  return {s.begin(), s.end()};
}

}  // namespace molar::test_support
