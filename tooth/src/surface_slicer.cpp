// Slicing closed triangle surfaces with CGAL (surface_slicer.hpp).
//
// GCC 12 reports -Wmaybe-uninitialized inside Boost.Graph's edge descriptors as CGAL's slicer
// instantiates them (a false positive in /usr/include); silenced for this file so -Werror builds pass.
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include "molar/tooth/surface_slicer.hpp"

#include <CGAL/AABB_face_graph_triangle_primitive.h>
#include <CGAL/AABB_traits.h>
#include <CGAL/AABB_tree.h>
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/IO/polygon_soup_io.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/Polygon_mesh_processing/orient_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/polygon_soup_to_polygon_mesh.h>
#include <CGAL/Polygon_mesh_processing/repair_polygon_soup.h>
#include <CGAL/Polygon_mesh_processing/triangulate_faces.h>
#include <CGAL/Polygon_mesh_slicer.h>
#include <CGAL/Side_of_triangle_mesh.h>
#include <CGAL/Surface_mesh.h>
#include <CGAL/boost/graph/helpers.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string_view>

#include "molar/io/charconv.hpp"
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

/// The faces' AABB tree and the inside test that shares it (Surface::signed_distance).
struct DistanceQuery {
  using Primitive = CGAL::AABB_face_graph_triangle_primitive<Mesh>;
  using Tree = CGAL::AABB_tree<CGAL::AABB_traits<Kernel, Primitive>>;
  Tree tree;
  CGAL::Side_of_triangle_mesh<Mesh, Kernel, CGAL::Default, Tree> side;
  explicit DistanceQuery(const Mesh& mesh) : tree(faces(mesh).first, faces(mesh).second, mesh), side(tree) {
    tree.accelerate_distance_queries();
  }
};

