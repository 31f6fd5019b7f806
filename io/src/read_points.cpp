/// \file read_points.cpp
/// Point readers: .xyz, TetGen .node, .off, .ply (ASCII and binary). Each is a function over the
/// whole file in memory; every index into the buffer is checked against its size.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "molar/io/mesh.hpp"
#include "molar/io/points.hpp"
#include "scan.hpp"

namespace molar::io {
namespace detail {
namespace {

/// Names a coordinate in an error message, lazily (see Scanner::require).
auto vertex_what(const char* axis, std::uint64_t i) {
  return [axis, i] { return std::string(axis) + " coordinate of vertex " + std::to_string(i); };
}

/// An integer label read as a real (PLY property, TetGen attribute): integer-valued and in range.
bool label_of(double v, std::int32_t& out) {
  if (!(v == std::floor(v)) || v < std::numeric_limits<std::int32_t>::min() ||
      v > std::numeric_limits<std::int32_t>::max())
    return false;
  out = static_cast<std::int32_t>(v);
  return true;
}

/// `.xyz`: x y z per line; '#' comments and blank lines ignored. The rules, in order:
/// - a first line holding a single integer is the point count (CGAL's XYZ allows it); the file
///   must then hold exactly that many points;
/// - the first point line fixes the columns: with exactly 4 (x y z label) the 4th column is an
///   integer label of every point and every point line must have 4 columns; with 3, or 5 and more
///   (normals, colours, the tooth's x y z slice boundary contour), columns after z are ignored.
PointSet read_xyz(std::string_view name, std::string_view bytes, ReadReport* report) {
  Scanner s(name, bytes, true, 1, report);
  PointSet points;
  std::optional<std::uint64_t> declared;
  std::size_t declared_line = 0;
  {
    Scanner probe = s;
    std::int64_t count = 0;
    if (!probe.at_end() && parse_int(probe.token(), count) && probe.at_line_end() && count >= 0) {
      declared = static_cast<std::uint64_t>(count);
      declared_line = probe.line();
      s = probe;
      s.next_line();
    }
  }
  bool labelled = false;
  {
    Scanner probe = s;
    int columns = 0;
    if (!probe.at_end())
      while (!probe.token_in_line().empty()) ++columns;
    labelled = columns == 4;
  }
  points.reserve(safe_reserve(declared.value_or(bytes.size() / 24), bytes.size(), 6));
  if (labelled) points.labels.reserve(points.xyz.capacity() / 3);
  while (!s.at_end()) {
    std::uint64_t i = points.size();
    double x = s.coordinate(false, vertex_what("x", i));
    double y = s.coordinate(true, vertex_what("y", i));
    double z = s.coordinate(true, vertex_what("z", i));
    points.push_back(x, y, z);
    if (labelled) {
      std::int64_t label = s.integer(true, [i] {
        return "label of point " + std::to_string(i) +
               " (the first point line has 4 columns, x y z label, so the 4th column is an integer label)";
      });
      if (label < std::numeric_limits<std::int32_t>::min() ||
          label > std::numeric_limits<std::int32_t>::max())
        s.fail("label " + std::to_string(label) + " of point " + std::to_string(i) +
               " is outside 32-bit range");
      points.labels.push_back(static_cast<std::int32_t>(label));
      if (!s.at_line_end())
        s.fail("point " + std::to_string(i) +
               " has more than 4 columns; the first point line has 4 (x y z label)");
    }
    s.next_line();
  }
  if (points.empty()) {
    s.token();  // moves the error line to the end of the file
    s.fail("no points");
  }
  if (declared && *declared != points.size())
    s.fail_at(declared_line, "the first line declares " + std::to_string(*declared) +
                                 " points, the file has " + std::to_string(points.size()));
  return points;
}

/// `.off`: an optional OFF/COFF/NOFF/CNOFF keyword, then "vertices faces edges", then one vertex a
/// line (extra columns such as colours ignored). Faces are not read.
PointSet read_off(std::string_view name, std::string_view bytes, ReadReport* report) {
  Scanner s(name, bytes, true, 1, report);
  std::string_view first = s.require(false, "OFF header");
  std::uint64_t n = 0;
  std::int64_t probe = 0;
  if (parse_int(first, probe)) {
    // Headerless variant: the counts come first.
    if (probe < 0) s.fail("negative vertex count");
    n = static_cast<std::uint64_t>(probe);
  } else {
    bool off = first.size() >= 3 && first.substr(first.size() - 3) == "OFF";
    if (!off) s.fail("not an OFF file: expected OFF, found " + quoted(first));
    if (first.find('4') != std::string_view::npos || first.front() == 'n')
      s.fail("OFF variant " + quoted(first) + " is not supported (3D vertices only)");
    n = s.count(false, "vertex count");
  }
  s.count(false, "face count");
  s.count(false, "edge count");
  if (n == 0) s.fail("no points");
  PointSet points;
  points.reserve(safe_reserve(n, bytes.size(), 6));
  for (std::uint64_t i = 0; i < n; ++i) {
    double x = s.coordinate(false, [&] { return vertex_what("x", i)() + " of " + std::to_string(n); });
    double y = s.coordinate(true, vertex_what("y", i));
    double z = s.coordinate(true, vertex_what("z", i));
    points.push_back(x, y, z);
    s.next_line();
  }
  return points;
}

// ---- PLY -------------------------------------------------------------------------------------

enum class PlyKind { signed_int, unsigned_int, real };
struct PlyType {
  std::size_t size = 0;
  PlyKind kind = PlyKind::real;
};

std::optional<PlyType> ply_type(std::string_view t) {
  if (t == "char" || t == "int8") return PlyType{1, PlyKind::signed_int};
  if (t == "uchar" || t == "uint8") return PlyType{1, PlyKind::unsigned_int};
  if (t == "short" || t == "int16") return PlyType{2, PlyKind::signed_int};
  if (t == "ushort" || t == "uint16") return PlyType{2, PlyKind::unsigned_int};
  if (t == "int" || t == "int32") return PlyType{4, PlyKind::signed_int};
  if (t == "uint" || t == "uint32") return PlyType{4, PlyKind::unsigned_int};
  if (t == "float" || t == "float32") return PlyType{4, PlyKind::real};
  if (t == "double" || t == "float64") return PlyType{8, PlyKind::real};
  return std::nullopt;
}

struct PlyProperty {
  std::string name;
  PlyType type;
  bool is_list = false;
  PlyType count_type;  ///< for lists
};

struct PlyElement {
  std::string name;
  std::uint64_t count = 0;
  std::size_t line = 0;  ///< header line, named in errors about this element's binary data
  std::vector<PlyProperty> properties;
};

/// Reads one binary scalar at `p` (the caller checked that `type.size` bytes remain).
double ply_binary_value(const unsigned char* p, const PlyType& type, bool big_endian) {
  unsigned char b[8];
  std::memcpy(b, p, type.size);
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + type.size);
  switch (type.size) {
    case 1:
      return type.kind == PlyKind::signed_int ? static_cast<double>(static_cast<std::int8_t>(b[0]))
                                              : static_cast<double>(b[0]);
    case 2: {
      std::uint16_t u;
      std::memcpy(&u, b, 2);
      return type.kind == PlyKind::signed_int ? static_cast<double>(static_cast<std::int16_t>(u))
                                              : static_cast<double>(u);
    }
    case 4: {
      if (type.kind == PlyKind::real) {
        float f;
        std::memcpy(&f, b, 4);
        return static_cast<double>(f);
      }
      std::uint32_t u;
      std::memcpy(&u, b, 4);
      return type.kind == PlyKind::signed_int ? static_cast<double>(static_cast<std::int32_t>(u))
                                              : static_cast<double>(u);
    }
    default: {
      double d;
      std::memcpy(&d, b, 8);
      return d;
    }
  }
}

PointSet read_ply(std::string_view name, std::string_view bytes, ReadReport* report) {
  // The header is ASCII lines up to "end_header" (Turk, "The PLY Polygon File Format", 1994).
  Scanner s(name, bytes, false, 1, report);
  if (s.token() != "ply") s.fail("not a PLY file: the first line must be 'ply'");
  s.next_line();
  enum class Format { none, ascii, little, big } format = Format::none;
  std::vector<PlyElement> elements;
  std::size_t header_end_line = 0;
  for (;;) {
    std::string_view kw = s.token();
    if (kw.empty()) s.fail("unexpected end of file: PLY header without end_header");
    if (kw == "format") {
      std::string_view f = s.require(true, "PLY format");
      if (f == "ascii")
        format = Format::ascii;
      else if (f == "binary_little_endian")
        format = Format::little;
      else if (f == "binary_big_endian")
        format = Format::big;
      else
        s.fail("unknown PLY format " + quoted(f) +
               " (supported: ascii, binary_little_endian, binary_big_endian)");
      std::string_view version = s.require(true, "PLY version");
      if (version != "1.0" && version != "1")
        s.fail("unsupported PLY version " + quoted(version) + " (only 1.0)");
    } else if (kw == "comment" || kw == "obj_info") {
      s.next_line();
      continue;
    } else if (kw == "element") {
      PlyElement e;
      e.name = std::string(s.require(true, "element name"));
      e.line = s.line();
      e.count = s.count(true, "element count", std::uint64_t{1} << 62);
      elements.push_back(std::move(e));
    } else if (kw == "property") {
      if (elements.empty()) s.fail("property before any element");
      PlyProperty p;
      std::string_view t = s.require(true, "property type");
      if (t == "list") {
        std::string_view ct = s.require(true, "list count type");
        auto c = ply_type(ct);
        if (!c || c->kind == PlyKind::real)
          s.fail("bad list count type " + quoted(ct) + " (an integer type is needed)");
        std::string_view it = s.require(true, "list item type");
        auto i = ply_type(it);
        if (!i)
          s.fail("unknown property type " + quoted(it) +
                 " (supported: char uchar short ushort int uint float double, or int8 ... float64)");
        p.is_list = true;
        p.count_type = *c;
        p.type = *i;
      } else {
        auto ty = ply_type(t);
        if (!ty)
          s.fail("unknown property type " + quoted(t) +
                 " (supported: char uchar short ushort int uint float double, or int8 ... float64)");
        p.type = *ty;
      }
      p.name = std::string(s.require(true, "property name"));
      elements.back().properties.push_back(std::move(p));
    } else if (kw == "end_header") {
      header_end_line = s.line();
      s.next_line();
      break;
    } else {
      s.fail("unknown PLY header keyword " + quoted(kw) +
             " (expected format, comment, obj_info, element, property, end_header)");
    }
    if (!s.at_line_end()) s.fail("unexpected " + quoted(s.token_in_line()) + " in the PLY header");
    s.next_line();
  }
  if (format == Format::none) s.fail_at(header_end_line, "PLY header has no format line");

  // Locate the vertex element and its x, y, z properties.
  std::size_t vertex_element = elements.size();
  std::array<std::size_t, 3> xyz_index{};
  // Optional per-vertex integer properties molar writes and reads back.
  constexpr std::size_t none = static_cast<std::size_t>(-1);
  std::size_t label_index = none, steiner_index = none;
  for (std::size_t e = 0; e < elements.size(); ++e) {
    if (elements[e].name != "vertex") continue;
    if (vertex_element != elements.size()) s.fail_at(elements[e].line, "more than one vertex element");
    vertex_element = e;
    const char* axes[3] = {"x", "y", "z"};
    for (int a = 0; a < 3; ++a) {
      auto& props = elements[e].properties;
      auto it =
          std::find_if(props.begin(), props.end(), [&](const PlyProperty& p) { return p.name == axes[a]; });
      if (it == props.end())
        s.fail_at(elements[e].line, std::string("vertex element has no property ") + axes[a]);
      if (it->is_list) s.fail_at(elements[e].line, std::string("vertex property ") + axes[a] + " is a list");
      xyz_index[a] = static_cast<std::size_t>(it - props.begin());
    }
    for (std::size_t k = 0; k < elements[e].properties.size(); ++k) {
      const PlyProperty& p = elements[e].properties[k];
      if (p.name != "label" && p.name != "steiner") continue;
      if (p.is_list)
        s.fail_at(elements[e].line, "vertex property " + p.name + " is a list, expected a scalar");
      (p.name == "label" ? label_index : steiner_index) = k;
    }
  }
  if (vertex_element == elements.size()) s.fail_at(header_end_line, "PLY file has no vertex element");
  std::uint64_t n = elements[vertex_element].count;
  if (n == 0) s.fail_at(elements[vertex_element].line, "no points");
  if (n > std::numeric_limits<Index>::max() - 1)
    s.fail_at(elements[vertex_element].line, "too many vertices");

  PointSet points;
  points.reserve(safe_reserve(n, bytes.size(), format == Format::ascii ? 6 : 3));
  std::array<double, 3> v{};
  if (label_index != none) points.labels.reserve(points.xyz.capacity() / 3);
  if (steiner_index != none) points.steiner.reserve(points.xyz.capacity() / 3);
  // A label or steiner value of vertex i; nullopt-free: the error names the vertex.
  auto attribute = [&](double d, std::size_t k, std::uint64_t i, std::size_t line) {
    std::int32_t l = 0;
    if (k == label_index) {
      if (!label_of(d, l))
        s.fail_at(line, "vertex " + std::to_string(i) + ": label " + std::to_string(d) +
                            " is not a 32-bit integer");
      points.labels.push_back(l);
    } else if (k == steiner_index) {
      if (!(d == 0 || d == 1))
        s.fail_at(line,
                  "vertex " + std::to_string(i) + ": steiner flag " + std::to_string(d) + " is not 0 or 1");
      points.steiner.push_back(static_cast<std::uint8_t>(d));
    }
  };

  if (format == Format::ascii) {
    // Error text is built only on failure: a message string per value would dominate the run time.
    auto value = [&](const PlyElement& el, std::uint64_t i, const PlyProperty& p, bool list_length) {
      std::string_view t = s.token();
      double d = 0;
      if (t.empty() || !parse_double(t, d) || (list_length && (d < 0 || d != std::floor(d)))) {
        std::string what = el.name + " " + std::to_string(i) + " of " + std::to_string(el.count) +
                           ", property " + p.name + (list_length ? " (list length)" : "");
        if (t.empty()) s.fail("unexpected end of file: expected " + what);
        s.fail("cannot parse " + quoted(t) + " as " + (list_length ? "a list length" : "a number") + " (" +
               what + ")");
      }
      return d;
    };
    for (std::size_t e = 0; e < elements.size(); ++e) {
      const PlyElement& el = elements[e];
      bool is_vertex = e == vertex_element;
      if (el.properties.empty()) continue;  // nothing to read; a huge count must not spin
      for (std::uint64_t i = 0; i < el.count; ++i) {
        for (std::size_t k = 0; k < el.properties.size(); ++k) {
          const PlyProperty& p = el.properties[k];
          if (p.is_list) {
            double m = value(el, i, p, true);
            for (double j = 0; j < m; ++j) value(el, i, p, false);
          } else {
            double d = value(el, i, p, false);
            if (is_vertex && (k == label_index || k == steiner_index)) attribute(d, k, i, s.line());
            if (is_vertex)
              for (int a = 0; a < 3; ++a)
                if (xyz_index[a] == k) {
                  if (!std::isfinite(d))
                    s.fail("non-finite coordinate (vertex " + std::to_string(i) + ", property " + p.name +
                           ")");
                  v[a] = d;
                }
          }
        }
        if (is_vertex) points.push_back(v[0], v[1], v[2]);
      }
    }
    return points;
  }

  // Binary: the body starts right after the '\n' of end_header.
  const bool big = format == Format::big;
  const auto* data = reinterpret_cast<const unsigned char*>(bytes.data());
  std::size_t pos = s.position();
  const std::size_t size = bytes.size();
  auto short_data = [&](const PlyElement& el, std::uint64_t i) {
    s.fail_at(el.line, "binary data ends early in element '" + el.name + "' item " + std::to_string(i) +
                           " of " + std::to_string(el.count) + " (file has " + std::to_string(size) +
                           " bytes)");
  };
  for (std::size_t e = 0; e < elements.size(); ++e) {
    const PlyElement& el = elements[e];
    bool has_list = std::any_of(el.properties.begin(), el.properties.end(),
                                [](const PlyProperty& p) { return p.is_list; });
    if (e != vertex_element && !has_list) {
      // Fixed-size rows: skip the whole element at once (overflow-checked).
      std::uint64_t row = 0;
      for (const auto& p : el.properties) row += p.type.size;
      if (row != 0 && el.count > (size - pos) / row) short_data(el, (size - pos) / row);
      pos += static_cast<std::size_t>(row * el.count);
      continue;
    }
    for (std::uint64_t i = 0; i < el.count; ++i) {
      for (std::size_t k = 0; k < el.properties.size(); ++k) {
        const PlyProperty& p = el.properties[k];
        if (p.is_list) {
          if (size - pos < p.count_type.size) short_data(el, i);
          double m = ply_binary_value(data + pos, p.count_type, big);
          pos += p.count_type.size;
          if (m < 0)
            s.fail_at(el.line, "negative list length in element '" + el.name + "' item " + std::to_string(i));
          auto len = static_cast<std::uint64_t>(m);
          if (len > (size - pos) / p.type.size) short_data(el, i);
          pos += static_cast<std::size_t>(len * p.type.size);
        } else {
          if (size - pos < p.type.size) short_data(el, i);
          if (e == vertex_element) {
            double value = ply_binary_value(data + pos, p.type, big);
            if (k == label_index || k == steiner_index) attribute(value, k, i, el.line);
            for (int a = 0; a < 3; ++a)
              if (xyz_index[a] == k) {
                if (!std::isfinite(value))
                  s.fail_at(el.line, "non-finite coordinate (vertex " + std::to_string(i) + ", property " +
                                         p.name + ")");
                v[a] = value;
              }
          }
          pos += p.type.size;
        }
      }
      if (e == vertex_element) points.push_back(v[0], v[1], v[2]);
    }
  }
  return points;
}

}  // namespace

NodeFile read_node_buffer(std::string_view name, std::string_view bytes, ReadReport* report) {
  // TetGen manual, section 5.2.1: "<# of points> <dimension (3)> <# of attributes> <boundary markers
  // (0 or 1)>", then "<point #> <x> <y> <z> [attributes] [boundary marker]"; numbering starts at 0 or 1.
  // Labels: molar writes a second line "# molar point attributes: label steiner" (or one of the two)
  // naming its attributes. Without it the first attribute is the label when it is an integer for
  // every point (TetGen attributes are reals: others are ignored), else the boundary marker is.
  Scanner s(name, bytes, true, 1, report);
  std::uint64_t n = s.count(false, "point count");
  std::int64_t attributes = 0, markers = 0;
  if (!s.at_line_end()) {
    std::int64_t dim = s.integer(true, "dimension");
    if (dim != 3) s.fail("dimension " + std::to_string(dim) + " is not supported (only 3)");
  }
  if (!s.at_line_end()) attributes = static_cast<std::int64_t>(s.count(true, "attribute count", 1u << 20));
  if (!s.at_line_end()) {
    markers = s.integer(true, "boundary marker flag");
    if (markers != 0 && markers != 1)
      s.fail("boundary marker flag must be 0 or 1, found " + std::to_string(markers));
  }
  // The molar comment, if the next line is one.
  int label_attribute = -1, steiner_attribute = -1;
  bool named = false;
  {
    std::size_t eol = bytes.find('\n', s.position());
    if (eol != std::string_view::npos) {
      std::string_view next = bytes.substr(eol + 1);
      constexpr std::string_view tag = "# molar point attributes:";
      if (next.substr(0, tag.size()) == tag) {
        named = true;
        std::string_view rest = next.substr(tag.size());
        Scanner names(name, rest.substr(0, rest.find('\n')), false, s.line() + 1);
        int k = 0;
        for (std::string_view w = names.token_in_line(); !w.empty(); w = names.token_in_line(), ++k) {
          if (w == "label")
            label_attribute = k;
          else if (w == "steiner")
            steiner_attribute = k;
          else
            names.fail("unknown attribute name " + quoted(w) + " (molar writes label and steiner)");
        }
        if (k != attributes)
          names.fail("names " + std::to_string(k) + " attributes, the header declares " +
                     std::to_string(attributes));
      }
    }
  }
  s.next_line();
  if (n == 0) s.fail("no points (a .node with 0 points refers to a .poly file, which is not supported)");
  NodeFile out;
  out.points.reserve(safe_reserve(n, bytes.size(), 8));
  std::vector<double> first_attribute;
  std::vector<std::int64_t> marker_values;
  if (!named && attributes > 0) first_attribute.reserve(out.points.xyz.capacity() / 3);
  for (std::uint64_t i = 0; i < n; ++i) {
    std::int64_t index =
        s.integer(false, [&] { return "index of point " + std::to_string(i) + " of " + std::to_string(n); });
    if (i == 0) {
      if (index != 0 && index != 1)
        s.fail("the first point index must be 0 or 1, found " + std::to_string(index));
      out.base = index;
    } else if (index != out.base + static_cast<std::int64_t>(i)) {
      s.fail("point index " + std::to_string(index) + " out of sequence (expected " +
             std::to_string(out.base + static_cast<std::int64_t>(i)) + ")");
    }
    double x = s.coordinate(true, vertex_what("x", i));
    double y = s.coordinate(true, vertex_what("y", i));
    double z = s.coordinate(true, vertex_what("z", i));
    out.points.push_back(x, y, z);
    for (std::int64_t k = 0; k < attributes; ++k) {
      double a = s.real(
          true, [&] { return "attribute " + std::to_string(k + 1) + " of point " + std::to_string(i); });
      if (named && k == label_attribute) {
        std::int32_t l = 0;
        if (!label_of(a, l))
          s.fail("label " + std::to_string(a) + " of point " + std::to_string(i) +
                 " is not a 32-bit integer");
        out.points.labels.push_back(l);
      } else if (named && k == steiner_attribute) {
        if (!(a == 0 || a == 1))
          s.fail("steiner flag " + std::to_string(a) + " of point " + std::to_string(i) + " is not 0 or 1");
        out.points.steiner.push_back(static_cast<std::uint8_t>(a));
      } else if (!named && k == 0) {
        first_attribute.push_back(a);
      }
    }
    if (markers) {
      const std::int64_t m = s.integer(true, [&] { return "boundary marker of point " + std::to_string(i); });
      if (m < std::numeric_limits<std::int32_t>::min() || m > std::numeric_limits<std::int32_t>::max())
        s.fail("boundary marker " + std::to_string(m) + " is outside 32-bit range");
      marker_values.push_back(m);
    }
    s.next_line();
  }
  if (!named) {
    std::vector<std::int32_t> labels(first_attribute.size());
    bool integral = !first_attribute.empty();
    for (std::size_t i = 0; i < first_attribute.size() && integral; ++i)
      integral = label_of(first_attribute[i], labels[i]);
    if (integral) {
      out.points.labels = std::move(labels);
    } else if (markers) {
      out.points.labels.resize(marker_values.size());
      for (std::size_t i = 0; i < marker_values.size(); ++i)
        out.points.labels[i] = static_cast<std::int32_t>(marker_values[i]);
    }
  }
  return out;
}

}  // namespace detail

PointSet read_points_from_buffer(std::string_view name, std::string_view bytes, std::string_view format,
                                 ReadReport* report) {
  std::string f = detail::normalized_format(format);
  bytes = detail::strip_bom(bytes);
  if (bytes.empty()) throw InputError(std::string(name), 1, "empty file");
  if (f == ".xyz") return detail::read_xyz(name, bytes, report);
  if (f == ".node") return detail::read_node_buffer(name, bytes, report).points;
  if (f == ".off") return detail::read_off(name, bytes, report);
  if (f == ".ply") return detail::read_ply(name, bytes, report);
  throw InputError(std::string(name), 0,
                   "unknown point format '" + f + "' (expected .xyz, .node, .off or .ply)");
}

PointSet read_points(const std::filesystem::path& file, ReadReport* report) {
  std::string bytes = detail::read_file_bytes(file);
  return read_points_from_buffer(file.string(), bytes, file.extension().string(), report);
}

}  // namespace molar::io
