#include "molar/tooth/tooth_mesher.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <numeric>
#include <sstream>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "molar/degeneracy/registry.hpp"
#include "molar/io/error.hpp"
#include "molar/tooth/quality_flips.hpp"
#include "molar/tooth/slice_fields.hpp"
#include "molar/triangulation/clock.hpp"

namespace molar::tooth {

namespace {

using triangulation::Index;
using triangulation::no_index;
using triangulation::Tet;
using Vec3 = std::array<double, 3>;

/// Which vertex pairs of a tetrahedron are its six edges, and which vertices its four faces (face f
/// opposite vertex f).
constexpr int edge_ends[6][2] = {{0, 1}, {0, 2}, {0, 3}, {1, 2}, {1, 3}, {2, 3}};
constexpr int face_verts[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};

std::uint64_t edge_key(Index a, Index b) noexcept {
  if (a > b) std::swap(a, b);
  return (static_cast<std::uint64_t>(a) << 32) | b;
}

Vec3 mid(const Vec3& a, const Vec3& b) { return {(a[0] + b[0]) / 2, (a[1] + b[1]) / 2, (a[2] + b[2]) / 2}; }
// Not std::hypot, whose overflow guard makes it several times slower: mesh coordinates are
// millimetres.
double dist(const Vec3& a, const Vec3& b) {
  const double dx = a[0] - b[0], dy = a[1] - b[1], dz = a[2] - b[2];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}
double tet_volume(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  const double ux = b[0] - a[0], uy = b[1] - a[1], uz = b[2] - a[2];
  const double vx = c[0] - a[0], vy = c[1] - a[1], vz = c[2] - a[2];
  const double wx = d[0] - a[0], wy = d[1] - a[1], wz = d[2] - a[2];
  return (ux * (vy * wz - vz * wy) - uy * (vx * wz - vz * wx) + uz * (vx * wy - vy * wx)) / 6.0;
}

/// The sign pattern a material has in the three nested fields (negative = inside).
std::array<bool, 3> inside_pattern(Material m) {
  switch (m) {
    case Material::pulp:
      return {true, true, true};
    case Material::dentine:
      return {true, true, false};
    case Material::enamel:
      return {true, false, false};
    case Material::outside:
      break;
  }
  return {false, false, false};
}

/// The vertices of the mesh being built, in the slice frame: input points of the core in the order
/// inserted. `cut` is the slice index of a vertex that lies exactly on a cut (its z is that cut's
/// height), else -1.
struct Vertices {
  std::vector<Vec3> xyz;
  std::vector<std::int32_t> cut;
  std::vector<std::uint8_t> added;  ///< inserted by the mesher (not a contour or interior point)
  void add(const Vec3& p, std::int32_t c, bool by_mesher) {
    xyz.push_back(p);
    cut.push_back(c);
    added.push_back(by_mesher ? 1 : 0);
  }
};

/// One contour as a cycle of vertex names; the mesher splits its segments.
struct Loop {
  std::uint32_t slice;
  std::vector<Index> verts;
};

class Mesher {
 public:
  Mesher(const SliceSet& set, const ToothMeshOptions& options, ToothMeshReport& report,
         const SolidOracle& solid, const std::string& file)
      : set_(set), opt_(options), rep_(report), solid_(solid), file_(file) {}

  MaterialMesh run();

 private:
  void progress(const std::string& stage) const {
    if (opt_.progress) opt_.progress(stage);
  }
  void make_points();
  void add_scaffold(const std::vector<std::vector<Contour>>& contours);
  void add_layers(const std::vector<std::vector<Contour>>& contours);
  double grid_spacing() const;
  void insert(const std::vector<Vec3>& pts, const std::vector<std::int32_t>& cuts);
  /// The current mesh: tets (names), neighbours, and positions of every name (strategy Steiner
  /// points appended to the vertex table as they appear).
  void refresh();
  const Vec3& pos(Index v) const { return all_[v]; }
  bool conform();
  /// The fields at p: on a cut (`cut` ≥ 0) the slice's own, whatever the solids say (the slices are
  /// the data there, and the mesh reproduces their regions); between cuts the solids' when there are
  /// some, else the interpolated slices'.
  std::array<double, 3> sample(const Vec3& p, std::int32_t cut) const;
  std::array<double, 3> solid_fields(const Vec3& p) const;
  /// A tetrahedron with a face in a cut: the slice labels it, and no later rule may relabel it
  /// (the mesh's faces in each cut reproduce that slice's regions exactly).
  bool has_face_in_cut(const Tet& t) const {
    for (int f = 0; f < 4; ++f) {
      const std::int32_t s = cuts_[t[face_verts[f][0]]];
      if (s >= 0 && cuts_[t[face_verts[f][1]]] == s && cuts_[t[face_verts[f][2]]] == s) return true;
    }
    return false;
  }
  std::int32_t common_cut(Index a, Index b) const {
    return cuts_[a] >= 0 && cuts_[a] == cuts_[b] ? cuts_[a] : -1;
  }
  Material slice_rule_label(std::size_t t) const;
  void label();
  /// Face-connected components of equal label (the outside's included), with their members,
  /// volumes, whether they touch the hull, and per label the largest volume.
  struct Components {
    std::vector<Index> of;  ///< component of each tetrahedron
    std::vector<std::vector<Index>> members;
    std::vector<double> volume;
    std::vector<bool> touches_hull;
    std::array<double, 4> largest{};
    Material label(std::size_t c, const std::vector<Material>& labels) const { return labels[members[c][0]]; }
  };
  Components components() const;
  void absorb_islands();
  void bridge_pieces();
  void relabel_nonmanifold();
  void improve_quality();
  std::unordered_map<std::uint64_t, int> surface_edges(Material m) const;
  /// Tetrahedra that fail the rupture test; their repair points appended to pts. `at_min_edge`:
  /// how many of them have no repair point because it would be within the shortest-edge bound of a
  /// vertex (the bound that stops the repair, not the rounds).
  std::size_t find_ruptures(std::vector<Vec3>& pts, std::vector<std::int32_t>& cuts,
                            std::size_t& at_min_edge);
  std::size_t nonmanifold_edges(std::vector<Vec3>* pts, std::vector<std::int32_t>* cuts);
  bool far_enough(const Vec3& p, const Tet& tet) const;
  bool isolated(const Vec3& p, const std::vector<Vec3>& pending);
  /// A repair point off the cuts but within a tenth of the shortest-edge bound of one is put on it.
  /// A zero crossing on an edge from a cut vertex can lie a hair off the cut (at 100x the paper's
  /// density, 3e-5 mm): its tetrahedra are flat against the cut (a dihedral angle of 6e-8 degrees),
  /// and the non-manifold relabelling turned some of them into pieces of a material that touch it
  /// along edges only.
  void snap_to_cut(Vec3& p, std::int32_t& cut) const {
    if (cut >= 0) return;
    const std::size_t k = fields_->slab_of(p[2]);
    for (const std::size_t s : {k, k + 1})
      if (s < heights_.size() && std::abs(p[2] - heights_[s]) < min_edge_ / 10) {
        p[2] = heights_[s];
        cut = static_cast<std::int32_t>(s);
        return;
      }
  }
  MaterialMesh finish();

  const SliceSet& set_;
  const ToothMeshOptions& opt_;
  ToothMeshReport& rep_;
  const SolidOracle& solid_;
  std::string file_;

