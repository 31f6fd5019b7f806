// Sliver removal by 2-3, 3-2 and 4-4 flips (quality_flips.hpp).
#include "molar/tooth/quality_flips.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <tuple>

#include "molar/triangulation/clock.hpp"

namespace molar::tooth {

using triangulation::Index;
using triangulation::Tet;
using P3 = std::array<double, 3>;

namespace {
P3 sub(const P3& x, const P3& y) noexcept { return P3{x[0] - y[0], x[1] - y[1], x[2] - y[2]}; }
P3 cross(const P3& x, const P3& y) noexcept {
  return P3{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
}
double norm(const P3& x) noexcept { return std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); }
double dot(const P3& x, const P3& y) noexcept { return x[0] * y[0] + x[1] * y[1] + x[2] * y[2]; }
}  // namespace

double min_dihedral_sine(const P3& a, const P3& b, const P3& c, const P3& d) noexcept {
  // sin θ_e = 6V·|e| / (|n_f|·|n_g|)·(1/1) with n = twice-area normals of the two faces at edge e
  // and 6V = |det[b−a, c−a, d−a]|: (3V|e|)/(2 A_f A_g) written with |n| = 2A.
  const P3 ab = sub(b, a), ac = sub(c, a), ad = sub(d, a), bc = sub(c, b), bd = sub(d, b), cd = sub(d, c);
  const P3 n_abc = cross(ab, ac);
  const double six_v = std::abs(dot(n_abc, ad));
  // Face norms: opposite d (abc), opposite c (abd), opposite b (acd), opposite a (bcd).
  const double fd = norm(n_abc), fc = norm(cross(ab, ad)), fb = norm(cross(ac, ad)), fa = norm(cross(bc, bd));
  // Edge (x, y) joins the faces opposite the two other vertices.
  const double s[6] = {norm(ab) / (fc * fd), norm(ac) / (fb * fd), norm(ad) / (fb * fc),
                       norm(bc) / (fa * fd), norm(bd) / (fa * fc), norm(cd) / (fa * fb)};
  double m = std::numeric_limits<double>::infinity();
  for (double x : s) m = std::min(m, x);
  const double r = six_v * m;
  return std::isfinite(r) ? std::min(r, 1.0) : 0.0;
}

namespace {

constexpr Index none = std::numeric_limits<Index>::max();

struct FaceKey {
  Index a, b, c;
  bool operator==(const FaceKey&) const = default;
};
FaceKey face_key(Index x, Index y, Index z) {
  if (x > y) std::swap(x, y);
  if (y > z) std::swap(y, z);
  if (x > y) std::swap(x, y);
  return {x, y, z};
}

class Flipper {
 public:
  Flipper(const std::vector<P3>& points, std::vector<Tet>& tets, std::vector<int>& labels,
          const std::function<bool(const Tet&)>& admissible, const std::function<bool(int)>& mobile,
          const FlipOptions& options)
      : p_(points), tets_(tets), labels_(labels), admissible_(admissible), mobile_(mobile), opt_(options) {
    alive_.assign(tets_.size(), true);
    quality_.resize(tets_.size());
    for (std::size_t t = 0; t < tets_.size(); ++t) quality_[t] = sine(tets_[t]);
    // Face adjacency by sorting the faces once (then every update is local to a flip).
    std::vector<std::pair<FaceKey, Index>> faces;
    faces.reserve(4 * tets_.size());
    for (std::size_t t = 0; t < tets_.size(); ++t)
      for (int f = 0; f < 4; ++f) faces.emplace_back(face_of(tets_[t], f), static_cast<Index>(4 * t + f));
    std::sort(faces.begin(), faces.end(), [](const auto& x, const auto& y) {
      return std::tie(x.first.a, x.first.b, x.first.c, x.second) <
             std::tie(y.first.a, y.first.b, y.first.c, y.second);
    });
    nbr_.assign(4 * tets_.size(), none);
    for (std::size_t k = 0; k + 1 < faces.size(); ++k)
      if (faces[k].first == faces[k + 1].first) {
        nbr_[faces[k].second] = faces[k + 1].second / 4;
        nbr_[faces[k + 1].second] = faces[k].second / 4;
        ++k;
      }
  }