struct Surface::Impl {
  std::string name;
  Mesh mesh;
  std::unique_ptr<Slicer> slicer;  // builds its AABB tree once
  mutable std::unique_ptr<DistanceQuery> distance;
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
  // often hold quads, and the slicer needs triangles. CGAL splits a quad along its better diagonal
  // and fills a larger face as a hole (triangulate_hole_polyline, exact 3D predicates on the face's
  // own points); a face it cannot split is refused. CGAL's default for larger faces, a constrained
  // Delaunay triangulation projected along the face normal, reached undefined behaviour on
  // near-degenerate faces (Constrained_triangulation_2.h, insert_constraint, with predicates made
  // inconsistent by the rounded projection), so it is not used. Hole filling is cubic in the face
  // size in the worst case, hence the bound.
  constexpr std::size_t max_face_vertices = 256;
  for (auto f : mesh.faces())
    if (CGAL::halfedges_around_face(mesh.halfedge(f), mesh).size() > max_face_vertices)
      throw InputError(name, 0,
                       "a polygon face has more than " + std::to_string(max_face_vertices) + " vertices");
  if (!CGAL::is_triangle_mesh(mesh) &&
      !PMP::triangulate_faces(mesh, CGAL::parameters::use_delaunay_triangulation(false)))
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

/// The whole file, for the readers below (a surface file is read at most once or twice).
std::string file_bytes(const std::string& name) {
  std::ifstream in(name, std::ios::binary);
  if (!in) throw InputError(name, 0, "cannot open surface file");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

/// One line of an OFF file split into blank-separated tokens, with a '#' comment removed.
std::vector<std::string_view> off_tokens(std::string_view line) {
  line = line.substr(0, line.find('#'));
  std::vector<std::string_view> tokens;
  std::size_t i = 0;
  auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; };
  while (i < line.size()) {
    while (i < line.size() && blank(line[i])) ++i;
    const std::size_t b = i;
    while (i < line.size() && !blank(line[i])) ++i;
    if (i > b) tokens.push_back(line.substr(b, i - b));
  }
  return tokens;
}

bool off_integer(std::string_view t, std::int64_t& v) {
  const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

bool off_real(std::string_view t, double& v) {
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  const auto r = io::double_from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(v);
}

/// `.off` as a polygon soup, read here rather than by CGAL's File_scanner_OFF: CGAL converts a
/// facet's vertex count and indices from double to std::size_t unchecked (a negative or huge value is
/// undefined behaviour, File_scanner_OFF.h, scan_facet) and sizes its arrays from the header counts
/// before reading. ASCII only: an optional [ST][C][N]OFF keyword (counts may follow it on the same
/// line), "vertices faces edges", one vertex a line (x y z, further columns such as colours ignored),
/// one face a line ("n i1 ... in", then an optional colour). '#' starts a comment. Every count is
/// checked against what the file holds before anything is sized from it.
void read_off_soup(const std::string& name, std::vector<Point3>& points,
                   std::vector<std::vector<std::size_t>>& polygons) {
  const std::string bytes = file_bytes(name);
  const std::string_view text(bytes);
  std::size_t pos = 0, line_no = 0;
  // The next line that holds a token, or false at the end of the file.
  std::vector<std::string_view> tok;
  auto next = [&]() {
    while (pos < text.size()) {
      std::size_t eol = text.find('\n', pos);
      if (eol == std::string_view::npos) eol = text.size();
      tok = off_tokens(text.substr(pos, eol - pos));
      pos = eol + 1;
      ++line_no;
      if (!tok.empty()) return true;
    }
    return false;
  };
  auto fail = [&](const std::string& what) { throw InputError(name, line_no, what); };
  auto quoted = [](std::string_view t) {
    std::string out = "'";
    for (char c : t.substr(0, 40)) out += (static_cast<unsigned char>(c) < 32 || c == 127) ? '?' : c;
    return out + (t.size() > 40 ? "...'" : "'");
  };
  if (!next()) fail("empty OFF file");
  std::size_t k = 0;
  std::int64_t probe = 0;
  if (!off_integer(tok[0], probe)) {
    std::string_view kw = tok[0];
    if (kw.substr(0, 2) == "ST") kw.remove_prefix(2);
    if (!kw.empty() && kw.front() == 'C') kw.remove_prefix(1);
    if (!kw.empty() && kw.front() == 'N') kw.remove_prefix(1);
    if (kw != "OFF") {
      if (tok[0].find("OFF") != std::string_view::npos)
        fail("OFF variant " + quoted(tok[0]) + " is not supported (3D vertices only)");
      fail("not an OFF file: expected OFF, found " + quoted(tok[0]));
    }
    k = 1;
    if (k < tok.size() && tok[k] == "BINARY")
      fail("binary OFF is not supported (write the file as ASCII OFF)");
  }
  // The three counts, on the keyword line or the lines after it.
  std::int64_t counts[3] = {0, 0, 0};
  const char* const count_names[3] = {"vertex", "face", "edge"};
  for (int c = 0; c < 3; ++c) {
    if (k == tok.size()) {
      if (!next()) fail("unexpected end of file in the OFF header");
      k = 0;
    }
    if (!off_integer(tok[k], counts[c]) || counts[c] < 0)
      fail(std::string("bad OFF ") + count_names[c] + " count " + quoted(tok[k]));
    ++k;
  }
  if (k != tok.size()) fail("unexpected " + quoted(tok[k]) + " after the OFF counts");
  // A vertex line holds at least "0 0 0\n" (6 bytes), a face line at least "1 0\n" (4 bytes).
  const auto nv = static_cast<std::uint64_t>(counts[0]);
  const auto nf = static_cast<std::uint64_t>(counts[1]);
  if (nv > text.size() / 6 || nf > text.size() / 4)
    fail("OFF counts (" + std::to_string(nv) + " vertices, " + std::to_string(nf) +
         " faces) exceed what the file of " + std::to_string(text.size()) + " bytes can hold");
  points.reserve(static_cast<std::size_t>(nv));
  for (std::uint64_t i = 0; i < nv; ++i) {
    if (!next()) fail("unexpected end of file: vertex " + std::to_string(i) + " of " + std::to_string(nv));
    double x[3];
    if (tok.size() < 3) fail("vertex " + std::to_string(i) + " has fewer than 3 coordinates");
    for (int a = 0; a < 3; ++a)
      if (!off_real(tok[static_cast<std::size_t>(a)], x[a]))
        fail("vertex " + std::to_string(i) + ": bad coordinate " + quoted(tok[static_cast<std::size_t>(a)]));
    points.emplace_back(x[0], x[1], x[2]);
  }
  polygons.reserve(static_cast<std::size_t>(nf));
  for (std::uint64_t f = 0; f < nf; ++f) {
    if (!next()) fail("unexpected end of file: face " + std::to_string(f) + " of " + std::to_string(nf));
    std::int64_t n = 0;
    if (!off_integer(tok[0], n) || n < 3 || static_cast<std::uint64_t>(n) > tok.size() - 1)
      fail("face " + std::to_string(f) + ": bad vertex count " + quoted(tok[0]) + " (" +
           std::to_string(tok.size() - 1) + " values follow)");
    std::vector<std::size_t> poly(static_cast<std::size_t>(n));
    for (std::size_t j = 0; j < poly.size(); ++j) {
      std::int64_t v = 0;
      if (!off_integer(tok[j + 1], v) || v < 0 || static_cast<std::uint64_t>(v) >= nv)
        fail("face " + std::to_string(f) + ": bad vertex index " + quoted(tok[j + 1]) + " (" +
             std::to_string(nv) + " vertices)");
      poly[j] = static_cast<std::size_t>(v);
    }
    polygons.push_back(std::move(poly));
  }
}

/// A PLY file is checked by molar's own PLY reader (io/src/read_points.cpp: header grammar, element
/// counts, list lengths and data all within the file) and then against what CGAL's PLY reader
/// (CGAL 5.5, PLY/PLY_reader.h and PLY.h) assumes without checking, before it sees the file:
/// - a "property" line comes after an "element" line (PLY_reader::init calls m_elements.back());
/// - a vertex's x, y and z are scalar float or double (PLY_element::assign(double&) dereferences
///   the result of a failed dynamic_cast otherwise), and a halfedge's source and target are scalar
///   uint (assign is called without has_property when there is no u, v);
/// - an element's count is bounded (an element without properties is looped over its whole count).
/// A face's list length is read unchecked and the list resized to it; molar's reader has checked
/// that every list fits in the file.
void check_ply(const std::string& name) {
  const std::string bytes = file_bytes(name);
  (void)io::read_points_from_buffer(name, bytes, "ply");
  std::istringstream header(bytes);  // read as CGAL does: line by line up to a line "end_header"
  std::string line, element;
  std::vector<std::string> seen;  // property names of the current element
  std::size_t line_no = 0;
  auto fail = [&](const std::string& what) { throw InputError(name, line_no, what); };
  while (std::getline(header, line)) {
    ++line_no;
    std::istringstream ls(line);
    std::string kw;
    if (!(ls >> kw)) continue;
    if (kw == "end_header") break;
    if (kw == "element") {
      std::uint64_t count = 0;
      ls >> element >> count;
      seen.clear();
      if (count > bytes.size())
        fail("element '" + element + "' count " + std::to_string(count) + " exceeds the file size");
    } else if (kw == "property") {
      std::string type, prop;
      ls >> type;
      const bool list = type == "list";
      if (list) ls >> type >> type;  // count type, then item type
      ls >> prop;
      // CGAL looks a property up by name and takes the first one.
      if (std::find(seen.begin(), seen.end(), prop) != seen.end()) continue;
      seen.push_back(prop);
      const bool vertex = element == "vertex" || element == "vertices";
      if (vertex && (prop == "x" || prop == "y" || prop == "z") &&
          (list || (type != "float" && type != "float32" && type != "double" && type != "float64")))
        fail("vertex property " + prop + " must be a float or double, found " + (list ? "a list of " : "") +
             type);
      if (element == "halfedge" && (prop == "source" || prop == "target") &&
          (list || (type != "uint" && type != "uint32")))
        fail("halfedge property " + prop + " must be a uint, found " + (list ? "a list of " : "") + type);
    }
  }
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
  if (ext == ".off") {
    read_off_soup(name, points, polygons);
    ok = true;
  } else {
    if (ext == ".ply") check_ply(name);
    try {
      ok = CGAL::IO::read_polygon_soup(name, points, polygons, CGAL::parameters::verbose(false));
    } catch (const std::exception& e) {
      throw InputError(name, 0, std::string("cannot read surface: ") + e.what());
    }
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

double Surface::signed_distance(const std::array<double, 3>& p) const {
  if (!impl_->distance) impl_->distance = std::make_unique<DistanceQuery>(impl_->mesh);
  const Point3 q(p[0], p[1], p[2]);
  const double d = std::sqrt(impl_->distance->tree.squared_distance(q));
  const auto side = impl_->distance->side(q);
  return side == CGAL::ON_BOUNDED_SIDE ? -d : side == CGAL::ON_BOUNDARY ? 0.0 : d;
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