  std::vector<double> heights_;
  std::unique_ptr<SliceFields> fields_;
  Vertices v_;
  std::vector<Loop> loops_;
  std::unique_ptr<triangulation::Triangulation> tri_;
  triangulation::DelaunayResult mesh_;
  std::vector<Vec3> all_;           // positions of every vertex name of mesh_
  std::vector<std::int32_t> cuts_;  // cut of every name, -1 off the cuts
  std::vector<Material> labels_;
  double min_edge_ = 0.0;
  double tooth_volume_ = 0.0;
  struct TetKeyHash {
    std::size_t operator()(const std::array<Index, 4>& k) const noexcept {
      std::uint64_t h = 0xcbf29ce484222325ull;
      for (Index v : k) h = (h ^ v) * 0x100000001b3ull;
      return static_cast<std::size_t>(h);
    }
  };
  using TetKey = std::array<Index, 4>;
  static TetKey tet_key(const Tet& t) {
    TetKey k = t;
    std::sort(k.begin(), k.end());
    return k;
  }
  // Memos across rounds. A vertex keeps its name once inserted, and a tetrahedron's label, its
  // rupture verdict and its samples are functions of its vertices alone, so each is computed once
  // however many rounds see it (the fields' distance queries are most of the time of repair).
  // The tetrahedra's memo is a vector sorted by key, rebuilt at every refresh by one sort of the
  // current keys and a merge with the previous one (dead tetrahedra drop out): a hash set of every
  // tetrahedron seen was a fifth of repair at 10x the paper's density.
  struct TetMemo {
    TetKey key;
    Material material = Material::outside;
    bool labelled = false;
    bool by_solid = false;
    bool disagrees = false;
    bool passed = false;  ///< passed the rupture test
  };
  std::vector<TetMemo> memo_;   // sorted by key, one entry per tetrahedron of mesh_
  std::vector<Index> memo_of_;  // entry of each tetrahedron of mesh_; empty after the flips
  void join_memo();
  std::unordered_map<TetKey, std::array<double, 3>, TetKeyHash>
      sample_memo_;  // edge {a,b,b,b}, face {a,b,c,c}
  std::array<double, 3> memo_sample(const TetKey& key, const Vec3& p, std::int32_t cut);
  std::unordered_map<std::uint64_t, std::vector<std::size_t>> grid_;  // vertex hash for isolated()
  std::size_t hashed_ = 0;  // tetrahedra that passed the rupture test
};

void Mesher::make_points() {
  PointCloudOptions po = opt_.points;
  po.world = false;
  const PointCloud cloud = contours_to_points(set_, po, file_);
  rep_.contour_points = cloud.points.size();
  std::vector<std::vector<Contour>> contours(set_.slices.size());
  for (std::size_t i = 0; i < cloud.points.size(); ++i) {
    const auto& p = cloud.points[i];
    const bool starts =
        i == 0 || cloud.points[i - 1].slice != p.slice || cloud.points[i - 1].contour != p.contour;
    if (starts) {
      loops_.push_back({p.slice, {}});
      contours[p.slice].push_back({p.boundary, {}});
    }
    loops_.back().verts.push_back(static_cast<Index>(v_.xyz.size()));
    contours[p.slice].back().points.push_back({p.xyz[0], p.xyz[1]});
    v_.add({p.xyz[0], p.xyz[1], set_.slices[p.slice].height}, static_cast<std::int32_t>(p.slice), false);
  }
  fields_ = std::make_unique<SliceFields>(contours, heights_);
  add_scaffold(contours);
  add_layers(contours);
  // Trapezoid-rule volumes over the regions' areas (enamel = tooth − dentine, dentine = dentine − pulp).
  std::vector<std::array<double, 4>> areas(contours.size());
  for (std::size_t s = 0; s < contours.size(); ++s) {
    std::array<double, 3> region{};  // tooth, dentine, pulp
    bool has_enamel = false;
    for (const auto& c : contours[s]) has_enamel |= c.boundary == Boundary::enamel;
    for (const auto& c : contours[s]) {
      const double a = std::abs(signed_area(c.points));
      // Even–odd: a contour inside another of its boundary is a hole.
      int depth = 0;
      for (const auto& o : contours[s])
        if (&o != &c && o.boundary == c.boundary) {
          bool in = false;  // c's first vertex in o (crossing number)
          const auto& q = c.points[0];
          for (std::size_t i = 0, j = o.points.size() - 1; i < o.points.size(); j = i++) {
            const auto& pa = o.points[i];
            const auto& pb = o.points[j];
            if ((pa[1] > q[1]) != (pb[1] > q[1]) &&
                q[0] < (pb[0] - pa[0]) * (q[1] - pa[1]) / (pb[1] - pa[1]) + pa[0])
              in = !in;
          }
          depth += in;
        }
      const double signed_a = depth % 2 ? -a : a;
      if (c.boundary == Boundary::pulp) region[2] += signed_a;
      if (c.boundary == Boundary::dentine) region[1] += signed_a;
      if (c.boundary == Boundary::enamel || (!has_enamel && c.boundary == Boundary::dentine))
        region[0] += signed_a;
    }
    areas[s] = opt_.enamel_only
                   ? std::array<double, 4>{0.0, region[0], 0.0, 0.0}
                   : std::array<double, 4>{0.0, region[0] - region[1], region[1] - region[2], region[2]};
  }
  for (std::size_t s = 0; s + 1 < contours.size(); ++s)
    for (int m = 1; m < 4; ++m)
      rep_.trapezoid_volume[m] += (areas[s][m] + areas[s + 1][m]) / 2 * (heights_[s + 1] - heights_[s]);
}

double Mesher::grid_spacing() const {
  const double slab = (heights_.back() - heights_.front()) / static_cast<double>(heights_.size() - 1);
  return opt_.interior_spacing > 0 ? opt_.interior_spacing : slab;
}

void Mesher::add_scaffold(const std::vector<std::vector<Contour>>& contours) {
  // The frame: the same rectangle around every slice's contours on every cut, its sides sampled at
  // the grid spacing at the same positions on each cut. The hull of all points is then the prism
  // over the rectangle, whose side faces join adjacent cuts only; without it the convex hull's faces
  // join far-apart cuts, and a hull face can never be removed by inserting points inside the hull.
  // (The published method's bounding box plays the same part for Watson's algorithm.)
  const double g = grid_spacing();
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const auto& slice : contours)
    for (const auto& c : slice)
      for (const auto& p : c.points) {
        x0 = std::min(x0, p[0]);
        y0 = std::min(y0, p[1]);
        x1 = std::max(x1, p[0]);
        y1 = std::max(y1, p[1]);
      }
  const auto nx = static_cast<long long>(std::ceil((x1 - x0) / g)) + 2;
  const auto ny = static_cast<long long>(std::ceil((y1 - y0) / g)) + 2;
  const double fx0 = x0 - g, fy0 = y0 - g;
  const auto frame_x = [&](long long i) {
    return i == nx ? x1 + g : fx0 + static_cast<double>(i) * ((x1 + g - fx0) / static_cast<double>(nx));
  };
  const auto frame_y = [&](long long j) {
    return j == ny ? y1 + g : fy0 + static_cast<double>(j) * ((y1 + g - fy0) / static_cast<double>(ny));
  };
  for (std::size_t s = 0; s < contours.size(); ++s) {
    const double h = heights_[s];
    for (long long i = 0; i < nx; ++i) {
      v_.add({frame_x(i), fy0, h}, static_cast<std::int32_t>(s), false);
      v_.add({frame_x(i + 1), y1 + g, h}, static_cast<std::int32_t>(s), false);
    }
    for (long long j = 0; j < ny; ++j) {
      v_.add({x1 + g, frame_y(j), h}, static_cast<std::int32_t>(s), false);
      v_.add({fx0, frame_y(j + 1), h}, static_cast<std::int32_t>(s), false);
    }
    rep_.frame_points += static_cast<std::size_t>(2 * (nx + ny));
    if (opt_.interior_spacing == 0.0) continue;
    // Interior grid: nodes at integer multiples of g, staggered by half a spacing on odd cuts so
    // that the nodes of adjacent cuts do not stack into cospherical cubes; inside the frame by half a
    // spacing and half a spacing off every contour (no encroached contour segment, no sliver
    // against the contour points). Outside the tooth they are scaffolding that carving removes.
    const double shift = (s % 2) ? g / 2 : 0.0;
    const auto i0 = static_cast<long long>(std::ceil((fx0 + g / 2 - shift) / g));
    const auto i1 = static_cast<long long>(std::floor((x1 + g / 2 - shift) / g));
    const auto j0 = static_cast<long long>(std::ceil((fy0 + g / 2 - shift) / g));
    const auto j1 = static_cast<long long>(std::floor((y1 + g / 2 - shift) / g));
    for (long long i = i0; i <= i1; ++i)
      for (long long j = j0; j <= j1; ++j) {
        const double x = shift + static_cast<double>(i) * g, y = shift + static_cast<double>(j) * g;
        const auto phi = fields_->slice_fields(s, x, y);
        if (std::abs(phi[0]) < g / 2 || std::abs(phi[1]) < g / 2 || std::abs(phi[2]) < g / 2) continue;
        v_.add({x, y, h}, static_cast<std::int32_t>(s), false);
        if (phi[0] < 0)
          ++rep_.interior_points;
        else
          ++rep_.scaffold_points;
      }
  }
}

void Mesher::add_layers(const std::vector<std::vector<Contour>>& contours) {
  // Points between the cuts. With points on the cuts only, every tetrahedron between two cuts joins
  // points a point spacing apart on one cut to points a whole slab away on the next, and where a
  // material wall runs straight across a slab, four such points are nearly coplanar: most of the
  // slivers the flips cannot remove are of that kind (tooth/README.md, "Known limits"). Layers at
  // about one point spacing give the walls points in between. On each layer, the zero set of each
  // labelling field (the same field that labels the tetrahedra: the solids where there are some, else
  // the slices' interpolation) is found by moving the contour points of the two cuts around it onto
  // it along the field's gradient (Newton steps, forward differences), then thinned to one point per
  // 0.75 spacing. A contour point whose region ends inside the slab (a canal that closes, a root
  // tip) finds no zero within a slab thickness and adds nothing.
  const double s = opt_.points.point_spacing;
  std::size_t layers = 0;
  if (opt_.layers > 0) {
    layers = static_cast<std::size_t>(opt_.layers);
  } else if (opt_.layers < 0) {
    const double slab = (heights_.back() - heights_.front()) / static_cast<double>(heights_.size() - 1);
    layers = static_cast<std::size_t>(std::max(0.0, std::round(slab / s) - 1.0));
  }
  rep_.layers = layers;
  if (layers == 0) return;
  const double keep = 0.75 * s, step = 1e-3 * s;
  const double g = grid_spacing();
  const auto region_of = [](Boundary b) {
    return b == Boundary::enamel ? 0 : b == Boundary::dentine ? 1 : 2;
  };
  std::unordered_map<std::uint64_t, std::vector<std::array<double, 2>>> taken;
  // A hash grid of cells `keep` wide: a point is free when no point taken on the layer is within
  // `keep` of it, which only the 3 x 3 cells around its own can hold.
  const auto cell = [&](double c) { return static_cast<std::int64_t>(std::floor(c / keep)); };
  const auto key = [](std::int64_t i, std::int64_t j) {
    return (static_cast<std::uint64_t>(i) * 0x9E3779B97F4A7C15ull) ^
           (static_cast<std::uint64_t>(j) * 0xC2B2AE3D27D4EB4Full);
  };
  const auto free_at = [&](double x, double y) {
    const std::int64_t i = cell(x), j = cell(y);
    for (std::int64_t di = -1; di <= 1; ++di)
      for (std::int64_t dj = -1; dj <= 1; ++dj) {
        const auto it = taken.find(key(i + di, j + dj));
        if (it == taken.end()) continue;
        for (const auto& q : it->second)
          if ((q[0] - x) * (q[0] - x) + (q[1] - y) * (q[1] - y) < keep * keep) return false;
      }
    return true;
  };
  for (std::size_t k = 0; k + 1 < heights_.size(); ++k) {
    const double h0 = heights_[k], thickness = heights_[k + 1] - h0;
    for (std::size_t j = 1; j <= layers; ++j) {
      const double h = h0 + thickness * static_cast<double>(j) / static_cast<double>(layers + 1);
      taken.clear();
      // The nearer cut's contours first: on a layer near cut k the zero set is nearly cut k's.
      const std::array<std::size_t, 2> from =
          2 * j <= layers + 1 ? std::array<std::size_t, 2>{k, k + 1} : std::array<std::size_t, 2>{k + 1, k};
      for (const std::size_t c : from)
        for (const auto& contour : contours[c]) {
          const int r = region_of(contour.boundary);
          for (const auto& seed : contour.points) {
            double x = seed[0], y = seed[1];
            bool found = false;
            for (int it = 0; it < 12; ++it) {
              const double f = sample({x, y, h}, -1)[r];
              if (!std::isfinite(f)) break;
              if (std::abs(f) < 1e-4 * s) {
                found = true;
                break;
              }
              const double gx = (sample({x + step, y, h}, -1)[r] - f) / step;
              const double gy = (sample({x, y + step, h}, -1)[r] - f) / step;
              const double g2 = gx * gx + gy * gy;
              if (!(g2 > 1e-12)) break;
              x -= f * gx / g2;
              y -= f * gy / g2;
              if ((x - seed[0]) * (x - seed[0]) + (y - seed[1]) * (y - seed[1]) > thickness * thickness)
                break;
            }
            if (!found || !free_at(x, y)) continue;
            taken[key(cell(x), cell(y))].push_back({x, y});
            v_.add({x, y, h}, -1, false);
            ++rep_.layer_points;
          }
        }
      if (j != (layers + 1) / 2 || opt_.interior_spacing == 0.0) continue;
      // The middle layer's interior grid, a quarter spacing off both cuts' grids (which are
      // staggered by half a spacing from each other), half a spacing off every zero set. (A grid on
      // every layer, alternately staggered, was tried: 30 % more tetrahedra and no fewer slivers.)
      // In the enamel-only mesh the junction's and the pulp's zero sets are kept too: they are no
      // interfaces there but fill the solid between the cuts (without them, 908 tetrahedra below 5
      // degrees instead of 192).
      const double shift = g / 4;
      double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
      for (const std::size_t c : from)
        for (const auto& contour : contours[c])
          for (const auto& p : contour.points) {
            x0 = std::min(x0, p[0]);
            y0 = std::min(y0, p[1]);
            x1 = std::max(x1, p[0]);
            y1 = std::max(y1, p[1]);
          }
      if (!(x0 <= x1)) continue;
      for (auto i = static_cast<long long>(std::ceil((x0 - shift) / g));
           shift + static_cast<double>(i) * g <= x1; ++i)
        for (auto jj = static_cast<long long>(std::ceil((y0 - shift) / g));
             shift + static_cast<double>(jj) * g <= y1; ++jj) {
          const double x = shift + static_cast<double>(i) * g, y = shift + static_cast<double>(jj) * g;
          const auto phi = sample({x, y, h}, -1);
          if (!(phi[0] < 0) || std::abs(phi[0]) < g / 2 || std::abs(phi[1]) < g / 2 ||
              std::abs(phi[2]) < g / 2)
            continue;
          v_.add({x, y, h}, -1, false);
          ++rep_.layer_interior_points;
        }
    }
  }
}

void Mesher::insert(const std::vector<Vec3>& pts, const std::vector<std::int32_t>& cuts) {
  if (v_.xyz.size() + pts.size() > opt_.max_points)
    throw io::InputError(file_, 0,
                         "meshing would need more than " + std::to_string(opt_.max_points) +
                             " points (max_points); the slices are too sparse or too irregular to mesh");
  triangulation::PointSet ps;
  ps.reserve(pts.size());
  for (std::size_t i = 0; i < pts.size(); ++i) {
    ps.push_back(pts[i][0], pts[i][1], pts[i][2]);
    v_.add(pts[i], cuts[i], true);
  }
  if (!tri_->insert(ps)) throw std::runtime_error("the Delaunay core gave up: " + tri_->failure());
}

void Mesher::refresh() {
  mesh_ = tri_->extract();
  join_memo();
  all_.assign(v_.xyz.begin(), v_.xyz.end());
  cuts_.assign(v_.cut.begin(), v_.cut.end());
  for (std::size_t k = 0; k * 3 < mesh_.steiner_points.size(); ++k) {
    const Vec3 p{mesh_.steiner_points[3 * k], mesh_.steiner_points[3 * k + 1],
                 mesh_.steiner_points[3 * k + 2]};
    all_.push_back(p);
    const auto it = std::find(heights_.begin(), heights_.end(), p[2]);
    cuts_.push_back(it == heights_.end() ? -1 : static_cast<std::int32_t>(it - heights_.begin()));
  }
}

void Mesher::join_memo() {
  std::vector<std::pair<TetKey, Index>> current(mesh_.tets.size());
  for (std::size_t t = 0; t < mesh_.tets.size(); ++t)
    current[t] = {tet_key(mesh_.tets[t]), static_cast<Index>(t)};
  std::sort(current.begin(), current.end());
  std::vector<TetMemo> next(current.size());
  memo_of_.assign(current.size(), no_index);
  std::size_t old = 0;
  for (std::size_t i = 0; i < current.size(); ++i) {
    const TetKey& key = current[i].first;
    while (old < memo_.size() && memo_[old].key < key) ++old;
    if (old < memo_.size() && memo_[old].key == key) {
      next[i] = memo_[old];
    } else {
      next[i].key = key;
    }
    memo_of_[current[i].second] = static_cast<Index>(i);
  }
  memo_.swap(next);
}

bool Mesher::conform() {
  for (std::size_t round = 0;; ++round) {
    refresh();
    std::vector<Vec3> pts;
    std::vector<std::int32_t> cuts;
    // Tetrahedra spanning a cut: one point on the crossed cut, the centroid of the tetrahedron's
    // section by that plane — inside the tetrahedron, hence inside its empty circumsphere, so the
    // insertion destroys it.
    std::unordered_set<std::uint64_t> taken;  // one point per cut and cell of a min_edge grid
    std::size_t spanning = 0;
    for (const Tet& t : mesh_.tets) {
      double z0 = INFINITY, z1 = -INFINITY;
      for (Index v : t) {
        z0 = std::min(z0, pos(v)[2]);
        z1 = std::max(z1, pos(v)[2]);
      }
      const std::size_t k = fields_->slab_of(z0);
      if (!(z1 > heights_[k + 1])) continue;
      ++spanning;
      // Cuts strictly between z0 and z1: k+1 .. last; take the middle one.
      std::size_t last = k + 1;
      while (last + 1 < heights_.size() && heights_[last + 1] < z1) ++last;
      const std::size_t m = (k + 1 + last) / 2;
      const double h = heights_[m];
      double cx = 0, cy = 0;
      int count = 0;
      for (const auto& e : edge_ends) {
        const Vec3& a = pos(t[e[0]]);
        const Vec3& b = pos(t[e[1]]);
        if ((a[2] - h) * (b[2] - h) < 0) {
          const double s = (h - a[2]) / (b[2] - a[2]);
          cx += a[0] + s * (b[0] - a[0]);
          cy += a[1] + s * (b[1] - a[1]);
          ++count;
        }
      }
      for (Index v : t)
        if (pos(v)[2] == h) {
          cx += pos(v)[0];
          cy += pos(v)[1];
          ++count;
        }
      cx /= count;
      cy /= count;
      const auto cell = [&](double c) {
        return static_cast<std::int64_t>(std::floor(c / min_edge_)) & 0xFFFFF;
      };
      const std::uint64_t key = (static_cast<std::uint64_t>(m) << 40) |
                                (static_cast<std::uint64_t>(cell(cx)) << 20) |
                                static_cast<std::uint64_t>(cell(cy));
      if (!taken.insert(key).second) continue;
      pts.push_back({cx, cy, h});
      cuts.push_back(static_cast<std::int32_t>(m));
    }
    const std::size_t slab_points = pts.size();
    // Contour segments that are not edges: their midpoints (the segment is split in its loop).
    // Only the edges that could be contour segments are looked up (both ends on one cut), and only
    // in the set of the segments: hashing every edge of the mesh each round was an eighth of the time
    // of a 10x phantom mesh.
    const auto named = [&](Index v) { return mesh_.duplicate_of.empty() ? v : mesh_.duplicate_of[v]; };
    std::unordered_set<std::uint64_t> segments, edges;
    for (const auto& loop : loops_)
      for (std::size_t i = 0; i < loop.verts.size(); ++i)
        segments.insert(edge_key(named(loop.verts[i]), named(loop.verts[(i + 1) % loop.verts.size()])));
    for (const Tet& t : mesh_.tets)
      for (const auto& e : edge_ends)
        if (common_cut(t[e[0]], t[e[1]]) >= 0) {
          const std::uint64_t key = edge_key(t[e[0]], t[e[1]]);
          if (segments.count(key)) edges.insert(key);
        }
    std::size_t missing = 0;
    const Index next_name = static_cast<Index>(v_.xyz.size());
    for (auto& loop : loops_) {
      std::vector<Index> split;
      split.reserve(loop.verts.size());
      for (std::size_t i = 0; i < loop.verts.size(); ++i) {
        const Index a = loop.verts[i];
        const Index b = loop.verts[(i + 1) % loop.verts.size()];
        split.push_back(a);
        if (edges.count(edge_key(named(a), named(b)))) continue;
        ++missing;
        Vec3 p = mid(v_.xyz[a], v_.xyz[b]);
        p[2] = heights_[loop.slice];
        split.push_back(next_name + static_cast<Index>(pts.size()));
        pts.push_back(p);
        cuts.push_back(static_cast<std::int32_t>(loop.slice));
      }
      loop.verts = std::move(split);
    }
    rep_.spanning_left = spanning;
    rep_.missing_segments_left = missing;
    progress("conformity round " + std::to_string(round + 1) + ": " + std::to_string(spanning) +
             " tetrahedra span a cut, " + std::to_string(missing) + " contour segments missing, " +
             std::to_string(v_.xyz.size()) + " points");
    rep_.conformity_rounds = std::max(rep_.conformity_rounds, round + 1);
    if (pts.empty()) return true;
    if (round >= opt_.max_conformity_rounds) {
      // Undo the loop splits that were planned for this round: they are not inserted.
      for (auto& loop : loops_)
        loop.verts.erase(
            std::remove_if(loop.verts.begin(), loop.verts.end(), [&](Index v) { return v >= next_name; }),
            loop.verts.end());
      return false;
    }
    rep_.slab_points += slab_points;
    rep_.segment_points += pts.size() - slab_points;
    insert(pts, cuts);
  }
}

std::array<double, 3> Mesher::sample(const Vec3& p, std::int32_t cut) const {
  if (cut >= 0) return fields_->fields(p[0], p[1], heights_[static_cast<std::size_t>(cut)]);
  if (solid_ && !opt_.slice_labels) return solid_fields(p);
  return fields_->fields(p[0], p[1], p[2]);
}

std::array<double, 3> Mesher::memo_sample(const TetKey& key, const Vec3& p, std::int32_t cut) {
  const auto it = sample_memo_.find(key);
  if (it != sample_memo_.end()) return it->second;
  return sample_memo_.emplace(key, sample(p, cut)).first->second;
}

std::array<double, 3> Mesher::solid_fields(const Vec3& p) const {
  // The solids between the cuts, corrected by the linear interpolation of their discrepancy from the
  // slices at the two cuts: the field is continuous, equals the slices' on every cut (where the
  // slices are the data and the mesh reproduces their regions) and follows the solids in between.
  const std::size_t k = fields_->slab_of(p[2]);
  const double h0 = heights_[k], h1 = heights_[k + 1], thickness = h1 - h0;
  const double t = std::clamp((p[2] - h0) / thickness, 0.0, 1.0);
  const auto at = solid_(p[0], p[1], p[2]);
  const auto s0 = solid_(p[0], p[1], h0), s1 = solid_(p[0], p[1], h1);
  auto c0 = fields_->slice_fields(k, p[0], p[1]), c1 = fields_->slice_fields(k + 1, p[0], p[1]);
  std::array<double, 3> phi{};
  for (int r = 0; r < region_count; ++r) {
    if (std::isinf(c0[r])) c0[r] = thickness;
    if (std::isinf(c1[r])) c1[r] = thickness;
    // A tissue the solids lack (+infinity: no surface of it) follows the slices alone.
    phi[r] = std::isfinite(at[r]) && std::isfinite(s0[r]) && std::isfinite(s1[r])
                 ? at[r] + (1 - t) * (c0[r] - s0[r]) + t * (c1[r] - s1[r])
                 : (1 - t) * c0[r] + t * c1[r];
  }
  for (int r = 1; r < region_count; ++r) phi[r] = std::max(phi[r], phi[r - 1]);
  return phi;
}

Material Mesher::slice_rule_label(std::size_t ti) const {
  const Tet& t = mesh_.tets[ti];
  for (int f = 0; f < 4; ++f) {
    const Index a = t[face_verts[f][0]], b = t[face_verts[f][1]], c = t[face_verts[f][2]];
    const std::int32_t s = cuts_[a];
    if (s >= 0 && cuts_[b] == s && cuts_[c] == s) {
      const Vec3& pa = pos(a);
      const Vec3& pb = pos(b);
      const Vec3& pc = pos(c);
      return fields_->slice_material(static_cast<std::size_t>(s), (pa[0] + pb[0] + pc[0]) / 3,
                                     (pa[1] + pb[1] + pc[1]) / 3);
    }
  }
  return Material::outside;  // not a face-in-cut tetrahedron: the caller uses the fields
}

void Mesher::label() {
  labels_.assign(mesh_.tets.size(), Material::outside);
  rep_.slice_vs_solid_disagreements = 0;
  rep_.labelled_by_solid = 0;
  for (std::size_t ti = 0; ti < mesh_.tets.size(); ++ti) {
    const Tet& t = mesh_.tets[ti];
    TetMemo& memo = memo_[memo_of_[ti]];
    if (!memo.labelled) {
      memo.labelled = true;
      if (has_face_in_cut(t)) {
        memo.material = slice_rule_label(ti);
      } else {
        Vec3 c{0, 0, 0};
        for (Index v : t)
          for (int i = 0; i < 3; ++i) c[i] += pos(v)[i] / 4;
        const Material by_slices = material_of_fields(fields_->fields(c[0], c[1], c[2]));
        memo.material = by_slices;
        if (solid_ && !opt_.slice_labels) {
          memo.material = material_of_fields(solid_fields(c));
          memo.by_solid = true;
          memo.disagrees = memo.material != by_slices;
        }
      }
      if (opt_.enamel_only && memo.material != Material::outside) memo.material = Material::enamel;
    }
    rep_.labelled_by_solid += memo.by_solid;
    rep_.slice_vs_solid_disagreements += memo.disagrees;
    labels_[ti] = memo.material;
  }
}

Mesher::Components Mesher::components() const {
  const std::size_t n = mesh_.tets.size();
  Components k;
  k.of.assign(n, no_index);
  for (std::size_t s = 0; s < n; ++s) {
    if (k.of[s] != no_index) continue;
    const auto id = static_cast<Index>(k.members.size());
    k.members.emplace_back();
    k.volume.push_back(0);
    k.touches_hull.push_back(false);
    std::vector<Index> stack{static_cast<Index>(s)};
    k.of[s] = id;
    while (!stack.empty()) {
      const Index t = stack.back();
      stack.pop_back();
      k.members[id].push_back(t);
      const Tet& q = mesh_.tets[t];
      k.volume[id] += tet_volume(pos(q[0]), pos(q[1]), pos(q[2]), pos(q[3]));
      for (int f = 0; f < 4; ++f) {
        const Index nb = mesh_.neighbours[4 * t + f];
        if (nb == no_index) {
          k.touches_hull[id] = true;
          continue;
        }
        const Index u = nb / 4;
        if (k.of[u] == no_index && labels_[u] == labels_[t]) {
          k.of[u] = id;
          stack.push_back(u);
        }
      }
    }
  }
  for (std::size_t c = 0; c < k.members.size(); ++c) {
    const auto m = static_cast<std::size_t>(k.label(c, labels_));
    k.largest[m] = std::max(k.largest[m], k.volume[c]);
  }
  return k;
}

void Mesher::absorb_islands() {
  // Face-connected components of equal label; a component of less than min_fragment_fraction of the
  // tooth's volume that is not its material's largest takes the label its boundary faces meet most
  // (a tissue piece surrounded by the outside is thereby carved). The outside's components that
  // touch the hull are never islands.
  const Components k = components();
  tooth_volume_ = 0;
  for (std::size_t t = 0; t < mesh_.tets.size(); ++t) {
    const Tet& q = mesh_.tets[t];
    if (labels_[t] != Material::outside)
      tooth_volume_ += tet_volume(pos(q[0]), pos(q[1]), pos(q[2]), pos(q[3]));
  }
  const double threshold = opt_.min_fragment_fraction * tooth_volume_;
  const auto& comp = k.of;
  const auto& members = k.members;
  const auto& comp_volume = k.volume;
  const auto& touches_hull = k.touches_hull;
  const auto& largest = k.largest;
  for (std::size_t c = 0; c < members.size(); ++c) {
    const Material m = labels_[members[c][0]];
    if (comp_volume[c] >= threshold || comp_volume[c] >= largest[static_cast<int>(m)]) continue;
    if (m == Material::outside && touches_hull[c]) continue;
    std::array<double, 4> meet{};
    for (Index t : members[c])
      for (int f = 0; f < 4; ++f) {
        const Index nb = mesh_.neighbours[4 * t + f];
        if (nb == no_index) {
          meet[0] += 1;
        } else if (comp[nb / 4] != c) {
          meet[static_cast<int>(labels_[nb / 4])] += 1;
        }
      }
    const auto to = static_cast<Material>(std::max_element(meet.begin(), meet.end()) - meet.begin());
    if (to == m) continue;
    for (Index t : members[c]) {
      if (has_face_in_cut(mesh_.tets[t])) continue;
      labels_[t] = to;
      ++(to == Material::outside ? rep_.carved_fragments : rep_.relabelled_islands);
    }
  }
}

void Mesher::bridge_pieces() {
  // Thin tissue between cuts (the enamel near the CEJ, cut after cut 0.1 mm apart) can fall apart
  // into pieces: the tetrahedra with a face in a cut take the slice's label and keep it, while the
  // tetrahedra between the cuts, larger than the tissue is thick, take the neighbour's. A piece that
  // the island rule may not absorb (it has faces in a cut) is joined instead: a breadth-first search
  // from it through tetrahedra without a face in a cut, at most max_bridge_tetrahedra deep, stops at
  // the first tetrahedron that touches another piece of the material, and the path takes the
  // material. Pieces are taken smallest first; pieces joined are merged (union-find), so a piece
  // already joined to the largest is not bridged again.
  if (opt_.max_bridge_tetrahedra == 0) return;
  Components k = components();
  auto& comp = k.of;
  std::vector<Material> was(k.members.size());  // each piece's label before any bridge relabels
  for (std::size_t c = 0; c < was.size(); ++c) was[c] = k.label(c, labels_);
  std::vector<Index> parent(k.members.size());
  for (std::size_t c = 0; c < parent.size(); ++c) parent[c] = static_cast<Index>(c);
  const auto find = [&](Index c) {
    while (parent[c] != c) c = parent[c] = parent[parent[c]];
    return c;
  };
  std::array<std::size_t, 4> pieces{};
  for (std::size_t c = 0; c < k.members.size(); ++c) ++pieces[static_cast<std::size_t>(was[c])];
  std::vector<Index> order(k.members.size());
  for (std::size_t c = 0; c < order.size(); ++c) order[c] = static_cast<Index>(c);
  std::sort(order.begin(), order.end(),
            [&](Index a, Index b) { return k.volume[a] != k.volume[b] ? k.volume[a] < k.volume[b] : a < b; });
  std::unordered_map<Index, Index> from;  // search tree: tetrahedron -> the one it was reached from
  for (const Index c : order) {
    const Material m = was[c];
    const auto mi = static_cast<std::size_t>(m);
    if (m == Material::outside || pieces[mi] < 2 || k.volume[c] >= k.largest[mi]) continue;
    std::vector<Index> frontier = k.members[c];  // the search's sources
    from.clear();
    for (Index t : frontier) from.emplace(t, no_index);
    Index reached = no_index, via = no_index;
    for (std::size_t depth = 0; depth <= opt_.max_bridge_tetrahedra && reached == no_index; ++depth) {
      std::vector<Index> next;
      for (const Index t : frontier) {
        for (int f = 0; f < 4 && reached == no_index; ++f) {
          const Index nb = mesh_.neighbours[4 * t + f];
          if (nb == no_index) continue;
          const Index u = nb / 4;
          if (labels_[u] == m && comp[u] != no_index && find(comp[u]) != find(c)) {
            reached = u;
            via = t;
          } else if (depth < opt_.max_bridge_tetrahedra && labels_[u] != m &&
                     !has_face_in_cut(mesh_.tets[u]) && from.emplace(u, t).second) {
            next.push_back(u);
          }
        }
        if (reached != no_index) break;
      }
      frontier = std::move(next);
    }
    if (reached == no_index) continue;
    for (Index t = via; t != no_index && labels_[t] != m; t = from[t]) {
      const Tet& q = mesh_.tets[t];
      rep_.bridge_volume += tet_volume(pos(q[0]), pos(q[1]), pos(q[2]), pos(q[3]));
      labels_[t] = m;
      comp[t] = c;
      ++rep_.bridge_tetrahedra;
    }
    parent[find(c)] = find(comp[reached]);
    ++rep_.bridged_pieces;
  }
  // Pieces left apart: per material, the groups of joined pieces beyond the first.
  std::array<std::size_t, 4> groups{};
  for (std::size_t c = 0; c < parent.size(); ++c)
    if (find(static_cast<Index>(c)) == c) ++groups[static_cast<std::size_t>(was[c])];
  rep_.unbridged_pieces = 0;
  for (std::size_t m = 1; m < 4; ++m)
    if (groups[m] > 1) rep_.unbridged_pieces += groups[m] - 1;
}

bool Mesher::isolated(const Vec3& p, const std::vector<Vec3>& pending) {
  // Every vertex so far in a hash grid of min_edge cells (updated lazily): a repair point within
  // min_edge of any vertex — an earlier round's point at almost the same zero crossing — is refused.
  const auto cell = [&](const Vec3& q) {
    std::array<std::int64_t, 3> c;
    for (int i = 0; i < 3; ++i) c[i] = static_cast<std::int64_t>(std::floor(q[i] / min_edge_));
    return c;
  };
  const auto key = [](const std::array<std::int64_t, 3>& c) {
    return (static_cast<std::uint64_t>(c[0]) * 0x9E3779B97F4A7C15ull) ^
           (static_cast<std::uint64_t>(c[1]) * 0xC2B2AE3D27D4EB4Full) ^
           (static_cast<std::uint64_t>(c[2]) * 0x165667B19E3779F9ull);
  };
  for (; hashed_ < v_.xyz.size(); ++hashed_) grid_[key(cell(v_.xyz[hashed_]))].push_back(hashed_);
  const auto c = cell(p);
  for (std::int64_t dx = -1; dx <= 1; ++dx)
    for (std::int64_t dy = -1; dy <= 1; ++dy)
      for (std::int64_t dz = -1; dz <= 1; ++dz) {
        const auto it = grid_.find(key({c[0] + dx, c[1] + dy, c[2] + dz}));
        if (it == grid_.end()) continue;
        for (std::size_t v : it->second)
          if (dist(p, v_.xyz[v]) < min_edge_) return false;
      }
  for (const Vec3& q : pending)
    if (dist(p, q) < min_edge_) return false;
  return true;
}

bool Mesher::far_enough(const Vec3& p, const Tet& tet) const {
  for (Index v : tet)
    if (dist(p, pos(v)) < min_edge_) return false;
  return true;
}

std::size_t Mesher::find_ruptures(std::vector<Vec3>& pts, std::vector<std::int32_t>& cuts,
                                  std::size_t& at_min_edge) {
  // A rupture: a tetrahedron whose label's sign pattern disagrees with the fields at one of its edge
  // midpoints or face centroids by more than the tolerance. The label was decided at an anchor (the
  // centroid, or for a face-in-cut tetrahedron its face's centroid in the cut); the interface passes
  // between the anchor and the worst offending sample, and its zero crossing there (bisection on the
  // segment, which lies in the tetrahedron) is the repair point: each one samples the interface, so
  // rounds refine the interface only, until its piecewise-linear form is within the tolerance.
  std::size_t ruptures = 0;
  at_min_edge = 0;
  std::unordered_set<std::uint64_t> taken;
  const int regions = opt_.enamel_only ? 1 : region_count;
  const auto cell_key = [&](const Vec3& p) {
    std::uint64_t k = 0;
    for (int i = 0; i < 3; ++i)
      k = k * 0x9E3779B97F4A7C15ull +
          static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(p[i] / min_edge_)));
    return k;
  };
  for (std::size_t ti = 0; ti < mesh_.tets.size(); ++ti) {
    const Tet& t = mesh_.tets[ti];
    // A tetrahedron's verdict depends on its vertices only (its label and samples are functions of
    // them): one that passed in an earlier round is not sampled again.
    TetMemo* memo = memo_of_.empty() ? nullptr : &memo_[memo_of_[ti]];
    if (memo && memo->passed) continue;
    const auto want = inside_pattern(labels_[ti]);
    struct Sample {
      Vec3 p;
      std::int32_t cut;
    };
    std::array<Sample, 10> samples;
    for (int e = 0; e < 6; ++e)
      samples[e] = {mid(pos(t[edge_ends[e][0]]), pos(t[edge_ends[e][1]])),
                    common_cut(t[edge_ends[e][0]], t[edge_ends[e][1]])};
    Sample anchor{{0, 0, 0}, -1};
    for (Index v : t)
      for (int i = 0; i < 3; ++i) anchor.p[i] += pos(v)[i] / 4;
    for (int f = 0; f < 4; ++f) {
      const Index a = t[face_verts[f][0]], b = t[face_verts[f][1]], c = t[face_verts[f][2]];
      const std::int32_t cut = common_cut(a, b) == common_cut(b, c) ? common_cut(a, b) : -1;
      Vec3 g{(pos(a)[0] + pos(b)[0] + pos(c)[0]) / 3, (pos(a)[1] + pos(b)[1] + pos(c)[1]) / 3,
             (pos(a)[2] + pos(b)[2] + pos(c)[2]) / 3};
      if (cut >= 0) {
        g[2] = heights_[static_cast<std::size_t>(cut)];
        anchor = {g, cut};
      }
      samples[6 + f] = {g, cut};
    }
    double worst = opt_.repair_tolerance;
    int worst_sample = -1, worst_region = -1;
    for (int k = 0; k < 10; ++k) {
      TetKey sample_key;
      if (k < 6) {
        const Index a = std::min(t[edge_ends[k][0]], t[edge_ends[k][1]]);
        const Index b = std::max(t[edge_ends[k][0]], t[edge_ends[k][1]]);
        sample_key = {a, b, b, b};
      } else {
        std::array<Index, 3> f{t[face_verts[k - 6][0]], t[face_verts[k - 6][1]], t[face_verts[k - 6][2]]};
        std::sort(f.begin(), f.end());
        sample_key = {f[0], f[1], f[2], f[2]};
      }
      const auto phi = memo_sample(sample_key, samples[k].p, samples[k].cut);
      for (int r = 0; r < regions; ++r)
        if ((phi[r] < 0) != want[r] && std::abs(phi[r]) > worst) {
          worst = std::abs(phi[r]);
          worst_sample = k;
          worst_region = r;
        }
    }
    if (worst_sample < 0) {
      if (memo) memo->passed = true;
      continue;
    }
    ++ruptures;
    const Sample& q = samples[worst_sample];
    const std::int32_t cut = anchor.cut >= 0 && anchor.cut == q.cut ? anchor.cut : -1;
    const auto at = [&](double u) {
      Vec3 p{anchor.p[0] + u * (q.p[0] - anchor.p[0]), anchor.p[1] + u * (q.p[1] - anchor.p[1]),
             anchor.p[2] + u * (q.p[2] - anchor.p[2])};
      if (cut >= 0) p[2] = heights_[static_cast<std::size_t>(cut)];
      return p;
    };
    const auto phi_at = [&](double u) {
      return sample(at(u), u == 0 ? anchor.cut : u == 1 ? q.cut : cut)[worst_region];
    };
    // The zero crossing by regula falsi with the Illinois modification (bracketed like bisection,
    // superlinear where the field is smooth, which a distance field is away from its medial axis):
    // about 6 evaluations instead of bisection's 40 for the same 1e-9 of the segment.
    double u = 0.5;
    double f0 = phi_at(0), f1 = phi_at(1);
    if ((f0 < 0) != (f1 < 0)) {
      double lo = 0, hi = 1;
      int side = 0;
      for (int it = 0; it < 60 && hi - lo > 1e-9; ++it) {
        u = f0 != f1 ? std::clamp(lo + (hi - lo) * f0 / (f0 - f1), lo, hi) : (lo + hi) / 2;
        if (u <= lo || u >= hi) u = (lo + hi) / 2;
        const double fu = phi_at(u);
        if (fu == 0) break;
        if ((fu < 0) == (f0 < 0)) {
          lo = u;
          f0 = fu;
          if (side == -1) f1 /= 2;
          side = -1;
        } else {
          hi = u;
          f1 = fu;
          if (side == 1) f0 /= 2;
          side = 1;
        }
      }
    }
    Vec3 p = at(u);
    std::int32_t on = cut;
    snap_to_cut(p, on);
    if (!far_enough(p, t) || !isolated(p, pts)) {
      ++at_min_edge;
      continue;
    }
    if (!taken.insert(cell_key(p)).second) continue;
    pts.push_back(p);
    cuts.push_back(on);
  }
  return ruptures;
}