  FlipReport run() {
    triangulation::Stopwatch sw;
    FlipReport r;
    const double target = std::sin(opt_.target_degrees * std::numbers::pi / 180.0);
    r.min_sine_before = min_quality();
    r.below_target_before = count_below(target);
    touched_.assign(p_.size(), 0);
    for (std::size_t round = 0; round < opt_.max_rounds; ++round) {
      std::vector<Index> bad;
      for (std::size_t t = 0; t < tets_.size(); ++t)
        if (alive_[t] && quality_[t] < target && mobile_(labels_[t])) bad.push_back(static_cast<Index>(t));
      // Worst first: the flips that remove the flattest tetrahedra get the first choice.
      std::sort(bad.begin(), bad.end(), [&](Index x, Index y) {
        return quality_[x] != quality_[y] ? quality_[x] < quality_[y] : x < y;
      });
      std::size_t flips = 0;
      round_ = static_cast<std::uint32_t>(round);
      // After the first round, only tetrahedra with a vertex that a flip touched since this
      // tetrahedron's last try (in the previous round or earlier in this one) are tried again:
      // whether a flip removes t depends only on the tetrahedra that share an edge with t (the 2-3
      // partner shares a face, the rings share an edge), and a flip that changed any of them touched
      // both ends of that edge. Any other tetrahedron would fail again as it did, on the same mesh
      // around it, so skipping it changes nothing but the time.
      const auto touched_since_last_try = [&](Index t) {
        return std::any_of(tets_[t].begin(), tets_[t].end(), [&](Index v) { return touched_[v] >= round_; });
      };
      for (Index t : bad)
        if (alive_[t] && quality_[t] < target && (round == 0 || touched_since_last_try(t))) {
          std::size_t made = improve(t);
          if (!made && opt_.max_interface_move > 0) made = improve_across_interface(t);
          flips += made;
        }
      r.rounds = round + 1;
      if (flips == 0) break;
    }
    r.flips_23 = flips_23_;
    r.flips_32 = flips_32_;
    r.flips_44 = flips_44_;
    r.edge_removals = flips_edge_;
    r.interface_moves = interface_moves_;
    r.interface_moved_volume = moved_volume_;
    r.min_sine_after = min_quality();
    r.below_target_after = count_below(target);
    compact();
    r.seconds = sw.seconds();
    return r;
  }

 private:
  const std::vector<P3>& p_;
  std::vector<Tet>& tets_;
  std::vector<int>& labels_;
  const std::function<bool(const Tet&)>& admissible_;
  const std::function<bool(int)>& mobile_;
  FlipOptions opt_;
  std::vector<bool> alive_;
  std::vector<double> quality_;
  std::vector<std::uint32_t> touched_;  // per vertex: 1 + the last round in which a flip touched it (0: none)
  std::uint32_t round_ = 0;
  std::vector<Index> nbr_;  // 4 per tetrahedron: the tetrahedron across face f (opposite vertex f), or none
  std::size_t flips_23_ = 0, flips_32_ = 0, flips_44_ = 0, flips_edge_ = 0, interface_moves_ = 0;
  double moved_volume_ = 0.0;

  /// Whether a tetrahedron other than t around edge (i, j) of t has `label` (true also when the
  /// ring is open or longer than any mesh makes, to be safe).
  bool label_around_edge(Index t, Index i, Index j, int label) const {
    Index far = none;
    for (Index v : tets_[t])
      if (v != i && v != j) far = v;  // one of the two others: the ring is walked from its face
    Index cur = t;
    for (int guard = 0; guard < 256; ++guard) {
      const Index n = across(cur, i, j, far);
      if (n == none) return true;
      if (n == t) return false;
      if (labels_[n] == label) return true;
      Index next_far = none;
      for (Index v : tets_[n])
        if (v != i && v != j && v != far) next_far = v;
      cur = n;
      far = next_far;
    }
    return true;
  }

