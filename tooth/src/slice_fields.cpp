#include "molar/tooth/slice_fields.hpp"

#include <CGAL/AABB_segment_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace molar::tooth {

namespace {

using K = CGAL::Simple_cartesian<double>;
using Segments = std::vector<K::Segment_3>;
using Primitive = CGAL::AABB_segment_primitive<K, Segments::const_iterator>;
using Tree = CGAL::AABB_tree<CGAL::AABB_traits<K, Primitive>>;

/// Even–odd point-in-polygon (crossing number).
bool inside_polygon(const std::vector<Point2>& poly, const Point2& q) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const auto& a = poly[i];
    const auto& b = poly[j];
    if ((a[1] > q[1]) != (b[1] > q[1]) && q[0] < (b[0] - a[0]) * (q[1] - a[1]) / (b[1] - a[1]) + a[0])
      in = !in;
  }
  return in;
}

/// One region of one slice: its contours oriented with the region on their left, the segments of
/// all of them in an AABB tree, and for each segment its contour and position.
struct RegionBoundary {
  std::vector<std::vector<Point2>> loops;
  Segments segments;
  std::vector<std::pair<std::uint32_t, std::uint32_t>> owner;  // (loop, first vertex)
  std::unique_ptr<Tree> tree;

  explicit RegionBoundary(std::vector<std::vector<Point2>> input) : loops(std::move(input)) {
    // Depth of each loop among the others (even–odd): even = outer boundary, counter-clockwise.
    for (std::size_t a = 0; a < loops.size(); ++a) {
      int depth = 0;
      for (std::size_t b = 0; b < loops.size(); ++b)
        if (a != b && inside_polygon(loops[b], loops[a][0])) ++depth;
      const bool ccw = signed_area(loops[a]) > 0;
      if (ccw != (depth % 2 == 0)) std::reverse(loops[a].begin(), loops[a].end());
    }
    for (std::uint32_t l = 0; l < loops.size(); ++l) {
      const auto& loop = loops[l];
      for (std::uint32_t i = 0; i < loop.size(); ++i) {
        const auto& a = loop[i];
        const auto& b = loop[(i + 1) % loop.size()];
        segments.emplace_back(K::Point_3(a[0], a[1], 0.0), K::Point_3(b[0], b[1], 0.0));
        owner.emplace_back(l, i);
      }
    }
    if (!segments.empty()) {
      tree = std::make_unique<Tree>(segments.cbegin(), segments.cend());
      tree->accelerate_distance_queries();
    }
  }

  bool empty() const noexcept { return segments.empty(); }

  double signed_distance(double x, double y) const {
    if (empty()) return std::numeric_limits<double>::infinity();
    const K::Point_3 q(x, y, 0.0);
    const auto [closest, id] = tree->closest_point_and_primitive(q);
    const std::size_t s = static_cast<std::size_t>(id - segments.cbegin());
    const double d = std::sqrt(CGAL::squared_distance(q, closest));
    const auto [l, i] = owner[s];
    const auto& loop = loops[l];
    const std::size_t n = loop.size();
    const Point2& a = loop[i];
    const Point2& b = loop[(i + 1) % n];
    const double ex = b[0] - a[0], ey = b[1] - a[1];
    const double t = ((x - a[0]) * ex + (y - a[1]) * ey) / (ex * ex + ey * ey);
    bool inside;
    if (t > 0.0 && t < 1.0) {
      inside = ex * (y - a[1]) - ey * (x - a[0]) > 0.0;  // left of the edge
    } else {
      // Nearest to a vertex: the sign of the angle-weighted pseudo-normal (Bærentzen and Aanæs,
      // IEEE TVCG 11(3), 2005), in 2D the sum of the two edges' unit outward normals.
      const std::size_t v = t <= 0.0 ? i : (i + 1) % n;
      const Point2& p = loop[(v + n - 1) % n];
      const Point2& c = loop[v];
      const Point2& nx = loop[(v + 1) % n];
      const double e1x = c[0] - p[0], e1y = c[1] - p[1];
      const double e2x = nx[0] - c[0], e2y = nx[1] - c[1];
      const double l1 = std::hypot(e1x, e1y), l2 = std::hypot(e2x, e2y);
      const double nxo = e1y / l1 + e2y / l2, nyo = -e1x / l1 - e2x / l2;
      inside = (x - c[0]) * nxo + (y - c[1]) * nyo < 0.0;
    }
    return inside ? -d : d;
  }
};

}  // namespace