std::unordered_map<std::uint64_t, int> Mesher::surface_edges(Material m) const {
  // The surface of material m: faces between a tetrahedron of it and one of another label (or the
  // hull); each edge with the number of those faces that hold it. A closed manifold surface has
  // every edge in exactly two.
  std::unordered_map<std::uint64_t, int> count;
  for (std::size_t t = 0; t < mesh_.tets.size(); ++t) {
    if (labels_[t] != m) continue;
    for (int f = 0; f < 4; ++f) {
      const Index nb = mesh_.neighbours[4 * t + f];
      if (nb != no_index && labels_[nb / 4] == m) continue;
      const Tet& q = mesh_.tets[t];
      for (int i = 0; i < 3; ++i) ++count[edge_key(q[face_verts[f][i]], q[face_verts[f][(i + 1) % 3]])];
    }
  }
  return count;
}

std::size_t Mesher::nonmanifold_edges(std::vector<Vec3>* pts, std::vector<std::int32_t>* cuts) {
  // Edges of a material's surface not in exactly two of its faces (surface_edges).
  std::size_t bad = 0;
  for (Material m : tissues) {
    if (opt_.enamel_only && m != Material::enamel) continue;
    for (const auto& [key, c] : surface_edges(m)) {
      if (c == 2) continue;
      ++bad;
      if (!pts) continue;
      const Index a = static_cast<Index>(key >> 32), b = static_cast<Index>(key & 0xFFFFFFFFu);
      Vec3 p = mid(pos(a), pos(b));
      std::int32_t cut = -1;
      if (cuts_[a] >= 0 && cuts_[a] == cuts_[b]) {
        cut = cuts_[a];
        p[2] = heights_[static_cast<std::size_t>(cut)];
      }
      snap_to_cut(p, cut);
      if (dist(p, pos(a)) < min_edge_ || !isolated(p, *pts)) continue;
      pts->push_back(p);
      cuts->push_back(cut);
    }
  }
  return bad;
}

