// The slice file: JSON reading, writing and validation (slices.hpp, tooth/README.md).
#include "molar/tooth/slices.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2_algorithms.h>
#include <CGAL/intersections.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <sstream>
#include <utility>

#include "molar/io/io.hpp"

namespace molar::tooth {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPoint = Kernel::Point_2;
using CgalSegment = Kernel::Segment_2;
using io::InputError;
using nlohmann::json;

constexpr int format_version = 1;

std::string where(std::size_t slice, double height) {
  std::ostringstream os;
  os << "slice " << slice << " (height " << height << ")";
  return os.str();
}

std::string where(std::size_t slice, double height, std::size_t contour, Boundary b) {
  std::ostringstream os;
  os << where(slice, height) << ", contour " << contour << " (" << boundary_name(b) << ")";
  return os.str();
}

std::vector<CgalPoint> to_cgal(const std::vector<Point2>& pts) {
  std::vector<CgalPoint> out;
  out.reserve(pts.size());
  for (const auto& p : pts) out.emplace_back(p[0], p[1]);
  return out;
}

/// The first pair (a, b), a < b in lexicographic order, of contours whose boundaries share a point
/// (crossing or touching), or nullopt. One sweep over all edges of the slice along x: edges sorted
/// by the left end of their x-interval, an active list of the edges whose interval still reaches
/// the sweep position, and CGAL's exact segment test on active pairs of different contours whose
/// y-intervals overlap. Boxes are min/max of the coordinates (exact), the test uses exact
/// predicates, so touching contours are found exactly. The active list holds the edges a vertical
/// line meets — a few per contour for digitised contours — so the cost is O(n log n) for the sort
/// plus O(n · active); the pairwise test it replaces took 29.5 s for two concentric 200k-vertex
/// contours.
std::optional<std::pair<std::size_t, std::size_t>> first_meeting_pair(
    const std::vector<std::vector<CgalPoint>>& polys) {
  struct Edge {
    double x0, x1, y0, y1;
    std::uint32_t contour, index;
  };
  std::vector<Edge> edges;
  std::size_t total = 0;
  for (const auto& p : polys) total += p.size();
  edges.reserve(total);
  for (std::size_t c = 0; c < polys.size(); ++c) {
    const auto& p = polys[c];
    for (std::size_t i = 0; i < p.size(); ++i) {
      const auto& a = p[i];
      const auto& b = p[(i + 1) % p.size()];
      edges.push_back({std::min(a.x(), b.x()), std::max(a.x(), b.x()), std::min(a.y(), b.y()),
                       std::max(a.y(), b.y()), static_cast<std::uint32_t>(c), static_cast<std::uint32_t>(i)});
    }
  }
  std::sort(edges.begin(), edges.end(), [](const Edge& a, const Edge& b) { return a.x0 < b.x0; });
  auto segment = [&](const Edge& e) {
    const auto& p = polys[e.contour];
    return CgalSegment(p[e.index], p[(e.index + 1) % p.size()]);
  };
  std::set<std::pair<std::size_t, std::size_t>> met;
  std::vector<std::size_t> active;
  for (std::size_t k = 0; k < edges.size(); ++k) {
    const Edge& e = edges[k];
    std::size_t kept = 0;
    for (std::size_t a : active) {
      const Edge& f = edges[a];
      if (f.x1 < e.x0) continue;  // left behind by the sweep: drop
      active[kept++] = a;
      if (f.contour == e.contour || f.y1 < e.y0 || e.y1 < f.y0) continue;
      const std::pair<std::size_t, std::size_t> pair{std::min(f.contour, e.contour),
                                                     std::max(f.contour, e.contour)};
      if (met.count(pair)) continue;
      if (CGAL::do_intersect(segment(f), segment(e))) met.insert(pair);
    }
    active.resize(kept);
    active.push_back(k);
  }
  if (met.empty()) return std::nullopt;
  return *met.begin();
}

/// Even–odd membership of point p in the region bounded by the given contours.
bool inside_region(const CgalPoint& p, const std::vector<const std::vector<CgalPoint>*>& contours) {
  bool inside = false;
  for (const auto* c : contours)
    if (CGAL::bounded_side_2(c->begin(), c->end(), p, Kernel()) == CGAL::ON_BOUNDED_SIDE) inside = !inside;
  return inside;
}

std::size_t line_of_offset(const std::string& text, std::size_t offset) {
  offset = std::min(offset, text.size());
  return 1 + static_cast<std::size_t>(
                 std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(offset), '\n'));
}

