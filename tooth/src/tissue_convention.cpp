// Tissue-convention slices turned into nested ones with exact polygon booleans
// (tissue_convention.hpp, tooth/README.md "Surface conventions").
#include "molar/tooth/tissue_convention.hpp"

#include <CGAL/Exact_predicates_exact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>
#include <CGAL/Polygon_set_2.h>
#include <CGAL/Polygon_with_holes_2.h>
#include <CGAL/minkowski_sum_2.h>

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <iterator>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "molar/io/io.hpp"

namespace molar::tooth {

namespace {

// Constructions are exact (Epeck): an intersection point of two contour edges is a rational number
// the booleans keep exactly, so areas and containment are computed without rounding; only the final
// contours are rounded to doubles.
using K = CGAL::Exact_predicates_exact_constructions_kernel;
using Polygon = CGAL::Polygon_2<K>;
using Pwh = CGAL::Polygon_with_holes_2<K>;
using Pset = CGAL::Polygon_set_2<K>;
using io::InputError;

std::vector<Pwh> pieces(const Pset& s) {
  std::vector<Pwh> out;
  s.polygons_with_holes(std::back_inserter(out));
  return out;
}

K::FT exact_area(const Pwh& p) {
  K::FT a = p.outer_boundary().area();
  for (const auto& h : p.holes()) a += h.area();  // holes are clockwise: negative area
  return a;
}

double area(const Pset& s) {
  K::FT a = 0;
  for (const auto& p : pieces(s)) a += exact_area(p);
  return CGAL::to_double(a);
}

Pset meet(Pset a, const Pset& b) {
  a.intersection(b);
  return a;
}

Pset minus(Pset a, const Pset& b) {
  a.difference(b);
  return a;
}

Pset join(Pset a, const Pset& b) {
  a.join(b);
  return a;
}

/// The even–odd region of the contours of one boundary: the symmetric difference of their polygons.
Pset region_of(const SliceSet* set, const Slice& slice, std::size_t s, Boundary b, const std::string& file) {
  Pset r;
  for (std::size_t c = 0; c < slice.contours.size(); ++c) {
    const Contour& contour = slice.contours[c];
    if (contour.boundary != b) continue;
    Polygon p;
    for (const auto& q : contour.points) p.push_back(K::Point_2(q[0], q[1]));
    // Polygon_set_2 requires simple polygons (a precondition, unchecked in release builds).
    auto at = [&] { return set ? contour_location(*set, s, c) : "contour " + std::to_string(c); };
    if (p.size() < 3 || !p.is_simple()) throw InputError(file, 0, at() + ": self-intersecting");
    if (CGAL::is_zero(p.area())) throw InputError(file, 0, at() + ": zero area");
    if (p.is_clockwise_oriented()) p.reverse_orientation();
    r.symmetric_difference(p);
  }
  return r;
}

/// The regular 12-gon whose inscribed circle has radius r, centred at the origin (symmetric, so
/// dilation and erosion by it form a closing without reflecting it).
Polygon structuring_element(double r) {
  constexpr int k = 12;
  const double R = r / std::cos(std::numbers::pi / k);
  std::vector<K::Point_2> half;
  for (int i = 0; i < k / 2; ++i) {
    const double t = 2 * std::numbers::pi * (i + 0.5) / k;
    half.emplace_back(R * std::cos(t), R * std::sin(t));
  }
  // The second half negates the first exactly (cos(t + π) in doubles is not exactly −cos t): only an
  // exactly symmetric element makes the closing extensive, outer ⊇ the union, to the last bit.
  Polygon b(half.begin(), half.end());
  for (const auto& p : half) b.push_back(K::Point_2(-p.x(), -p.y()));
  return b;
}

Pset dilate(const Pset& x, const Polygon& b) {
  Pset out;
  for (const auto& p : pieces(x)) out.join(CGAL::minkowski_sum_2(p, b));
  return out;
}

/// x eroded by b: x minus the dilation of its complement (within a frame well beyond both).
Pset erode(const Pset& x, const Polygon& b) {
  if (x.is_empty()) return x;
  CGAL::Bbox_2 box;
  for (const auto& p : pieces(x)) box += p.outer_boundary().bbox();
  const auto bb = b.bbox();
  const double pad = 1.0 + 2.0 * (bb.xmax() - bb.xmin());
  Polygon frame;
  frame.push_back(K::Point_2(box.xmin() - pad, box.ymin() - pad));
  frame.push_back(K::Point_2(box.xmax() + pad, box.ymin() - pad));
  frame.push_back(K::Point_2(box.xmax() + pad, box.ymax() + pad));
  frame.push_back(K::Point_2(box.xmin() - pad, box.ymax() + pad));
  Pset complement(frame);
  complement.difference(x);
  return minus(x, dilate(complement, b));
}

Pset closing(const Pset& x, const Polygon& b) { return erode(dilate(x, b), b); }

/// Contours of a region, rounded to doubles; polygons and holes below min_area dropped.
void emit(const Pset& region, Boundary b, double min_area, std::vector<Contour>& out) {
  auto ring = [&](const Polygon& p) {
    Contour c;
    c.boundary = b;
    for (auto v = p.vertices_begin(); v != p.vertices_end(); ++v) {
      const Point2 q{CGAL::to_double(v->x()), CGAL::to_double(v->y())};
      if (c.points.empty() || c.points.back() != q) c.points.push_back(q);
    }
    while (c.points.size() > 1 && c.points.front() == c.points.back()) c.points.pop_back();
    if (c.points.size() >= 3 && std::abs(signed_area(c.points)) >= min_area) out.push_back(std::move(c));
  };
  for (const auto& p : pieces(region)) {
    if (std::abs(CGAL::to_double(p.outer_boundary().area())) < min_area) continue;
    ring(p.outer_boundary());
    for (const auto& h : p.holes()) ring(h);
  }
}

std::string area_text(double a) {
  std::ostringstream os;
  os << std::setprecision(4) << a;
  return os.str();
}

}  // namespace

namespace {

constexpr std::array<std::pair<std::string_view, Convention>, 3> convention_names{
    {{"nested", Convention::nested}, {"tissue", Convention::tissue}, {"auto", Convention::automatic}}};

}  // namespace

std::string_view convention_name(Convention c) noexcept {
  for (const auto& [name, value] : convention_names)
    if (value == c) return name;
  return "unknown";
}

std::optional<Convention> parse_convention(std::string_view name) noexcept {
  for (const auto& [n, value] : convention_names)
    if (n == name) return value;
  return std::nullopt;
}

double SliceReconciliation::gap_area() const noexcept {
  double a = 0;
  for (std::size_t to = 1; to < 4; ++to) a += moved[0][to];
  return a;
}

double SliceReconciliation::moved_area() const noexcept {
  double a = 0;
  for (std::size_t from = 0; from < 4; ++from)
    for (std::size_t to = 0; to < 4; ++to)
      if (from != to) a += moved[from][to];
  return a;
}

double SlicingReport::moved_area() const noexcept {
  double a = 0;
  for (const auto& s : slices) a += s.moved_area();
  return a;
}

double SlicingReport::overlap_area() const noexcept {
  double a = 0;
  for (const auto& s : slices) a += s.overlap_area;
  return a;
}

double SlicingReport::gap_area() const noexcept {
  double a = 0;
  for (const auto& s : slices) a += s.gap_area();
  return a;
}

std::size_t SlicingReport::canal_openings() const noexcept {
  std::size_t n = 0;
  for (const auto& s : slices) n += s.canal_openings;
  return n;
}

std::string SlicingReport::to_text(bool all) const {
  std::ostringstream os;
  os << "convention: " << convention_name(used);
  if (strict)
    os << " (--strict: input taken as it is)";
  else if (requested == Convention::automatic)
    os << " (detected: " << tissue_votes << " slices vote tissue, " << nested_votes << " nested)";
  else
    os << " (forced; " << tissue_votes << " slices vote tissue, " << nested_votes << " nested)";
  os << '\n';
  if (used != Convention::tissue) return os.str();
  os << "reconciled " << slices.size() << " slices: moved " << area_text(moved_area())
     << " mm² between materials (overlaps " << area_text(overlap_area()) << " mm², gaps closed "
     << area_text(gap_area()) << " mm²), " << canal_openings() << " canal opening"
     << (canal_openings() == 1 ? "" : "s") << '\n';
  for (const auto& s : slices) {
    if (!all && s.moved_area() == 0.0 && s.overlap_area == 0.0 && s.canal_openings == 0) continue;
    os << "  slice " << s.slice << " (height " << s.height << "), mm²: overlap " << area_text(s.overlap_area)
       << ", gap " << area_text(s.gap_area());
    for (std::size_t from = 0; from < 4; ++from)
      for (std::size_t to = 0; to < 4; ++to)
        if (from != to && s.moved[from][to] > 0)
          os << ", " << material_name(static_cast<Material>(from)) << "→"
             << material_name(static_cast<Material>(to)) << ' ' << area_text(s.moved[from][to]);
    if (s.canal_openings)
      os << "; " << s.canal_openings << " canal opening" << (s.canal_openings > 1 ? "s" : "")
         << " (pulp clipped " << area_text(s.opening_area) << ")";
    os << '\n';
  }
  return os.str();
}

std::optional<Convention> judge_slice(const SliceSet& set, std::size_t s, const std::string& file) {
  const Slice& slice = set.slices.at(s);
  std::array<bool, 4> present{};
  for (const auto& c : slice.contours) present[static_cast<std::size_t>(c.boundary)] = true;
  if (present[1] + present[2] + present[3] < 2) return std::nullopt;  // no pair: skip the booleans
  const Pset e = region_of(&set, slice, s, Boundary::enamel, file);
  const Pset d = region_of(&set, slice, s, Boundary::dentine, file);
  const Pset p = region_of(&set, slice, s, Boundary::pulp, file);
  std::optional<Convention> vote;
  for (const auto& [outer, inner] : {std::pair{&e, &d}, std::pair{&d, &p}, std::pair{&e, &p}}) {
    if (outer->is_empty() || inner->is_empty()) continue;
    const bool nested = 2.0 * area(meet(*inner, *outer)) >= area(*inner);
    if (!nested) return Convention::tissue;
    vote = Convention::nested;
  }
  return vote;
}

double region_area(const Slice& slice, Boundary boundary) {
  return area(region_of(nullptr, slice, 0, boundary, "slice"));
}

Slice reconcile_slice(const SliceSet& set, std::size_t s, const TissueOptions& o, SliceReconciliation& r,
                      const std::string& file) {
  // A zero margin would let the pulp touch the dentine contour (and the 12-gon degenerate to a point).
  if (!(o.margin > 0.0) || !std::isfinite(o.margin))
    throw std::invalid_argument("reconcile_slice: the margin must be a positive finite length");
  if (!(o.gap_tolerance >= 0.0) || !std::isfinite(o.gap_tolerance))
    throw std::invalid_argument("reconcile_slice: the gap tolerance must be a finite length ≥ 0");
  const Slice& in = set.slices.at(s);
  r = SliceReconciliation{};
  r.slice = s;
  r.height = in.height;
  const Pset e = region_of(&set, in, s, Boundary::enamel, file);
  const Pset d = region_of(&set, in, s, Boundary::dentine, file);
  const Pset p = region_of(&set, in, s, Boundary::pulp, file);
  const Pset dp = join(d, p);
  const Pset all = join(e, dp);
  r.overlap_area = area(join(join(meet(e, d), meet(e, p)), meet(d, p)));

  // Gaps narrower than the tolerance: closing by the 12-gon of inscribed radius tolerance / 2.
  const bool close = o.gap_tolerance > 0;
  const Polygon gap_b = structuring_element(0.5 * o.gap_tolerance);
  const Polygon margin_b = structuring_element(o.margin);
  const Pset outer = close ? closing(all, gap_b) : all;
  Pset junction = meet(close ? closing(dp, gap_b) : dp, outer);
  const bool enamel = !e.is_empty() && !minus(outer, junction).is_empty();
  const Pset outer_in = erode(outer, margin_b);
  if (enamel)
    junction = meet(junction, outer_in);  // exposed dentine: a strip of the margin becomes enamel
  else
    junction = outer;  // no enamel in this cut: the dentine is the tooth's outside
  const Pset pulp = meet(p, erode(junction, margin_b));

  // Areas moved: from each surface's region to the material the nested contours give it.
  const std::array<Pset, 4> from{Pset(), e, d, p};  // each surface's own claim
  const std::array<Pset, 4> to{Pset(), enamel ? minus(outer, junction) : Pset(), minus(junction, pulp), pulp};
  for (std::size_t a = 1; a < 4; ++a) {
    r.moved[0][a] = area(minus(to[a], all));  // gaps closed
    for (std::size_t b = 1; b < 4; ++b)
      if (a != b) r.moved[a][b] = area(meet(from[a], to[b]));
    r.moved[a][0] = area(minus(from[a], outer));  // zero: the outer region holds every input region
  }
  // A pulp component within the margin of the tooth's outside is a canal opening (an apical
  // foramen). The outside is what surrounds the outer region: a void inside it (a gap wider than the
  // tolerance) is not, so holes are filled first.
  Pset filled;
  bool holes = false;
  for (const auto& c : pieces(outer)) {
    filled.join(c.outer_boundary());
    holes = holes || c.has_holes();
  }
  const Pset filled_in = holes ? erode(filled, margin_b) : outer_in;
  for (const auto& c : pieces(p)) {
    const Pset component(c);
    if (minus(component, filled_in).is_empty()) continue;
    ++r.canal_openings;
    r.opening_area += area(minus(component, pulp));
  }

  Slice out;
  out.height = in.height;
  if (enamel) emit(outer, Boundary::enamel, o.min_area, out.contours);
  emit(junction, Boundary::dentine, o.min_area, out.contours);
  emit(pulp, Boundary::pulp, o.min_area, out.contours);
  return out;
}

}  // namespace molar::tooth
