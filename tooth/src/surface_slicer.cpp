// Slicing closed triangle surfaces with CGAL (surface_slicer.hpp).
//
// GCC 12 reports -Wmaybe-uninitialized inside Boost.Graph's edge descriptors as CGAL's slicer
// instantiates them (a false positive in /usr/include); silenced for this file so -Werror builds pass.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "molar/tooth/surface_slicer.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Polygon_mesh_slicer.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>
#include <sstream>

#include "molar/io/io.hpp"

namespace molar::tooth {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using Point3 = Kernel::Point_3;
using Mesh = CGAL::Surface_mesh<Point3>;
using Slicer = CGAL::Polygon_mesh_slicer<Mesh, Kernel>;
namespace PMP = CGAL::Polygon_mesh_processing;
using io::InputError;

std::array<double, 3> normalised(std::array<double, 3> a, const std::string& what) {
  const double n = std::sqrt(a[0] * a[0] + a[1] * a[1] + a[2] * a[2]);
  if (!(n > 0.0) || !std::isfinite(n)) throw std::invalid_argument(what + ": zero or non-finite direction");
  return {a[0] / n, a[1] / n, a[2] / n};
}

std::array<double, 3> cross(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

}  // namespace

struct Surface::Impl {
  std::string name;
  Mesh mesh;
  std::unique_ptr<Slicer> slicer;  // builds its AABB tree once
};

Surface::Surface(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
Surface::Surface(Surface&&) noexcept = default;
Surface& Surface::operator=(Surface&&) noexcept = default;
Surface::~Surface() = default;

std::size_t Surface::vertex_count() const { return impl_->mesh.number_of_vertices(); }
std::size_t Surface::face_count() const { return impl_->mesh.number_of_faces(); }
const std::string& Surface::name() const noexcept { return impl_->name; }

namespace {

/// Soup → checked, closed, manifold Surface_mesh. CGAL's soup repair merges the duplicate vertices
/// an STL file repeats per facet; orient_polygon_soup returns false exactly when it had to split a
/// non-manifold vertex or edge, which we refuse rather than slice a surface that has been altered.
Mesh mesh_from_soup(std::vector<Point3>& points, std::vector<std::vector<std::size_t>>& polygons,
                    const std::string& name) {
  if (points.empty() || polygons.empty()) throw InputError(name, 0, "empty surface");
  for (const auto& p : points)
    if (!std::isfinite(p.x()) || !std::isfinite(p.y()) || !std::isfinite(p.z()))
      throw InputError(name, 0, "non-finite vertex coordinate");
  for (const auto& poly : polygons)
    for (std::size_t i : poly)
      if (i >= points.size()) throw InputError(name, 0, "face refers to a missing vertex");
  PMP::repair_polygon_soup(points, polygons);
  if (polygons.empty()) throw InputError(name, 0, "no non-degenerate faces");
  if (!PMP::is_polygon_soup_a_polygon_mesh(polygons)) {
    const std::size_t before = points.size();
    if (!PMP::orient_polygon_soup(points, polygons) || points.size() != before)
      throw InputError(name, 0,
                       "non-manifold surface (an edge shared by more than two faces or a pinched vertex)");
  }
  Mesh mesh;
  PMP::polygon_soup_to_polygon_mesh(points, polygons, mesh);
  if (!mesh.is_valid(false) || mesh.is_empty())
    throw InputError(name, 0, "faces do not form a valid surface");
  // Quad (and other polygon) faces are split into triangles: OFF and PLY files of closed surfaces
  // often hold quads, and the slicer needs triangles. CGAL triangulates each face in its own plane
  // (a quad along its better diagonal); a face it cannot split is refused.
  if (!CGAL::is_triangle_mesh(mesh) && !PMP::triangulate_faces(mesh))
    throw InputError(name, 0, "a polygon face could not be split into triangles");
  if (!CGAL::is_triangle_mesh(mesh)) throw InputError(name, 0, "not a triangle surface");
  std::size_t border = 0;
  for (auto h : mesh.halfedges())
    if (mesh.is_border(h)) ++border;
  if (border > 0)
    throw InputError(name, 0, "surface is not closed (" + std::to_string(border) + " border edges)");
  for (auto v : mesh.vertices())
    if (!CGAL::is_border(v, mesh) && CGAL::halfedges_around_target(v, mesh).size() < 3)
      throw InputError(name, 0, "degenerate vertex with fewer than three faces");
  return mesh;
}

}  // namespace

Surface Surface::load(const std::filesystem::path& file) {
  const std::string name = file.string();
  if (!std::filesystem::is_regular_file(file)) throw InputError(name, 0, "cannot open surface file");
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".stl" && ext != ".off" && ext != ".ply")
    throw InputError(name, 0, "unknown surface format '" + ext + "' (use .stl, .off or .ply)");
  std::vector<Point3> points;
  std::vector<std::vector<std::size_t>> polygons;
  bool ok = false;
  try {
    ok = CGAL::IO::read_polygon_soup(name, points, polygons, CGAL::parameters::verbose(false));
  } catch (const std::exception& e) {
    throw InputError(name, 0, std::string("cannot read surface: ") + e.what());
  }
  if (!ok)
    throw InputError(name, 0, "cannot read surface (malformed or truncated " + ext.substr(1) + " file)");
  auto impl = std::make_unique<Impl>();
  impl->name = name;
  impl->mesh = mesh_from_soup(points, polygons, name);
  impl->slicer = std::make_unique<Slicer>(impl->mesh);
  return Surface(std::move(impl));
}

Surface Surface::from_triangles(const std::vector<std::array<double, 3>>& pts,
                                const std::vector<std::array<std::size_t, 3>>& triangles,
                                const std::string& name) {
  std::vector<Point3> points;
  for (const auto& p : pts) points.emplace_back(p[0], p[1], p[2]);
  std::vector<std::vector<std::size_t>> polygons;
  for (const auto& t : triangles) polygons.push_back({t[0], t[1], t[2]});
  auto impl = std::make_unique<Impl>();
  impl->name = name;
  impl->mesh = mesh_from_soup(points, polygons, name);
  impl->slicer = std::make_unique<Slicer>(impl->mesh);
  return Surface(std::move(impl));
}

std::array<double, 3> Surface::centre() const {
  const auto box = CGAL::bbox_3(impl_->mesh.points().begin(), impl_->mesh.points().end());
  return {0.5 * (box.xmin() + box.xmax()), 0.5 * (box.ymin() + box.ymax()), 0.5 * (box.zmin() + box.zmax())};
}

std::array<double, 2> Surface::height_range(const SliceFrame& frame) const {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (auto v : impl_->mesh.vertices()) {
    const auto& p = impl_->mesh.point(v);
    const double h = (p.x() - frame.origin[0]) * frame.axis[0] + (p.y() - frame.origin[1]) * frame.axis[1] +
                     (p.z() - frame.origin[2]) * frame.axis[2];
    lo = std::min(lo, h);
    hi = std::max(hi, h);
  }
  return {lo, hi};
}

std::vector<std::vector<Point2>> Surface::cut(const SliceFrame& frame, double height, double min_area) const {
  const auto& a = frame.axis;
  // The plane {p : (p − origin)·axis = height}, i.e. a·p − (a·origin + height) = 0.
  const Kernel::Plane_3 plane(a[0], a[1], a[2], -(dot(a, frame.origin) + height));
  std::vector<std::vector<Point3>> polylines;
  (*impl_->slicer)(plane, std::back_inserter(polylines));
  std::vector<std::vector<Point2>> loops;
  for (const auto& line : polylines) {
    if (line.size() < 2 || line.front() != line.back()) {
      std::ostringstream os;
      os << "open contour at height " << height << " (the surface is not closed there)";
      throw InputError(impl_->name, 0, os.str());
    }
    std::vector<Point2> loop;
    for (std::size_t i = 0; i + 1 < line.size(); ++i) {
      const auto& p = line[i];
      const std::array<double, 3> d{p.x() - frame.origin[0], p.y() - frame.origin[1],
                                    p.z() - frame.origin[2]};
      const Point2 q{dot(d, frame.u), dot(d, frame.v)};
      // Merge vertices closer than 1 nm: where the plane passes through a mesh vertex the slicer
      // reports it once per incident edge.
      if (loop.empty() || std::hypot(q[0] - loop.back()[0], q[1] - loop.back()[1]) > 1e-6) loop.push_back(q);
    }
    while (loop.size() > 1 &&
           std::hypot(loop.front()[0] - loop.back()[0], loop.front()[1] - loop.back()[1]) <= 1e-6)
      loop.pop_back();
    if (loop.size() < 3) continue;
    const double area = std::abs(signed_area(loop));
    if (!std::isfinite(area)) {
      // Not silently dropped as "small": a loop 1e300 across has an area no double holds.
      std::ostringstream os;
      os << "the cut at height " << height
         << " has a contour whose area is not finite (coordinates too large "
         << "for double arithmetic)";
      throw InputError(impl_->name, 0, os.str());
    }
    if (area >= min_area) loops.push_back(std::move(loop));
  }
  return loops;
}

SliceFrame frame_from_axis(const std::array<double, 3>& direction, const std::array<double, 3>& origin) {
  SliceFrame f;
  f.origin = origin;
  f.axis = normalised(direction, "slicing axis");
  // Start u from the coordinate axis least aligned with the slicing direction.
  std::size_t k = 0;
  for (std::size_t i = 1; i < 3; ++i)
    if (std::abs(f.axis[i]) < std::abs(f.axis[k])) k = i;
  std::array<double, 3> e{0, 0, 0};
  e[k] = 1;
  const double d = dot(e, f.axis);
  f.u = normalised({e[0] - d * f.axis[0], e[1] - d * f.axis[1], e[2] - d * f.axis[2]}, "u");
  f.v = cross(f.axis, f.u);
  return f;
}

SliceFrame frame_from_teeth_axes(const std::filesystem::path& file, const std::string& tooth) {
  std::ifstream in(file);
  if (!in) throw InputError(file.string(), 0, "cannot open");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::parse_error& e) {
    throw InputError(file.string(), 0, std::string("malformed JSON: ") + e.what());
  }
  if (!j.is_object() || !j.contains(tooth)) throw InputError(file.string(), 0, "no tooth \"" + tooth + "\"");
  const auto& t = j[tooth];
  auto vec = [&](const char* key) {
    if (!t.is_object() || !t.contains(key) || !t[key].is_array() || t[key].size() != 3)
      throw InputError(file.string(), 0,
                       "tooth \"" + tooth + "\": \"" + key + "\" must be an array of 3 numbers");
    std::array<double, 3> a{};
    for (std::size_t i = 0; i < 3; ++i) {
      if (!t[key][i].is_number())
        throw InputError(file.string(), 0, "tooth \"" + tooth + "\": non-numeric \"" + key + "\"");
      a[i] = t[key][i].get<double>();
    }
    return a;
  };
  const auto c = vec("c"), x = vec("x"), z = vec("z");
  SliceFrame f;
  f.origin = c;
  try {
    f.axis = normalised({z[0] - c[0], z[1] - c[1], z[2] - c[2]}, "z axis");
    const std::array<double, 3> ux{x[0] - c[0], x[1] - c[1], x[2] - c[2]};
    const double d = dot(ux, f.axis);
    f.u = normalised({ux[0] - d * f.axis[0], ux[1] - d * f.axis[1], ux[2] - d * f.axis[2]}, "x axis");
  } catch (const std::invalid_argument& e) {
    throw InputError(file.string(), 0, "tooth \"" + tooth + "\": " + e.what());
  }
  f.v = cross(f.axis, f.u);  // right-handed even where the file's own axes are not
  return f;
}