void Mesher::relabel_nonmanifold() {
  // What insertion left: an edge where a material's surface meets itself (two pieces of it touching
  // along the edge only). Around such an edge the smaller side, by volume, takes the other's label:
  // the material's tetrahedra there take the label most of the others have, or the others become
  // that material. A few passes, since a relabelling can move the defect to a neighbouring edge.
  std::unordered_set<Index> flipped;  // each tetrahedron is relabelled once at most: no oscillation
  for (int pass = 0; pass < 12; ++pass) {
    std::unordered_map<std::uint64_t, std::vector<Index>> around;  // edge → tetrahedra
    std::vector<std::pair<std::uint64_t, Material>> bad;
    for (Material m : tissues) {
      if (opt_.enamel_only && m != Material::enamel) continue;
      for (const auto& [key, c] : surface_edges(m))
        if (c != 2) bad.emplace_back(key, m);
    }
    if (bad.empty()) return;
    for (const auto& [key, m] : bad) around[key];
    for (std::size_t t = 0; t < mesh_.tets.size(); ++t)
      for (const auto& e : edge_ends) {
        const auto it = around.find(edge_key(mesh_.tets[t][e[0]], mesh_.tets[t][e[1]]));
        if (it != around.end()) it->second.push_back(static_cast<Index>(t));
      }
    for (const auto& [key, m] : bad) {
      // The tetrahedra around the edge in turning order (across the faces that hold the edge).
      const Index ea = static_cast<Index>(key >> 32), eb = static_cast<Index>(key & 0xFFFFFFFFu);
      const auto& tets = around[key];
      if (tets.empty()) continue;
      std::vector<Index> ring{tets.front()};
      Index prev = no_index;
      bool closed = false;
      for (std::size_t guard = 0; guard <= tets.size(); ++guard) {
        const Index t = ring.back();
        Index next = no_index;
        for (int f = 0; f < 4; ++f) {
          const Index v = mesh_.tets[t][f];
          if (v == ea || v == eb) continue;  // face f holds the edge only if its opposite vertex is off it
          const Index nb = mesh_.neighbours[4 * t + f];
          if (nb != no_index && nb / 4 != prev) {
            next = nb / 4;
            break;
          }
        }
        if (next == no_index) break;
        if (next == ring.front()) {
          closed = true;
          break;
        }
        prev = t;
        ring.push_back(next);
      }
      if (!closed || ring.size() != tets.size()) continue;
      // Runs of equal membership (in M or not) around the ring; merge by flipping the smallest run
      // that holds no tetrahedron the slices label, until M forms one run.
      for (int step = 0; step < 8; ++step) {
        const std::size_t n = ring.size();
        std::size_t start = 0;
        while (start < n && (labels_[ring[start]] == m) == (labels_[ring[(start + n - 1) % n]] == m)) ++start;
        if (start == n) break;  // all one membership
        struct Run {
          std::size_t first, length;
          bool in, fixed;
          double volume;
        };
        std::vector<Run> runs;
        for (std::size_t i = 0; i < n; ++i) {
          const Index t = ring[(start + i) % n];
          const bool in = labels_[t] == m;
          if (runs.empty() || runs.back().in != in) runs.push_back({(start + i) % n, 0, in, false, 0.0});
          const Tet& q = mesh_.tets[t];
          runs.back().length += 1;
          runs.back().fixed |= has_face_in_cut(q) || flipped.count(t);
          runs.back().volume += tet_volume(pos(q[0]), pos(q[1]), pos(q[2]), pos(q[3]));
        }
        if (runs.size() <= 2) break;  // M is one run: manifold here
        const Run* best = nullptr;
        for (const Run& r : runs)
          if (!r.fixed && (!best || r.volume < best->volume)) best = &r;
        if (!best) break;  // the slices decide every run: left, and reported
        // An M run takes the label of the run before it; a non-M run becomes M.
        const Material to = best->in ? labels_[ring[(best->first + n - 1) % n]] : m;
        for (std::size_t i = 0; i < best->length; ++i) {
          labels_[ring[(best->first + i) % n]] = to;
          flipped.insert(ring[(best->first + i) % n]);
          ++rep_.relabelled_nonmanifold;
        }
      }
    }
  }
}

