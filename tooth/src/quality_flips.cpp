// Sliver removal by 2-3, 3-2 and 4-4 flips (quality_flips.hpp).
#include "molar/tooth/quality_flips.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numbers>
#include <unordered_map>

#include "molar/triangulation/clock.hpp"

namespace molar::tooth {

using triangulation::Index;
using triangulation::Tet;
using P3 = std::array<double, 3>;

double min_dihedral_sine(const P3& a, const P3& b, const P3& c, const P3& d) noexcept {
  // sin θ_e = 6V·|e| / (|n_f|·|n_g|)·(1/1) with n = twice-area normals of the two faces at edge e
  // and 6V = |det[b−a, c−a, d−a]|: (3V|e|)/(2 A_f A_g) written with |n| = 2A.
  const auto sub = [](const P3& x, const P3& y) { return P3{x[0] - y[0], x[1] - y[1], x[2] - y[2]}; };
  const auto cross = [](const P3& x, const P3& y) {
    return P3{x[1] * y[2] - x[2] * y[1], x[2] * y[0] - x[0] * y[2], x[0] * y[1] - x[1] * y[0]};
  };
  const auto norm = [](const P3& x) { return std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]); };
  const P3 ab = sub(b, a), ac = sub(c, a), ad = sub(d, a), bc = sub(c, b), bd = sub(d, b), cd = sub(d, c);
  const P3 n_abc = cross(ab, ac);
  const double six_v = std::abs(n_abc[0] * ad[0] + n_abc[1] * ad[1] + n_abc[2] * ad[2]);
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
struct FaceHash {
  std::size_t operator()(const FaceKey& k) const noexcept {
    std::uint64_t h = 0xcbf29ce484222325ull;
    for (Index v : {k.a, k.b, k.c}) h = (h ^ v) * 0x100000001b3ull;
    return static_cast<std::size_t>(h ^ (h >> 29));
  }
};

class Flipper {
 public:
  Flipper(const std::vector<P3>& points, std::vector<Tet>& tets, std::vector<int>& labels,
          const std::function<bool(const Tet&)>& admissible, const std::function<bool(int)>& mobile,
          const FlipOptions& options)
      : p_(points), tets_(tets), labels_(labels), admissible_(admissible), mobile_(mobile), opt_(options) {
    alive_.assign(tets_.size(), true);
    quality_.resize(tets_.size());
    faces_.reserve(tets_.size() * 2 + 16);
    for (std::size_t t = 0; t < tets_.size(); ++t) {
      quality_[t] = sine(tets_[t]);
      attach(static_cast<Index>(t));
    }
  }

  FlipReport run() {
    triangulation::Stopwatch sw;
    FlipReport r;
    const double target = std::sin(opt_.target_degrees * std::numbers::pi / 180.0);
    r.min_sine_before = min_quality();
    r.below_target_before = count_below(target);
    for (std::size_t round = 0; round < opt_.max_rounds; ++round) {
      std::vector<Index> bad;
      for (std::size_t t = 0; t < tets_.size(); ++t)
        if (alive_[t] && quality_[t] < target && mobile_(labels_[t])) bad.push_back(static_cast<Index>(t));
      // Worst first: the flips that remove the flattest tetrahedra get the first choice.
      std::sort(bad.begin(), bad.end(), [&](Index x, Index y) {
        return quality_[x] != quality_[y] ? quality_[x] < quality_[y] : x < y;
      });
      std::size_t flips = 0;
      for (Index t : bad)
        if (alive_[t] && quality_[t] < target) flips += improve(t);
      r.rounds = round + 1;
      if (flips == 0) break;
    }
    r.flips_23 = flips_23_;
    r.flips_32 = flips_32_;
    r.flips_44 = flips_44_;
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
  std::unordered_map<FaceKey, std::array<Index, 2>, FaceHash> faces_;
  std::size_t flips_23_ = 0, flips_32_ = 0, flips_44_ = 0;

  double sine(const Tet& t) const { return min_dihedral_sine(p_[t[0]], p_[t[1]], p_[t[2]], p_[t[3]]); }

  static FaceKey face_of(const Tet& t, int f) {
    return face_key(t[(f + 1) % 4], t[(f + 2) % 4], t[(f + 3) % 4]);
  }
  void attach(Index t) {
    for (int f = 0; f < 4; ++f) {
      auto& slot = faces_.try_emplace(face_of(tets_[t], f), std::array<Index, 2>{none, none}).first->second;
      (slot[0] == none ? slot[0] : slot[1]) = t;
    }
  }
  void detach(Index t) {
    for (int f = 0; f < 4; ++f) {
      const auto it = faces_.find(face_of(tets_[t], f));
      auto& slot = it->second;
      if (slot[0] == t) slot[0] = slot[1];
      slot[1] = none;
      if (slot[0] == none) faces_.erase(it);
    }
    alive_[t] = false;
  }
  Index across(Index t, Index x, Index y, Index z) const {
    const auto it = faces_.find(face_key(x, y, z));
    if (it == faces_.end()) return none;
    return it->second[0] == t ? it->second[1] : it->second[0];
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
      const Index a = tt[f];
      const Index x = tt[(f + 1) % 4], y = tt[(f + 2) % 4], z = tt[(f + 3) % 4];
      const Index u = across(t, x, y, z);
      if (u == none || labels_[u] != label) continue;
      Index b = none;
      for (Index v : tets_[u])
        if (v != x && v != y && v != z) b = v;
      // New {a, b, edge of xyz}: the order of t with the third face vertex replaced by b.
      consider({t, u}, {replaced(tt, z, b), replaced(tt, x, b), replaced(tt, y, b)}, 23);
    }
    // 3-2 and 4-4 around each edge.
    static constexpr int edge_ends[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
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
      while (ring.size() <= 4) {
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
      // ring = r0 (= l), r1 (= k), r2, ...; ring_tets[s] = {i, j, r_s, r_s+1} with ring_tets[0] = t.
      if (!closed) continue;
      const auto tet_with = [&](Index r, Index s) {
        for (Index o : ring_tets) {
          const Tet& ot = tets_[o];
          if (std::find(ot.begin(), ot.end(), r) != ot.end() &&
              std::find(ot.begin(), ot.end(), s) != ot.end())
            return o;
        }
        return none;
      };
      if (ring.size() == 3 && ring_tets.size() == 3) {
        const Index r0 = ring[0], r1 = ring[1], r2 = ring[2];
        const Tet& t01 = tets_[tet_with(r0, r1)];
        consider(ring_tets, {replaced(t01, j, r2), replaced(t01, i, r2)}, 32);
      } else if (ring.size() == 4 && ring_tets.size() == 4) {
        for (int d = 0; d < 2; ++d) {
          const Index r0 = ring[d], r1 = ring[d + 1], r2 = ring[d + 2], r3 = ring[(d + 3) % 4];
          const Tet& t01 = tets_[tet_with(r0, r1)];
          const Tet& t23 = tets_[tet_with(r2, r3)];
          consider(ring_tets,
                   {replaced(t01, j, r2), replaced(t01, i, r2), replaced(t23, j, r0), replaced(t23, i, r0)},
                   44);
        }
      }
    }
    if (best.kind == 0) return 0;
    for (Index o : best.old) detach(o);
    for (const Tet& m : best.made) {
      const auto id = static_cast<Index>(tets_.size());
      tets_.push_back(m);
      labels_.push_back(label);
      alive_.push_back(true);
      quality_.push_back(sine(m));
      attach(id);
    }
    (best.kind == 23 ? flips_23_ : best.kind == 32 ? flips_32_ : flips_44_) += 1;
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