std::array<double, 3> read_vec3(const json& j, const char* key, const std::string& file) {
  if (!j.contains(key)) throw InputError(file, 0, std::string("frame: missing \"") + key + "\"");
  const json& a = j.at(key);
  if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number())
    throw InputError(file, 0, std::string("frame: \"") + key + "\" must be an array of 3 numbers");
  return {a[0].get<double>(), a[1].get<double>(), a[2].get<double>()};
}

double dot(const std::array<double, 3>& a, const std::array<double, 3>& b) {
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

}  // namespace

std::string_view boundary_name(Boundary b) noexcept {
  switch (b) {
    case Boundary::enamel:
      return "enamel";
    case Boundary::dentine:
      return "dentine";
    case Boundary::pulp:
      return "pulp";
  }
  return "unknown";
}

std::optional<Boundary> parse_boundary(std::string_view name) noexcept {
  if (name == "enamel") return Boundary::enamel;
  if (name == "dentine") return Boundary::dentine;
  if (name == "pulp") return Boundary::pulp;
  return std::nullopt;
}

std::array<double, 3> SliceFrame::to_world(double x, double y, double h) const noexcept {
  return {origin[0] + x * u[0] + y * v[0] + h * axis[0], origin[1] + x * u[1] + y * v[1] + h * axis[1],
          origin[2] + x * u[2] + y * v[2] + h * axis[2]};
}

std::size_t SliceSet::contour_count() const noexcept {
  std::size_t n = 0;
  for (const auto& s : slices) n += s.contours.size();
  return n;
}

std::size_t SliceSet::point_count() const noexcept {
  std::size_t n = 0;
  for (const auto& s : slices)
    for (const auto& c : s.contours) n += c.points.size();
  return n;
}

double signed_area(const std::vector<Point2>& polygon) noexcept {
  // Relative to the first vertex: the shoelace products then scale with the contour's extent, not
  // with its distance from the origin (a 1 mm contour at 1e200 would overflow otherwise).
  double twice = 0.0;
  const std::size_t n = polygon.size();
  if (n == 0) return 0.0;
  const auto& o = polygon[0];
  for (std::size_t i = 1; i + 1 < n; ++i) {
    const double px = polygon[i][0] - o[0], py = polygon[i][1] - o[1];
    const double qx = polygon[i + 1][0] - o[0], qy = polygon[i + 1][1] - o[1];
    twice += px * qy - qx * py;
  }
  return 0.5 * twice;
}

double perimeter(const std::vector<Point2>& polygon) noexcept {
  double len = 0.0;
  const std::size_t n = polygon.size();
  for (std::size_t i = 0; i < n; ++i) {
    const auto& p = polygon[i];
    const auto& q = polygon[(i + 1) % n];
    len += std::hypot(q[0] - p[0], q[1] - p[1]);
  }
  return len;
}

std::string contour_location(const SliceSet& set, std::size_t slice, std::size_t contour) {
  const Slice& s = set.slices.at(slice);
  return where(slice, s.height, contour, s.contours.at(contour).boundary);
}

void validate_slices(const SliceSet& set, const std::string& file) {
  if (set.slices.empty()) throw InputError(file, 0, "no slices");
  for (std::size_t s = 0; s < set.slices.size(); ++s) {
    const Slice& slice = set.slices[s];
    if (!std::isfinite(slice.height))
      throw InputError(file, 0, where(s, slice.height) + ": height is not finite");
    if (s > 0 && !(slice.height > set.slices[s - 1].height))
      throw InputError(file, 0,
                       where(s, slice.height) + ": heights must strictly increase (previous " +
                           where(s - 1, set.slices[s - 1].height) + ")");
    std::vector<std::vector<CgalPoint>> polys;
    polys.reserve(slice.contours.size());
    for (std::size_t c = 0; c < slice.contours.size(); ++c) {
      const Contour& contour = slice.contours[c];
      const std::string at = where(s, slice.height, c, contour.boundary);
      if (contour.points.size() < 3) throw InputError(file, 0, at + ": fewer than 3 vertices");
      for (std::size_t i = 0; i < contour.points.size(); ++i) {
        const auto& p = contour.points[i];
        if (!std::isfinite(p[0]) || !std::isfinite(p[1]))
          throw InputError(file, 0, at + ": vertex " + std::to_string(i) + " is not finite");
        const auto& q = contour.points[(i + 1) % contour.points.size()];
        if (p == q)
          throw InputError(file, 0, at + ": vertex " + std::to_string(i) + " repeats the next vertex");
      }
      polys.push_back(to_cgal(contour.points));
      if (!CGAL::is_simple_2(polys.back().begin(), polys.back().end(), Kernel()))
        throw InputError(file, 0, at + ": self-intersecting");
      const double area = signed_area(contour.points);
      if (!std::isfinite(area) || !std::isfinite(perimeter(contour.points)))
        throw InputError(
            file, 0, at + ": area or perimeter is not finite (coordinates too large for double arithmetic)");
      if (area == 0.0) throw InputError(file, 0, at + ": zero area");
    }
    if (const auto meet = first_meeting_pair(polys)) {
      const auto [a, b] = *meet;
      throw InputError(file, 0,
                       where(s, slice.height, b, slice.contours[b].boundary) +
                           ": crosses or touches contour " + std::to_string(a) + " (" +
                           std::string(boundary_name(slice.contours[a].boundary)) + ")");
    }
    // Nesting: pulp inside dentine inside enamel, wherever the slice holds both boundaries.
    auto of = [&](Boundary b) {
      std::vector<const std::vector<CgalPoint>*> out;
      for (std::size_t c = 0; c < polys.size(); ++c)
        if (slice.contours[c].boundary == b) out.push_back(&polys[c]);
      return out;
    };
    const auto enamel = of(Boundary::enamel);
    const auto dentine = of(Boundary::dentine);
    for (std::size_t c = 0; c < polys.size(); ++c) {
      const Boundary b = slice.contours[c].boundary;
      const CgalPoint& p = polys[c].front();
      if (b == Boundary::pulp && !dentine.empty() && !inside_region(p, dentine))
        throw InputError(file, 0, where(s, slice.height, c, b) + ": pulp contour lies outside the dentine");
      if (b != Boundary::enamel && !enamel.empty() && !inside_region(p, enamel))
        throw InputError(file, 0,
                         where(s, slice.height, c, b) + ": " + std::string(boundary_name(b)) +
                             " contour lies outside the enamel");
    }
  }
}