void Mesher::improve_quality() {
  // Flips inside each material (quality_flips.hpp) after the labels are final: a new tetrahedron
  // must lie within one slab, so faces and edges in the cuts (the slices' data) stay, and the
  // interfaces stay because only tetrahedra of one label are ever replaced.
  const std::size_t slabs = heights_.size() - 1;
  std::vector<std::array<std::uint32_t, 2>> slab_range(all_.size());
  for (std::size_t v = 0; v < all_.size(); ++v) {
    if (cuts_[v] >= 0) {
      const auto c = static_cast<std::uint32_t>(cuts_[v]);
      slab_range[v] = {c == 0 ? 0u : c - 1,
                       std::min<std::uint32_t>(c, static_cast<std::uint32_t>(slabs - 1))};
    } else {
      const auto k = static_cast<std::uint32_t>(fields_->slab_of(all_[v][2]));
      slab_range[v] = {k, k};
    }
  }
  const auto admissible = [&](const Tet& t) {
    std::uint32_t lo = 0, hi = std::numeric_limits<std::uint32_t>::max();
    for (Index v : t) {
      lo = std::max(lo, slab_range[v][0]);
      hi = std::min(hi, slab_range[v][1]);
    }
    return lo <= hi;
  };
  std::vector<int> labels(labels_.size());
  for (std::size_t t = 0; t < labels_.size(); ++t) labels[t] = static_cast<int>(labels_[t]);
  FlipOptions fo;
  fo.target_degrees = opt_.flip_target_degrees;
  fo.max_interface_move = opt_.interface_move_fraction * opt_.points.point_spacing;
  fo.may_change_sides = [&](const Tet& t) { return !has_face_in_cut(t); };
  rep_.flips = improve_by_flips(
      all_, mesh_.tets, labels, admissible,
      [](int label) { return label != static_cast<int>(Material::outside); }, fo);
  labels_.resize(labels.size());
  for (std::size_t t = 0; t < labels.size(); ++t) labels_[t] = static_cast<Material>(labels[t]);
  // Face adjacency again, in the core's encoding (4·tetrahedron + face, face f opposite vertex f).
  struct Key {
    Index a, b, c;
    bool operator==(const Key&) const = default;
  };
  struct KeyHash {
    std::size_t operator()(const Key& k) const noexcept {
      return (static_cast<std::size_t>(k.a) * 0x9E3779B97F4A7C15ull) ^ (static_cast<std::size_t>(k.b) << 21) ^
             k.c;
    }
  };
  std::unordered_map<Key, Index, KeyHash> open;
  open.reserve(mesh_.tets.size() * 2);
  mesh_.neighbours.assign(4 * mesh_.tets.size(), no_index);
  for (std::size_t t = 0; t < mesh_.tets.size(); ++t)
    for (int f = 0; f < 4; ++f) {
      std::array<Index, 3> k{mesh_.tets[t][face_verts[f][0]], mesh_.tets[t][face_verts[f][1]],
                             mesh_.tets[t][face_verts[f][2]]};
      std::sort(k.begin(), k.end());
      const Key key{k[0], k[1], k[2]};
      const Index slot = static_cast<Index>(4 * t + static_cast<std::size_t>(f));
      const auto [it, fresh] = open.try_emplace(key, slot);
      if (fresh) continue;
      mesh_.neighbours[slot] = it->second;
      mesh_.neighbours[it->second] = slot;
      open.erase(it);
    }
}