Material material_of_fields(const std::array<double, 3>& phi) noexcept {
  if (phi[2] < 0) return Material::pulp;
  if (phi[1] < 0) return Material::dentine;
  if (phi[0] < 0) return Material::enamel;
  return Material::outside;
}

struct SliceFields::Impl {
  // regions[s][r]
  std::vector<std::array<std::unique_ptr<RegionBoundary>, 3>> regions;
};

SliceFields::SliceFields(const std::vector<std::vector<Contour>>& contours, std::vector<double> heights)
    : impl_(std::make_unique<Impl>()), heights_(std::move(heights)) {
  if (contours.size() != heights_.size()) throw std::invalid_argument("SliceFields: one height per slice");
  for (std::size_t s = 1; s < heights_.size(); ++s)
    if (!(heights_[s] > heights_[s - 1])) throw std::invalid_argument("SliceFields: heights must increase");
  impl_->regions.resize(contours.size());
  for (std::size_t s = 0; s < contours.size(); ++s) {
    std::array<std::vector<std::vector<Point2>>, 4> by_boundary;
    for (const auto& c : contours[s]) by_boundary[static_cast<int>(c.boundary)].push_back(c.points);
    const bool has_enamel = !by_boundary[static_cast<int>(Boundary::enamel)].empty();
    auto& r = impl_->regions[s];
    r[0] = std::make_unique<RegionBoundary>(has_enamel ? by_boundary[static_cast<int>(Boundary::enamel)]
                                                       : by_boundary[static_cast<int>(Boundary::dentine)]);
    r[1] = std::make_unique<RegionBoundary>(by_boundary[static_cast<int>(Boundary::dentine)]);
    r[2] = std::make_unique<RegionBoundary>(by_boundary[static_cast<int>(Boundary::pulp)]);
  }
}

SliceFields::SliceFields(SliceFields&&) noexcept = default;
SliceFields& SliceFields::operator=(SliceFields&&) noexcept = default;
SliceFields::~SliceFields() = default;

bool SliceFields::has_region(std::size_t s, Region r) const noexcept {
  return !impl_->regions[s][static_cast<int>(r)]->empty();
}

double SliceFields::distance(std::size_t s, Region r, double x, double y) const {
  return impl_->regions[s][static_cast<int>(r)]->signed_distance(x, y);
}

std::array<double, 3> SliceFields::slice_fields(std::size_t s, double x, double y) const {
  return {distance(s, Region::tooth, x, y), distance(s, Region::dentine, x, y),
          distance(s, Region::pulp, x, y)};
}

Material SliceFields::slice_material(std::size_t s, double x, double y) const {
  // The innermost region first: a point in the pulp is pulp whatever the other fields say.
  if (distance(s, Region::pulp, x, y) < 0) return Material::pulp;
  if (distance(s, Region::dentine, x, y) < 0) return Material::dentine;
  if (distance(s, Region::tooth, x, y) < 0) return Material::enamel;
  return Material::outside;
}

std::size_t SliceFields::slab_of(double h) const noexcept {
  if (heights_.size() < 2) return 0;
  const auto it = std::upper_bound(heights_.begin(), heights_.end(), h);
  const std::size_t k = it == heights_.begin() ? 0 : static_cast<std::size_t>(it - heights_.begin()) - 1;
  return std::min(k, heights_.size() - 2);
}

std::array<double, 3> SliceFields::fields(double x, double y, double h) const {
  std::array<double, 3> phi{};
  if (heights_.size() == 1) {
    phi = slice_fields(0, x, y);
  } else {
    const std::size_t k = slab_of(h);
    const double h0 = heights_[k], h1 = heights_[k + 1];
    const double thickness = h1 - h0;
    const double t = std::clamp((h - h0) / thickness, 0.0, 1.0);
    for (int r = 0; r < region_count; ++r) {
      double a = distance(k, static_cast<Region>(r), x, y);
      double b = distance(k + 1, static_cast<Region>(r), x, y);
      if (std::isinf(a)) a = thickness;
      if (std::isinf(b)) b = thickness;
      // At the cuts themselves the slice answers alone (t is exactly 0 or 1 there).
      phi[r] = t == 0.0 ? a : t == 1.0 ? b : (1.0 - t) * a + t * b;
    }
  }
  for (int r = 1; r < region_count; ++r) phi[r] = std::max(phi[r], phi[r - 1]);
  return phi;
}

}  // namespace molar::tooth