SliceSet parse_slices(const std::string& text, const std::string& file) {
  json j;
  try {
    j = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InputError(file, line_of_offset(text, e.byte == 0 ? 0 : e.byte - 1),
                     "malformed JSON: " + std::string(e.what()));
  } catch (const json::exception& e) {  // e.g. a number out of range
    throw InputError(file, 0, "malformed JSON: " + std::string(e.what()));
  }
  // Field types are checked before any get<>(): a wrong type would otherwise surface as a raw
  // nlohmann type_error naming neither the file nor the field.
  if (!j.is_object() || !j.contains("format"))
    throw InputError(file, 1, "not a molar slice file (expected \"format\": \"molar-slices\")");
  if (!j["format"].is_string())
    throw InputError(file, 0,
                     "field \"format\" must be the string \"molar-slices\", not " + j["format"].dump());
  if (j["format"].get<std::string>() != "molar-slices")
    throw InputError(file, 1, "not a molar slice file (expected \"format\": \"molar-slices\")");
  if (!j.contains("version") || !j["version"].is_number_integer())
    throw InputError(file, 0, "missing integer \"version\"");
  // Compared as JSON numbers, not through get<int>(), which truncates 4294967297 to 1.
  if (j["version"] != format_version)
    throw InputError(file, 0,
                     "unsupported version " + j["version"].dump() + " (this molar reads version " +
                         std::to_string(format_version) + ")");
  SliceSet set;
  try {
    if (j.contains("units") && !j["units"].is_string())
      throw InputError(file, 0, "field \"units\" must be a string, not " + j["units"].dump());
    set.units = j.value("units", std::string("mm"));
    if (set.units != "mm") throw InputError(file, 0, "units must be \"mm\", not \"" + set.units + "\"");
    if (j.contains("source") && !j["source"].is_string())
      throw InputError(file, 0, "field \"source\" must be a string, not " + j["source"].dump());
    set.source = j.value("source", std::string());
    if (j.contains("frame")) {
      const json& f = j.at("frame");
      set.frame.origin = read_vec3(f, "origin", file);
      set.frame.u = read_vec3(f, "u", file);
      set.frame.v = read_vec3(f, "v", file);
      set.frame.axis = read_vec3(f, "axis", file);
      const auto& F = set.frame;
      const double tol = 1e-9;
      const bool orthonormal = std::abs(dot(F.u, F.u) - 1) < tol && std::abs(dot(F.v, F.v) - 1) < tol &&
                               std::abs(dot(F.axis, F.axis) - 1) < tol && std::abs(dot(F.u, F.v)) < tol &&
                               std::abs(dot(F.u, F.axis)) < tol && std::abs(dot(F.v, F.axis)) < tol;
      const std::array<double, 3> uxv{F.u[1] * F.v[2] - F.u[2] * F.v[1], F.u[2] * F.v[0] - F.u[0] * F.v[2],
                                      F.u[0] * F.v[1] - F.u[1] * F.v[0]};
      if (!orthonormal || dot(uxv, F.axis) < 0)
        throw InputError(file, 0, "frame: u, v, axis must be orthonormal and right-handed");
    }
    if (!j.contains("slices") || !j["slices"].is_array())
      throw InputError(file, 0, "missing \"slices\" array");
    const json& slices = j["slices"];
    for (std::size_t s = 0; s < slices.size(); ++s) {
      const json& js = slices[s];
      if (!js.is_object() || !js.contains("height") || !js["height"].is_number())
        throw InputError(file, 0, "slice " + std::to_string(s) + ": missing numeric \"height\"");
      Slice slice;
      slice.height = js["height"].get<double>();
      if (!js.contains("contours") || !js["contours"].is_array())
        throw InputError(file, 0, where(s, slice.height) + ": missing \"contours\" array");
      const json& contours = js["contours"];
      for (std::size_t c = 0; c < contours.size(); ++c) {
        const json& jc = contours[c];
        const std::string at0 = where(s, slice.height) + ", contour " + std::to_string(c);
        if (!jc.is_object() || !jc.contains("boundary") || !jc["boundary"].is_string())
          throw InputError(file, 0, at0 + ": missing \"boundary\"");
        const auto boundary = parse_boundary(jc["boundary"].get<std::string>());
        if (!boundary)
          throw InputError(file, 0,
                           at0 + ": unknown boundary \"" + jc["boundary"].get<std::string>() +
                               "\" (enamel, dentine or pulp)");
        Contour contour;
        contour.boundary = *boundary;
        const std::string at = where(s, slice.height, c, *boundary);
        if (!jc.contains("points") || !jc["points"].is_array())
          throw InputError(file, 0, at + ": missing \"points\" array");
        for (const json& jp : jc["points"]) {
          if (!jp.is_array() || jp.size() != 2 || !jp[0].is_number() || !jp[1].is_number())
            throw InputError(file, 0, at + ": a point must be [x, y]");
          contour.points.push_back({jp[0].get<double>(), jp[1].get<double>()});
        }
        // A closed contour repeats its first vertex last (as a GeoJSON linear ring, RFC 7946 §3.1.6).
        if (contour.points.size() < 2 || contour.points.front() != contour.points.back())
          throw InputError(file, 0, at + ": not closed (the last point must repeat the first)");
        contour.points.pop_back();
        slice.contours.push_back(std::move(contour));
      }
      set.slices.push_back(std::move(slice));
    }
  } catch (const json::exception& e) {
    throw InputError(file, 0, std::string("malformed slice file: ") + e.what());
  }
  validate_slices(set, file);
  return set;
}