MaterialMesh Mesher::finish() {
  MaterialMesh out;
  out.source = set_.source;
  std::vector<Index> rename(all_.size(), no_index);
  auto& pts = out.mesh.points;
  pts.steiner.clear();
  const auto& fr = set_.frame;
  const bool identity = fr.origin == Vec3{0, 0, 0} && fr.u == Vec3{1, 0, 0} && fr.v == Vec3{0, 1, 0} &&
                        fr.axis == Vec3{0, 0, 1};
  for (std::size_t t = 0; t < mesh_.tets.size(); ++t) {
    if (labels_[t] == Material::outside) {
      ++rep_.carved_outside;
      continue;
    }
    Tet q = mesh_.tets[t];
    for (Index& v : q) {
      if (rename[v] == no_index) {
        rename[v] = static_cast<Index>(pts.size());
        const Vec3& p = pos(v);
        const Vec3 w = identity ? p : fr.to_world(p[0], p[1], p[2]);
        pts.push_back(w[0], w[1], w[2]);
        pts.steiner.push_back(v >= v_.added.size() || v_.added[v] ? 1 : 0);
      }
      v = rename[v];
    }
    out.mesh.tets.push_back(q);
    out.mesh.labels.push_back(static_cast<int>(labels_[t]));
  }
  rep_.carved_outside -= rep_.carved_fragments;
  // Interface flags: vertices of faces between two labels (the outside included).
  out.interface.assign(pts.size(), 0);
  for (std::size_t t = 0; t < mesh_.tets.size(); ++t) {
    if (labels_[t] == Material::outside) continue;
    for (int f = 0; f < 4; ++f) {
      const Index nb = mesh_.neighbours[4 * t + f];
      if (nb != no_index && labels_[nb / 4] == labels_[t]) continue;
      for (int i = 0; i < 3; ++i) out.interface[rename[mesh_.tets[t][face_verts[f][i]]]] = 1;
    }
  }
  // Orientation in world coordinates: a rotation keeps it exactly only in exact arithmetic.
  if (!identity) {
    using K = CGAL::Exact_predicates_inexact_constructions_kernel;
    for (auto& q : out.mesh.tets) {
      const auto P = [&](Index v) { return K::Point_3(pts[v][0], pts[v][1], pts[v][2]); };
      if (CGAL::orientation(P(q[0]), P(q[1]), P(q[2]), P(q[3])) == CGAL::NEGATIVE) std::swap(q[0], q[1]);
    }
  }
  // Per material: counts, volumes, components.
  rep_.tets_per_material = {};
  rep_.volume_per_material = {};
  rep_.components_per_material = {};
  for (std::size_t t = 0; t < out.mesh.tets.size(); ++t) {
    const auto& q = out.mesh.tets[t];
    const auto P = [&](Index v) { return Vec3{pts[v][0], pts[v][1], pts[v][2]}; };
    ++rep_.tets_per_material[static_cast<std::size_t>(out.mesh.labels[t])];
    rep_.volume_per_material[static_cast<std::size_t>(out.mesh.labels[t])] +=
        tet_volume(P(q[0]), P(q[1]), P(q[2]), P(q[3]));
  }
  {
    std::vector<bool> seen(mesh_.tets.size(), false);
    for (std::size_t s = 0; s < mesh_.tets.size(); ++s) {
      if (seen[s] || labels_[s] == Material::outside) continue;
      ++rep_.components_per_material[static_cast<std::size_t>(labels_[s])];
      std::vector<Index> stack{static_cast<Index>(s)};
      seen[s] = true;
      while (!stack.empty()) {
        const Index t = stack.back();
        stack.pop_back();
        for (int f = 0; f < 4; ++f) {
          const Index nb = mesh_.neighbours[4 * t + f];
          if (nb != no_index && !seen[nb / 4] && labels_[nb / 4] == labels_[t]) {
            seen[nb / 4] = true;
            stack.push_back(nb / 4);
          }
        }
      }
    }
  }
  return out;
}

