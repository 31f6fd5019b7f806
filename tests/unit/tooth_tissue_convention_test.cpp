// Surfaces in the tissue convention (tooth/tissue_convention.hpp): detected, converted into nested
// slices that validate, their areas checked against an independent scanline integration; nested
// surfaces detected nested and left byte-for-byte as they were.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <utility>
#include <vector>

#include "molar/io/io.hpp"
#include "molar/tooth/surface_slicer.hpp"
#include "tissue_tooth.hpp"

namespace molar::tooth {
namespace {

using test_support::TriangleSurface;

std::vector<Surface> surfaces_of(const std::vector<TriangleSurface>& t) {
  std::vector<Surface> out;
  const char* names[] = {"enamel", "dentine", "pulp"};
  for (std::size_t i = 0; i < t.size(); ++i)
    out.push_back(Surface::from_triangles(t[i].points, t[i].triangles, names[i]));
  return out;
}

const std::vector<Boundary> materials{Boundary::enamel, Boundary::dentine, Boundary::pulp};
const SliceFrame z_frame = frame_from_axis({0, 0, 1}, {0, 0, 0});

/// Cuts at −8.3, −7.8, …, 5.7: below the root (the canal alone), root, crown with pulp, crown
/// without, enamel only. None meets a ring of the generated surfaces.
SlicingOptions cuts() {
  SlicingOptions o;
  o.start = -8.3 - 0.5;
  o.spacing = 0.5;
  return o;
}

const Slice& at(const SliceSet& set, double h) {
  for (const auto& s : set.slices)
    if (std::abs(s.height - h) < 1e-9) return s;
  throw std::runtime_error("no slice at " + std::to_string(h));
}

std::size_t count(const Slice& s, Boundary b) {
  return static_cast<std::size_t>(
      std::count_if(s.contours.begin(), s.contours.end(), [&](const Contour& c) { return c.boundary == b; }));
}

// ---- an independent area: scanlines through the even–odd regions (no CGAL) ----

using Intervals = std::vector<std::pair<double, double>>;

/// The even–odd region of `loops` on the line y: crossings by the half-open rule, paired.
Intervals row(const std::vector<const std::vector<Point2>*>& loops, double y) {
  std::vector<double> xs;
  for (const auto* l : loops)
    for (std::size_t i = 0; i < l->size(); ++i) {
      const auto& p = (*l)[i];
      const auto& q = (*l)[(i + 1) % l->size()];
      if ((p[1] <= y) != (q[1] <= y)) xs.push_back(p[0] + (y - p[1]) * (q[0] - p[0]) / (q[1] - p[1]));
    }
  std::sort(xs.begin(), xs.end());
  Intervals out;
  for (std::size_t i = 0; i + 1 < xs.size(); i += 2) out.push_back({xs[i], xs[i + 1]});
  return out;
}

/// Area of the union of several even–odd regions (one per loop group), midpoint rule with step h.
double union_area(const std::vector<std::vector<const std::vector<Point2>*>>& groups, double h = 0.002) {
  double lo = 1e300, hi = -1e300;
  for (const auto& g : groups)
    for (const auto* l : g)
      for (const auto& p : *l) lo = std::min(lo, p[1]), hi = std::max(hi, p[1]);
  double total = 0;
  for (double y = lo + 0.5 * h; y < hi; y += h) {
    Intervals all;
    for (const auto& g : groups) {
      const auto r = row(g, y);
      all.insert(all.end(), r.begin(), r.end());
    }
    std::sort(all.begin(), all.end());
    double end = -1e300, len = 0;
    for (const auto& [a, b] : all) {
      if (a > end) {
        len += b - a;
        end = b;
      } else if (b > end) {
        len += b - end;
        end = b;
      }
    }
    total += len * h;
  }
  return total;
}

/// The region groups of a slice's contours, one per boundary.
std::vector<std::vector<const std::vector<Point2>*>> groups_of(const Slice& s) {
  std::vector<std::vector<const std::vector<Point2>*>> g(3);
  for (const auto& c : s.contours) g[static_cast<std::size_t>(c.boundary) - 1].push_back(&c.points);
  return g;
}

TEST(ToothTissueConvention, TissueSurfacesAreDetectedAndGiveValidNestedSlices) {
  const auto surfaces = surfaces_of(test_support::tissue_tooth());
  const auto r = slice_surfaces_with_report(surfaces, materials, z_frame, cuts());
  EXPECT_EQ(r.report.used, Convention::tissue);
  EXPECT_GT(r.report.tissue_votes, 20u);
  EXPECT_EQ(r.report.nested_votes, 0u);
  EXPECT_NO_THROW(validate_slices(r.slices, "result"));
  ASSERT_EQ(r.slices.slices.size(), 29u);
  ASSERT_EQ(r.report.slices.size(), 29u);
  // Crown with the pulp chamber: outer surface, DEJ, pulp; root: root surface and canal; cusp: enamel.
  for (const auto& [h, e, d, p] : std::vector<std::array<double, 4>>{
           {1.2, 1, 1, 1}, {3.2, 1, 1, 0}, {5.2, 1, 0, 0}, {-4.3, 0, 1, 1}, {-8.3, 0, 1, 1}}) {
    const Slice& s = at(r.slices, h);
    EXPECT_EQ(count(s, Boundary::enamel), static_cast<std::size_t>(e)) << h;
    EXPECT_EQ(count(s, Boundary::dentine), static_cast<std::size_t>(d)) << h;
    EXPECT_EQ(count(s, Boundary::pulp), static_cast<std::size_t>(p)) << h;
  }
  // The report names what moved: the dentine's 0.1 mm overlap into the cap became dentine, the
  // 0.1 mm gaps were closed.
  const auto& crown = r.report.slices[19];
  ASSERT_NEAR(crown.height, 1.2, 1e-9);
  EXPECT_EQ(crown.vote, Convention::tissue);
  const auto E = static_cast<std::size_t>(Material::enamel), D = static_cast<std::size_t>(Material::dentine);
  EXPECT_GT(crown.moved[E][D], 0.5);          // a lune of 2·4·0.1 ≈ 0.8 mm²
  EXPECT_GT(crown.overlap_area, 0.5 + 0.15);  // and the pulp's lune into the tunnel wall, ≈ 0.24
  EXPECT_GT(crown.gap_area(), 0.5 + 0.15);
  EXPECT_GT(r.report.moved_area(), 0.0);
  EXPECT_NE(r.report.to_text().find("convention: tissue"), std::string::npos) << r.report.to_text();
}

TEST(ToothTissueConvention, NestedSurfacesAreDetectedNestedAndUnchanged) {
  const auto surfaces = surfaces_of(test_support::nested_tooth());
  SlicingOptions strict = cuts();
  strict.strict = true;
  const auto as_is = slice_surfaces_with_report(surfaces, materials, z_frame, strict);
  for (const Convention c : {Convention::automatic, Convention::nested}) {
    SlicingOptions o = cuts();
    o.convention = c;
    const auto r = slice_surfaces_with_report(surfaces, materials, z_frame, o);
    EXPECT_EQ(r.report.used, Convention::nested);
    EXPECT_GT(r.report.nested_votes, 20u);
    EXPECT_EQ(r.report.tissue_votes, 0u);
    EXPECT_EQ(r.report.moved_area(), 0.0);
    EXPECT_EQ(r.report.overlap_area(), 0.0);
    EXPECT_EQ(r.report.canal_openings(), 0u);
    EXPECT_EQ(slices_to_json(r.slices), slices_to_json(as_is.slices));
  }
  EXPECT_EQ(as_is.report.used, Convention::nested);
}

// The outer region of the nested result is the union of the tissues, plus exactly the gaps the
// report says were closed; both measured by scanlines through the contours, not by CGAL.
TEST(ToothTissueConvention, OuterAreaIsTheUnionPlusTheGapsClosed) {
  const auto surfaces = surfaces_of(test_support::tissue_tooth());
  for (const double tolerance : {0.0, 0.2}) {
    SlicingOptions o = cuts();
    o.gap_tolerance = tolerance;
    const auto r = slice_surfaces_with_report(surfaces, materials, z_frame, o);
    double gaps = 0;
    for (std::size_t i = 0; i < r.slices.slices.size(); ++i) {
      const Slice& out = r.slices.slices[i];
      Slice raw;
      for (std::size_t k = 0; k < surfaces.size(); ++k)
        for (auto& loop : surfaces[k].cut(z_frame, out.height, o.min_area))
          raw.contours.push_back({materials[k], std::move(loop)});
      const double input = union_area(groups_of(raw)), output = union_area(groups_of(out));
      const auto& rep = r.report.slices[i];
      EXPECT_NEAR(output, input + rep.gap_area(), 2e-3) << "slice " << i << " at " << out.height;
      // Exact booleans agree with the scanlines on the outer region itself.
      const Boundary outer = count(out, Boundary::enamel) ? Boundary::enamel : Boundary::dentine;
      EXPECT_NEAR(region_area(out, outer), output, 2e-3) << out.height;
      if (tolerance == 0.0) {
        EXPECT_EQ(rep.gap_area(), 0.0) << out.height;
      }
      gaps += rep.gap_area();
    }
    if (tolerance > 0.0) {
      EXPECT_GT(gaps, 10.0);  // 0.1 mm gaps all round the DEJ and the canal
    }
  }
}

TEST(ToothTissueConvention, CanalLeavingTheRootIsAnOpening) {
  const auto surfaces = surfaces_of(test_support::tissue_tooth());
  const auto r = slice_surfaces_with_report(surfaces, materials, z_frame, cuts());
  ASSERT_NEAR(r.report.slices[0].height, -8.3, 1e-9);
  EXPECT_EQ(r.report.slices[0].canal_openings, 1u);
  EXPECT_GT(r.report.slices[0].opening_area, 0.0);
  const auto P = static_cast<std::size_t>(Material::pulp), D = static_cast<std::size_t>(Material::dentine);
  EXPECT_NEAR(r.report.slices[0].moved[P][D], r.report.slices[0].opening_area, 1e-12);
  EXPECT_EQ(r.report.canal_openings(), 1u);  // above the root's bottom the canal is inside dentine
  EXPECT_NE(r.report.to_text().find("canal opening"), std::string::npos);
  // The canal's outline became the root surface there, the pulp shrunk inside it.
  const Slice& s = r.slices.slices[0];
  ASSERT_EQ(s.contours.size(), 2u);
  EXPECT_GT(region_area(s, Boundary::dentine), region_area(s, Boundary::pulp));
  EXPECT_NO_THROW(validate_slices(r.slices, "result"));
}

TEST(ToothTissueConvention, StrictOrForcedNestedRefusesTissueSurfaces) {
  const auto surfaces = surfaces_of(test_support::tissue_tooth());
  for (const bool strict : {true, false}) {
    SlicingOptions o = cuts();
    o.strict = strict;
    o.convention = Convention::nested;
    try {
      slice_surfaces_with_report(surfaces, materials, z_frame, o);
      ADD_FAILURE() << "accepted tissue surfaces as nested";
    } catch (const io::InputError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find("slice 1 (height -7.8), contour "), std::string::npos) << m;
    }
  }
  SlicingOptions o = cuts();
  o.strict = true;
  o.convention = Convention::tissue;
  EXPECT_THROW(slice_surfaces_with_report(surfaces, materials, z_frame, o), std::invalid_argument);
}

}  // namespace
}  // namespace molar::tooth