  /// t flat in an interface (two neighbours of its label, two of one other mobile label, thinner
  /// than max_interface_move): t takes the other label and the flips of that label are tried; the
  /// label is restored if none removes it.
  std::size_t improve_across_interface(Index t) {
    const int own = labels_[t];
    int other = own;
    int own_count = 0, other_count = 0;
    std::array<int, 2> own_faces{};
    for (int f = 0; f < 4; ++f) {
      const Index n = nbr_[4 * static_cast<std::size_t>(t) + static_cast<std::size_t>(f)];
      if (n == none) return 0;
      const int l = labels_[n];
      if (l == own) {
        if (own_count < 2) own_faces[static_cast<std::size_t>(own_count)] = f;
        ++own_count;
      } else if (other == own || l == other) {
        other = l;
        ++other_count;
      } else {
        return 0;  // three labels meet at t
      }
    }
    if (own_count != 2 || other_count != 2 || !mobile_(other)) return 0;
    if (opt_.may_change_sides && !opt_.may_change_sides(tets_[t])) return 0;
    const Tet& q = tets_[t];
    // The edge the two faces towards the own label share becomes an interface edge: the other label
    // must not be around it already, or its surface would meet itself there (non-manifold).
    Index e[2];
    for (int v = 0, k = 0; v < 4; ++v)
      if (v != own_faces[0] && v != own_faces[1]) e[k++] = q[v];
    if (label_around_edge(t, e[0], e[1], other)) return 0;
    const P3 ab = sub(p_[q[1]], p_[q[0]]), ac = sub(p_[q[2]], p_[q[0]]), ad = sub(p_[q[3]], p_[q[0]]);
    const P3 bc = sub(p_[q[2]], p_[q[1]]), bd = sub(p_[q[3]], p_[q[1]]);
    const double six_v = std::abs(dot(cross(ab, ac), ad));
    const double twice_area =
        std::max({norm(cross(ab, ac)), norm(cross(ab, ad)), norm(cross(ac, ad)), norm(cross(bc, bd))});
    if (!(twice_area > 0) || six_v / twice_area > opt_.max_interface_move) return 0;  // altitude = 3V/A
    labels_[t] = other;
    if (improve(t)) {
      ++interface_moves_;
      moved_volume_ += six_v / 6;
      return 1;
    }
    labels_[t] = own;
    return 0;
  }

  double sine(const Tet& t) const { return min_dihedral_sine(p_[t[0]], p_[t[1]], p_[t[2]], p_[t[3]]); }

  static FaceKey face_of(const Tet& t, int f) {
    return face_key(t[(f + 1) % 4], t[(f + 2) % 4], t[(f + 3) % 4]);
  }
  /// The face of t made of x, y, z: the index of t's fourth vertex.
  static int face_index(const Tet& t, Index x, Index y, Index z) {
    for (int f = 0; f < 4; ++f)
      if (t[f] != x && t[f] != y && t[f] != z) return f;
    return -1;
  }
  Index across(Index t, Index x, Index y, Index z) const {
    const int f = face_index(tets_[t], x, y, z);
    return f < 0 ? none : nbr_[4 * static_cast<std::size_t>(t) + static_cast<std::size_t>(f)];
  }

  /// Replaces `old` by `made` (label `label`) and stitches the adjacency: each new face is either
  /// an outer face of the old tetrahedra (its outside neighbour is kept) or shared by two new ones.
  void replace(const std::vector<Index>& old, const std::vector<Tet>& made, int label) {
    struct Outer {
      FaceKey key;
      Index outside;
    };
    std::vector<Outer> outer;
    for (Index o : old)
      for (int f = 0; f < 4; ++f) {
        const Index n = nbr_[4 * static_cast<std::size_t>(o) + static_cast<std::size_t>(f)];
        if (n == none || std::find(old.begin(), old.end(), n) == old.end())
          outer.push_back({face_of(tets_[o], f), n});
      }
    for (Index o : old) {
      alive_[o] = false;
      for (Index v : tets_[o]) touched_[v] = round_ + 1;
    }
    const auto first = static_cast<Index>(tets_.size());
    for (const Tet& m : made) {
      tets_.push_back(m);
      labels_.push_back(label);
      alive_.push_back(true);
      quality_.push_back(sine(m));
      nbr_.insert(nbr_.end(), 4, none);
    }
    for (Index id = first; id < tets_.size(); ++id)
      for (int f = 0; f < 4; ++f) {
        const FaceKey key = face_of(tets_[id], f);
        const auto out =
            std::find_if(outer.begin(), outer.end(), [&](const Outer& x) { return x.key == key; });
        Index other = none;
        if (out != outer.end()) {
          other = out->outside;
          if (other != none) {
            const int g = face_index(tets_[other], key.a, key.b, key.c);
            nbr_[4 * static_cast<std::size_t>(other) + static_cast<std::size_t>(g)] = id;
          }
        } else {
          for (Index q = first; q < tets_.size() && other == none; ++q)
            if (q != id) {
              const int g = face_index(tets_[q], key.a, key.b, key.c);
              if (g >= 0 && face_of(tets_[q], g) == key) other = q;
            }
        }
        nbr_[4 * static_cast<std::size_t>(id) + static_cast<std::size_t>(f)] = other;
      }
  }