MaterialMesh Mesher::run() {
  triangulation::Stopwatch total;
  rep_ = {};
  rep_.slices = set_.slices.size();
  if (set_.slices.size() < 2)
    throw io::InputError(file_, 0,
                         "a single slice cannot be meshed: the tooth mesh fills the slabs between "
                         "adjacent cuts, so at least two slices are needed");
  for (const auto& s : set_.slices) heights_.push_back(s.height);
  progress("points");
  make_points();
  for (std::size_t s = 0; s < set_.slices.size(); ++s)
    if (set_.slices[s].contours.empty())
      throw io::InputError(file_, 0,
                           "slice " + std::to_string(s) + " (height " + std::to_string(heights_[s]) +
                               ") has no contour: the tooth cannot be meshed across it");
  min_edge_ = opt_.min_edge_fraction * opt_.points.point_spacing;

  progress("delaunay");
  triangulation::DelaunayOptions dopt;
  dopt.predicates = opt_.predicates;
  dopt.strategy = opt_.strategy;
  tri_ = degeneracy::make_triangulation(dopt);
  {
    triangulation::Stopwatch sw;
    triangulation::PointSet ps;
    ps.reserve(v_.xyz.size());
    for (const auto& p : v_.xyz) ps.push_back(p[0], p[1], p[2]);
    if (!tri_->build(ps)) throw std::runtime_error("the Delaunay core gave up: " + tri_->failure());
    rep_.seconds_delaunay = sw.seconds();
  }
  progress("slab conformity");
  {
    triangulation::Stopwatch sw;
    conform();
    rep_.seconds_conformity = sw.seconds();
  }
  rep_.delaunay_tetrahedra = mesh_.tets.size();
  progress("labels");
  {
    triangulation::Stopwatch sw;
    label();
    rep_.seconds_labels = sw.seconds();
  }
  {
    triangulation::Stopwatch sw;
    for (std::size_t round = 0;; ++round) {
      std::vector<Vec3> pts;
      std::vector<std::int32_t> cuts;
      const bool want_points = opt_.repair && round < opt_.max_repair_rounds;
      std::size_t at_min_edge = 0;
      const std::size_t ruptures = find_ruptures(pts, cuts, at_min_edge);
      const std::size_t nonmanifold = nonmanifold_edges(want_points ? &pts : nullptr, &cuts);
      if (round == 0) {
        rep_.ruptures_found = ruptures;
        rep_.nonmanifold_found = nonmanifold;
      }
      rep_.ruptures_left = ruptures;
      rep_.nonmanifold_left = nonmanifold;
      if (!want_points || pts.empty()) break;
      progress("interface repair, round " + std::to_string(round + 1) + ": " + std::to_string(ruptures) +
               " ruptures, " + std::to_string(nonmanifold) + " non-manifold edges, " +
               std::to_string(pts.size()) + " points");
      rep_.repair_points += pts.size();
      rep_.repair_rounds = round + 1;
      insert(pts, cuts);
      conform();
      label();
    }
    rep_.seconds_repair = sw.seconds();
  }
  progress("carving");
  // Islands last: absorbing them during repair would relabel tetrahedra against the field, which the
  // next round would then count as ruptures.
  absorb_islands();
  bridge_pieces();
  if (opt_.repair) relabel_nonmanifold();
  if (opt_.improve) {
    progress("sliver flips");
    improve_quality();
  }
  {
    // Every tetrahedron judged again: the islands, the non-manifold relabelling and the flips changed
    // labels and tetrahedra after the verdicts were memoised.
    memo_of_.clear();
    std::vector<Vec3> none;
    std::vector<std::int32_t> no_cuts;
    rep_.ruptures_left = find_ruptures(none, no_cuts, rep_.ruptures_left_at_min_edge);
    rep_.nonmanifold_left = nonmanifold_edges(nullptr, nullptr);
  }
  MaterialMesh out = finish();
  rep_.seconds_total = total.seconds();
  return out;
}

}  // namespace