std::vector<double> cut_heights(double lo, double hi, const SlicingOptions& o) {
  auto fail = [](const std::string& why) { throw SlicingError(why); };
  auto num = [](double x) {
    std::ostringstream os;
    os << std::setprecision(6) << x;
    return os.str();
  };
  if (!(o.spacing > 0.0) || !std::isfinite(o.spacing)) fail("spacing must be a positive finite number");
  if (o.start && !std::isfinite(*o.start)) fail("start height must be finite");
  if (!std::isfinite(lo) || !std::isfinite(hi) || !std::isfinite(hi - lo))
    fail("the surfaces' extent along the axis is not finite (" + num(lo) + " to " + num(hi) +
         " mm): coordinates too large");
  // Every height is first + i·spacing with an integer i, from one fixed origin; never by repeated
  // addition, which stops changing once spacing is below one ulp of the height (an endless loop).
  // The number of cuts is known, and bounded, before anything is allocated.
  double first = 0.0, i_lo = 0.0, i_hi = 0.0;  // cut indices i_lo ≤ i < i_hi (as doubles: may be huge)
  if (o.start) {
    first = *o.start;
    // Cuts strictly inside (lo, hi): i > (lo − first)/spacing and i < (hi − first)/spacing.
    i_lo = std::max(0.0, std::floor((lo - first) / o.spacing) + 1.0);
    i_hi = std::ceil((hi - first) / o.spacing);
    if (!std::isfinite(i_lo) || !std::isfinite(i_hi))
      fail("start " + num(first) + " mm is too far from the surfaces' extent (" + num(lo) + " to " + num(hi) +
           " mm) for spacing " + num(o.spacing) + " mm");
    // Rounding in the divisions may put the end indices one off: fix them on the heights themselves.
    // (A bounded number of steps: where spacing is below one ulp nothing changes, and the check on
    // strictly increasing heights below reports it.)
    for (int step = 0; step < 2 && i_lo > 0.0 && first + (i_lo - 1.0) * o.spacing > lo; ++step) i_lo -= 1.0;
    for (int step = 0; step < 2 && i_lo < i_hi && first + i_lo * o.spacing <= lo; ++step) i_lo += 1.0;
    for (int step = 0; step < 2 && i_hi > i_lo && first + (i_hi - 1.0) * o.spacing >= hi; ++step) i_hi -= 1.0;
    i_hi = std::max(i_hi, i_lo);
  } else {
    const double n = std::floor((hi - lo) / o.spacing);
    first = lo + 0.5 * ((hi - lo) - (n - 1.0) * o.spacing);
    i_lo = 0.0;
    i_hi = std::max(n, 0.0);
  }
  double count = i_hi - i_lo;
  if (o.count) count = std::min(count, static_cast<double>(*o.count));
  if (!(count <= static_cast<double>(o.max_slices))) {
    fail("extent " + num(lo) + " to " + num(hi) + " mm along the axis at spacing " + num(o.spacing) +
         " mm needs " + num(count) + " cuts, more than the limit of " + std::to_string(o.max_slices) +
         " (--max-slices raises it; a stray part far from the tooth also stretches the extent)");
  }
  std::vector<double> h;
  h.reserve(static_cast<std::size_t>(count));
  for (std::size_t k = 0; k < static_cast<std::size_t>(count); ++k) {
    const double z = first + (i_lo + static_cast<double>(k)) * o.spacing;
    if (!(z > lo && z < hi)) continue;  // rounding at the ends (the cut would only graze the surface)
    if (!h.empty() && !(z > h.back()))
      fail("spacing " + num(o.spacing) + " mm is below the resolution of doubles at height " + num(z) +
           " mm (consecutive cuts coincide)");
    h.push_back(z);
  }
  return h;
}