  bool positive(const Tet& t) const {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    const auto q = [&](Index v) { return K::Point_3(p_[v][0], p_[v][1], p_[v][2]); };
    return CGAL::orientation(q(t[0]), q(t[1]), q(t[2]), q(t[3])) == CGAL::POSITIVE;
  }
  /// `old` (positively oriented) with vertex `from` replaced by `to`: the order a new tetrahedron
  /// inherits from the old one whose outer face it keeps.
  static Tet replaced(Tet old, Index from, Index to) {
    for (Index& v : old)
      if (v == from) v = to;
    return old;
  }

  /// Tries every flip that removes t; makes the best one that raises the local minimum. 1 if made.
  std::size_t improve(Index t) {
    struct Candidate {
      std::vector<Index> old;
      std::vector<Tet> made;
      double gain = 0;
      int kind = 0;  // 23, 32, 44
    } best;
    const int label = labels_[t];
    const auto consider = [&](std::vector<Index> old, std::vector<Tet> made, int kind) {
      double q_old = 1.0, q_new = 1.0;
      for (Index o : old) q_old = std::min(q_old, quality_[o]);
      for (const Tet& m : made) {
        q_new = std::min(q_new, sine(m));
        if (q_new <= q_old + opt_.min_gain) return;
      }
      if (q_new - q_old <= best.gain) return;
      for (const Tet& m : made)
        if (!admissible_(m) || !positive(m)) return;
      best = {std::move(old), std::move(made), q_new - q_old, kind};
    };
    const Tet& tt = tets_[t];
    // 2-3 across each face.
    for (int f = 0; f < 4; ++f) {
      const Index x = tt[(f + 1) % 4], y = tt[(f + 2) % 4], z = tt[(f + 3) % 4];
      const Index u = across(t, x, y, z);
      if (u == none || labels_[u] != label) continue;
      Index b = none;
      for (Index v : tets_[u])
        if (v != x && v != y && v != z) b = v;
      // New {t[f], b, edge of xyz}: the order of t with the third face vertex replaced by b.
      consider({t, u}, {replaced(tt, z, b), replaced(tt, x, b), replaced(tt, y, b)}, 23);
    }
    // Edge removal around each edge whose ring is closed, of one label and of at most max_ring
    // tetrahedra: 3-2 (ring of 3), 4-4 (ring of 4) and their generalisation (Shewchuk, "Two discrete
    // optimization algorithms for the topological improvement of tetrahedral meshes", 2002): the
    // ring polygon r0 … r(m−1) is triangulated, each triangle giving one tetrahedron with i and one
    // with j, and the triangulation that maximises the least quality is found by dynamic programming
    // over the polygon's sub-chains, O(m³).
    static constexpr int edge_ends[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
    constexpr std::size_t max_ring = 7;
    const std::size_t ring_limit = std::clamp<std::size_t>(opt_.max_ring, 3, max_ring);
    for (const auto& e : edge_ends) {
      const Index i = tt[e[0]], j = tt[e[1]];
      std::vector<Index> ring_tets{t};
      std::vector<Index> ring{};
      Index k = none, l = none;
      for (Index v : tt)
        if (v != i && v != j) (k == none ? k : l) = v;
      ring.push_back(l);
      Index cur = t, far = k;
      bool closed = false;
      while (ring.size() <= ring_limit) {
        ring.push_back(far);
        const Index n = across(cur, i, j, far);
        if (n == none || labels_[n] != label) break;
        if (n == t) {
          closed = true;
          ring.pop_back();
          break;
        }
        Index m = none;
        for (Index v : tets_[n])
          if (v != i && v != j && v != far) m = v;
        ring_tets.push_back(n);
        cur = n;
        far = m;
      }
      // ring = r0 (= l), r1 (= k), r2, ...; ring_tets[s] = {i, j, r_s, r_s+1}, ring_tets[0] = t.
      if (!closed || ring.size() != ring_tets.size() || ring.size() < 3) continue;
      const std::size_t m = ring.size();
      // The ring's orientation: whether (i, j, r0, r1) is an even permutation of t's positive order.
      const auto parity = [](Tet order, const Tet& target) {
        int swaps = 0;
        for (std::size_t x = 0; x < 4; ++x)
          for (std::size_t y = x; y < 4; ++y)
            if (order[y] == target[x]) {
              if (y != x) {
                std::swap(order[x], order[y]);
                ++swaps;
              }
              break;
            }
        return swaps % 2 == 0;
      };
      const bool forward = parity(tt, Tet{i, j, ring[0], ring[1]});
      // For a < b < c along the ring: (i, ra, rb, rc) and (j, ra, rc, rb) are positive when forward.
      const auto pair_for = [&](std::size_t a, std::size_t b, std::size_t c) {
        const Index ra = ring[a], rb = ring[b], rc = ring[c];
        return forward ? std::array<Tet, 2>{Tet{i, ra, rb, rc}, Tet{j, ra, rc, rb}}
                       : std::array<Tet, 2>{Tet{i, ra, rc, rb}, Tet{j, ra, rb, rc}};
      };
      double q_old = 1.0;
      for (Index o : ring_tets) q_old = std::min(q_old, quality_[o]);
      // best_q[a][b]: the best least quality over triangulations of the chain r_a … r_b (b − a ≥ 2).
      std::array<std::array<double, max_ring>, max_ring> best_q{};
      std::array<std::array<std::size_t, max_ring>, max_ring> split{};
      for (std::size_t len = 2; len < m; ++len)
        for (std::size_t a = 0; a + len < m; ++a) {
          const std::size_t b = a + len;
          best_q[a][b] = -1.0;
          for (std::size_t c = a + 1; c < b; ++c) {
            const auto pair = pair_for(a, c, b);
            double q = std::min(sine(pair[0]), sine(pair[1]));
            if (c - a >= 2) q = std::min(q, best_q[a][c]);
            if (b - c >= 2) q = std::min(q, best_q[c][b]);
            if (q <= best_q[a][b]) continue;
            // Only valid triangles compete (an inverted pair would win on the unsigned quality).
            if (!admissible_(pair[0]) || !admissible_(pair[1]) || !positive(pair[0]) || !positive(pair[1]))
              continue;
            if (q > best_q[a][b]) {
              best_q[a][b] = q;
              split[a][b] = c;
            }
          }
        }
      if (best_q[0][m - 1] <= q_old + opt_.min_gain || best_q[0][m - 1] - q_old <= best.gain) continue;
      std::vector<Tet> made;
      std::vector<std::array<std::size_t, 2>> stack{{0, m - 1}};
      while (!stack.empty()) {
        const auto [a, b] = stack.back();
        stack.pop_back();
        const std::size_t c = split[a][b];
        const auto pair = pair_for(a, c, b);
        made.push_back(pair[0]);
        made.push_back(pair[1]);
        if (c - a >= 2) stack.push_back({a, c});
        if (b - c >= 2) stack.push_back({c, b});
      }
      consider(ring_tets, std::move(made), m == 3 ? 32 : m == 4 ? 44 : 100 + static_cast<int>(m));
    }
    if (best.kind == 0) return 0;
    replace(best.old, best.made, label);
    (best.kind == 23   ? flips_23_
     : best.kind == 32 ? flips_32_
     : best.kind == 44 ? flips_44_
                       : flips_edge_) += 1;
    return 1;
  }

  double min_quality() const {
    double m = 1.0;
    for (std::size_t t = 0; t < tets_.size(); ++t)
      if (alive_[t] && mobile_(labels_[t])) m = std::min(m, quality_[t]);
    return m;
  }
  std::size_t count_below(double target) const {
    std::size_t n = 0;
    for (std::size_t t = 0; t < tets_.size(); ++t)
      n += alive_[t] && mobile_(labels_[t]) && quality_[t] < target;
    return n;
  }
  void compact() {
    std::size_t w = 0;
    for (std::size_t t = 0; t < tets_.size(); ++t)
      if (alive_[t]) {
        tets_[w] = tets_[t];
        labels_[w] = labels_[t];
        ++w;
      }
    tets_.resize(w);
    labels_.resize(w);
  }
};

}  // namespace

FlipReport improve_by_flips(const std::vector<P3>& points, std::vector<Tet>& tets, std::vector<int>& labels,
                            const std::function<bool(const Tet&)>& admissible,
                            const std::function<bool(int)>& mobile, const FlipOptions& options) {
  Flipper f(points, tets, labels, admissible, mobile, options);
  return f.run();
}

}  // namespace molar::tooth