SliceSet read_slices(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, "cannot open");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  return parse_slices(buffer.str(), file.string());
}

std::string slices_to_json(const SliceSet& set) {
  // Hand-formatted rather than json::dump so that each contour's points stay on one line (files stay
  // diffable and a few hundred kB) while every double is printed with 17 significant digits.
  std::ostringstream os;
  os << std::setprecision(17);
  auto vec = [&](const std::array<double, 3>& a) {
    os << '[' << a[0] << ", " << a[1] << ", " << a[2] << ']';
  };
  os << "{\n  \"format\": \"molar-slices\",\n  \"version\": " << format_version << ",\n";
  os << "  \"units\": " << json(set.units).dump() << ",\n";
  os << "  \"source\": " << json(set.source).dump() << ",\n";
  os << "  \"frame\": {\"origin\": ";
  vec(set.frame.origin);
  os << ", \"u\": ";
  vec(set.frame.u);
  os << ", \"v\": ";
  vec(set.frame.v);
  os << ", \"axis\": ";
  vec(set.frame.axis);
  os << "},\n  \"slices\": [";
  for (std::size_t s = 0; s < set.slices.size(); ++s) {
    const Slice& slice = set.slices[s];
    os << (s ? "," : "") << "\n    {\"height\": " << slice.height << ", \"contours\": [";
    for (std::size_t c = 0; c < slice.contours.size(); ++c) {
      const Contour& contour = slice.contours[c];
      os << (c ? "," : "") << "\n      {\"boundary\": \"" << boundary_name(contour.boundary)
         << "\", \"points\": [";
      for (std::size_t i = 0; i <= contour.points.size(); ++i) {
        const auto& p = contour.points[i % contour.points.size()];
        os << (i ? ", " : "") << '[' << p[0] << ", " << p[1] << ']';
      }
      os << "]}";
    }
    os << (slice.contours.empty() ? "]}" : "\n    ]}");
  }
  os << "\n  ]\n}\n";
  return os.str();
}

void write_slices(const std::filesystem::path& file, const SliceSet& set) {
  const std::string text = slices_to_json(set);
  io::write_atomically(file, [&](std::ostream& os) { os << text; });
}

}  // namespace molar::tooth