namespace {

/// Orients loops of one boundary: counter-clockwise at even nesting depth, clockwise at odd.
void orient_by_depth(std::vector<Contour>& contours) {
  using P = Kernel::Point_2;
  std::vector<std::vector<P>> polys;
  for (const auto& c : contours) {
    polys.emplace_back();
    for (const auto& p : c.points) polys.back().emplace_back(p[0], p[1]);
  }
  for (std::size_t i = 0; i < contours.size(); ++i) {
    std::size_t depth = 0;
    for (std::size_t j = 0; j < contours.size(); ++j)
      if (j != i && contours[j].boundary == contours[i].boundary &&
          CGAL::bounded_side_2(polys[j].begin(), polys[j].end(), polys[i].front(), Kernel()) ==
              CGAL::ON_BOUNDED_SIDE)
        ++depth;
    const bool ccw = signed_area(contours[i].points) > 0;
    if (ccw != (depth % 2 == 0)) std::reverse(contours[i].points.begin(), contours[i].points.end());
  }
}

}  // namespace

SlicingResult slice_surfaces_with_report(const std::vector<Surface>& surfaces,
                                         const std::vector<Boundary>& boundaries, const SliceFrame& frame,
                                         const SlicingOptions& options) {
  if (options.strict && options.convention == Convention::tissue)
    throw std::invalid_argument(
        "slice_surfaces: strict slicing takes the input as nested; it cannot be tissue");
  if (surfaces.empty() || surfaces.size() != boundaries.size())
    throw std::invalid_argument("slice_surfaces: one boundary per surface");
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (const auto& s : surfaces) {
    const auto r = s.height_range(frame);
    lo = std::min(lo, r[0]);
    hi = std::max(hi, r[1]);
  }
  SliceSet set;
  set.frame = frame;
  for (std::size_t i = 0; i < surfaces.size(); ++i)
    set.source += (i ? ", " : "") + std::filesystem::path(surfaces[i].name()).filename().string();
  std::string names;  // full paths, for messages
  for (std::size_t i = 0; i < surfaces.size(); ++i) names += (i ? ", " : "") + surfaces[i].name();
  std::vector<double> heights;
  try {
    heights = cut_heights(lo, hi, options);
  } catch (const SlicingError& e) {
    throw InputError(names, 0, e.what());
  }
  if (heights.empty()) throw InputError(names, 0, "no cut falls inside the surface's extent along the axis");
  for (double z : heights) {
    Slice slice;
    slice.height = z;
    for (std::size_t i = 0; i < surfaces.size(); ++i) {
      Boundary b = boundaries[i];
      if (b == Boundary::enamel && options.cej && z < *options.cej) b = Boundary::dentine;
      for (auto& loop : surfaces[i].cut(frame, z, options.min_area))
        slice.contours.push_back({b, std::move(loop)});
    }
    orient_by_depth(slice.contours);
    set.slices.push_back(std::move(slice));
  }
  if (set.contour_count() == 0 && !options.allow_empty) {
    std::ostringstream os;
    os << "no contour of area at least " << options.min_area << " mm² in any of the " << heights.size()
       << " cuts (heights " << heights.front() << " to " << heights.back()
       << " mm); an empty slice file is written only when asked for (--allow-empty)";
    throw InputError(names, 0, os.str());
  }
  SlicingReport report;
  report.requested = options.convention;
  report.strict = options.strict;
  report.used = options.strict ? Convention::nested : options.convention;
  std::vector<std::optional<Convention>> votes(set.slices.size());
  if (!options.strict) {
    for (std::size_t i = 0; i < set.slices.size(); ++i) {
      votes[i] = judge_slice(set, i, names);
      if (votes[i] == Convention::tissue) ++report.tissue_votes;
      if (votes[i] == Convention::nested) ++report.nested_votes;
    }
    if (options.convention == Convention::automatic)
      report.used = report.tissue_votes > 0 ? Convention::tissue : Convention::nested;
  }
  TissueOptions t;
  t.gap_tolerance = options.gap_tolerance;
  t.margin = options.margin;
  t.min_area = options.min_area;
  report.slices.resize(set.slices.size());
  for (std::size_t i = 0; i < set.slices.size(); ++i) {
    auto& r = report.slices[i];
    if (report.used == Convention::tissue) {
      set.slices[i] = reconcile_slice(set, i, t, r, names);
      orient_by_depth(set.slices[i].contours);
    } else {
      r.slice = i;
      r.height = set.slices[i].height;
    }
    r.vote = votes[i];
  }
  validate_slices(set, names);
  return {std::move(set), std::move(report)};
}

SliceSet slice_surfaces(const std::vector<Surface>& surfaces, const std::vector<Boundary>& boundaries,
                        const SliceFrame& frame, const SlicingOptions& options) {
  return slice_surfaces_with_report(surfaces, boundaries, frame, options).slices;
}

}  // namespace molar::tooth