nlohmann::json to_json(const ToothMeshReport& r) {
  nlohmann::json j;
  j["slices"] = r.slices;
  j["points"] = {{"contour", r.contour_points},
                 {"interior", r.interior_points},
                 {"scaffold", r.scaffold_points},
                 {"frame", r.frame_points},
                 {"slab", r.slab_points},
                 {"segment", r.segment_points},
                 {"repair", r.repair_points},
                 {"layer", r.layer_points},
                 {"layer_interior", r.layer_interior_points}};
  j["layers"] = r.layers;
  j["conformity"] = {{"rounds", r.conformity_rounds},
                     {"spanning_left", r.spanning_left},
                     {"missing_segments_left", r.missing_segments_left}};
  j["delaunay_tetrahedra"] = r.delaunay_tetrahedra;
  j["carving"] = {{"outside", r.carved_outside},
                  {"fragments", r.carved_fragments},
                  {"relabelled_islands", r.relabelled_islands},
                  {"bridged_pieces", r.bridged_pieces},
                  {"bridge_tetrahedra", r.bridge_tetrahedra},
                  {"bridge_volume", r.bridge_volume},
                  {"unbridged_pieces", r.unbridged_pieces}};
  j["repair"] = {{"rounds", r.repair_rounds},
                 {"ruptures_found", r.ruptures_found},
                 {"ruptures_left", r.ruptures_left},
                 {"ruptures_left_at_min_edge", r.ruptures_left_at_min_edge},
                 {"nonmanifold_found", r.nonmanifold_found},
                 {"nonmanifold_left", r.nonmanifold_left},
                 {"relabelled_nonmanifold", r.relabelled_nonmanifold}};
  j["labels"] = {{"by_solid", r.labelled_by_solid},
                 {"slice_vs_solid_disagreements", r.slice_vs_solid_disagreements}};
  const auto degrees = [](double sine) {
    return std::asin(std::clamp(sine, 0.0, 1.0)) * 180.0 / 3.141592653589793;
  };
  j["flips"] = {{"flips_23", r.flips.flips_23},
                {"flips_32", r.flips.flips_32},
                {"flips_44", r.flips.flips_44},
                {"edge_removals", r.flips.edge_removals},
                {"interface_moves", r.flips.interface_moves},
                {"interface_moved_volume", r.flips.interface_moved_volume},
                {"rounds", r.flips.rounds},
                {"below_target_before", r.flips.below_target_before},
                {"below_target_after", r.flips.below_target_after},
                {"min_angle_before_degrees", degrees(r.flips.min_sine_before)},
                {"min_angle_after_degrees", degrees(r.flips.min_sine_after)},
                {"seconds", r.flips.seconds}};
  nlohmann::json mats = nlohmann::json::object();
  for (Material m : tissues) {
    const auto i = static_cast<std::size_t>(m);
    mats[std::string(material_name(m))] = {{"tetrahedra", r.tets_per_material[i]},
                                           {"components", r.components_per_material[i]},
                                           {"volume", r.volume_per_material[i]},
                                           {"trapezoid_volume", r.trapezoid_volume[i]}};
  }
  j["materials"] = mats;
  j["seconds"] = {{"delaunay", r.seconds_delaunay}, {"conformity", r.seconds_conformity},
                  {"labels", r.seconds_labels},     {"repair", r.seconds_repair},
                  {"flips", r.flips.seconds},       {"total", r.seconds_total}};
  return j;
}

std::string summary_text(const ToothMeshReport& r) {
  std::ostringstream os;
  os << std::setprecision(4);
  std::size_t total = 0;
  for (Material m : tissues) total += r.tets_per_material[static_cast<std::size_t>(m)];
  os << "tetrahedra " << total;
  for (Material m : tissues) {
    const auto i = static_cast<std::size_t>(m);
    if (r.tets_per_material[i]) os << ", " << material_name(m) << " " << r.tets_per_material[i];
  }
  os << "\npoints: " << r.contour_points << " on contours, " << r.interior_points << " interior, "
     << r.scaffold_points + r.frame_points << " scaffold outside the tooth, " << r.slab_points << " slab, "
     << r.segment_points << " segment, " << r.repair_points << " repair";
  if (r.layers)
    os << "; between the cuts " << r.layers << " layers per slab: " << r.layer_points << " on boundaries, "
       << r.layer_interior_points << " interior";
  os << "\n";
  os << "volume (mm^3, mesh / trapezoid rule):";
  for (Material m : tissues) {
    const auto i = static_cast<std::size_t>(m);
    if (r.tets_per_material[i])
      os << " " << material_name(m) << " " << r.volume_per_material[i] << " / " << r.trapezoid_volume[i];
  }
  os << "\ncomponents:";
  for (Material m : tissues) {
    const auto i = static_cast<std::size_t>(m);
    if (r.tets_per_material[i]) os << " " << material_name(m) << " " << r.components_per_material[i];
  }
  if (r.bridged_pieces || r.unbridged_pieces)
    os << " (" << r.bridged_pieces << " pieces joined through " << r.bridge_tetrahedra << " tetrahedra, "
       << r.bridge_volume << " mm^3; " << r.unbridged_pieces << " beyond the bridge bound)";

  os << "\nrepair: " << r.ruptures_found << " ruptures and " << r.nonmanifold_found
     << " non-manifold edges found, " << r.repair_points << " points in " << r.repair_rounds << " rounds, "
     << r.relabelled_nonmanifold << " tetrahedra relabelled at non-manifold edges, " << r.ruptures_left
     << " ruptures (" << r.ruptures_left_at_min_edge << " at the shortest-edge bound) and "
     << r.nonmanifold_left << " non-manifold edges left\n";
  if (r.spanning_left || r.missing_segments_left)
    os << "conformity NOT reached: " << r.spanning_left << " tetrahedra span a cut, "
       << r.missing_segments_left << " contour segments are not edges\n";
  if (r.labelled_by_solid)
    os << "labels: " << r.labelled_by_solid << " tetrahedra between cuts labelled by the solids, "
       << r.slice_vs_solid_disagreements << " of them differ from the slice rule\n";
  if (const std::size_t n = r.flips.flips_23 + r.flips.flips_32 + r.flips.flips_44 + r.flips.edge_removals;
      n || r.flips.rounds) {
    const auto degrees = [](double sine) {
      return std::asin(std::clamp(sine, 0.0, 1.0)) * 180.0 / 3.141592653589793;
    };
    os << "sliver flips: " << n << " (2-3 " << r.flips.flips_23 << ", 3-2 " << r.flips.flips_32 << ", 4-4 "
       << r.flips.flips_44 << ", rings of 5-7 " << r.flips.edge_removals << "; " << r.flips.interface_moves
       << " of them after a flat tetrahedron changed sides, " << r.flips.interface_moved_volume
       << " mm^3 moved); tetrahedra with a dihedral angle within the target of 0 or 180 degrees "
       << r.flips.below_target_before << " -> " << r.flips.below_target_after << "; worst angle "
       << degrees(r.flips.min_sine_before) << " -> " << degrees(r.flips.min_sine_after) << " degrees\n";
  }
  os << "time (s): total " << r.seconds_total << ", delaunay " << r.seconds_delaunay << ", conformity "
     << r.seconds_conformity << ", labels " << r.seconds_labels << ", repair " << r.seconds_repair
     << ", flips " << r.flips.seconds << "\n";
  return os.str();
}

MaterialMesh mesh_slices(const SliceSet& set, const ToothMeshOptions& options, ToothMeshReport& report,
                         const SolidOracle& solid, const std::string& file) {
  Mesher m(set, options, report, solid, file);
  return m.run();
}

}  // namespace molar::tooth
