/// \file read_mesh.cpp
/// Mesh readers for `molar check MESH`: ASCII .vtu (as write_mesh writes it), TetGen .node + .ele,
/// Gmsh MSH 4.1 ASCII and Medit .mesh. Each is a function over the file in memory.
#include <algorithm>
#include <cctype>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "molar/io/mesh.hpp"
#include "molar/io/points.hpp"
#include "scan.hpp"

namespace molar::io {
namespace detail {
namespace {

std::string tet_what(std::uint64_t c, std::uint64_t of) {
  return "tetrahedron " + std::to_string(c) + " of " + std::to_string(of);
}

/// A 0-based vertex index from a file's `value` in a numbering that starts at `base`.
Index vertex_index(Scanner& s, std::int64_t value, std::int64_t base, std::size_t vertex_count) {
  std::int64_t i = value - base;
  if (value < base || i >= static_cast<std::int64_t>(vertex_count))
    s.fail("vertex index " + std::to_string(value) + " out of range (" + std::to_string(vertex_count) +
           " vertices, first index " + std::to_string(base) + ")");
  return static_cast<Index>(i);
}

/// A label stored as a number (TetGen's region attribute is a real): it must be an integer in range.
int label_value(Scanner& s, double v) {
  if (!(v == std::floor(v)) || v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
    s.fail("label " + std::to_string(v) + " is not an integer");
  return static_cast<int>(v);
}

// ---- VTU -------------------------------------------------------------------------------------

/// Line numbers for byte offsets, counted incrementally as the scan moves forward.
class LineCounter {
 public:
  explicit LineCounter(std::string_view text) : text_(text) {}
  std::size_t line_at(std::size_t pos) {
    pos = std::min(pos, text_.size());
    if (pos < pos_) {
      pos_ = 0;
      line_ = 1;
    }
    line_ += static_cast<std::size_t>(std::count(text_.begin() + static_cast<std::ptrdiff_t>(pos_),
                                                 text_.begin() + static_cast<std::ptrdiff_t>(pos), '\n'));
    pos_ = pos;
    return line_;
  }

 private:
  std::string_view text_;
  std::size_t pos_ = 0;
  std::size_t line_ = 1;
};

/// The value of XML attribute `key` in a tag's text, or nullopt.
std::optional<std::string_view> xml_attribute(std::string_view tag, std::string_view key) {
  std::size_t from = 0;
  while (true) {
    std::size_t k = tag.find(key, from);
    if (k == std::string_view::npos) return std::nullopt;
    from = k + 1;
    if (k == 0 || !(is_blank(tag[k - 1]) || tag[k - 1] == '\n')) continue;
    std::size_t p = k + key.size();
    while (p < tag.size() && (is_blank(tag[p]) || tag[p] == '\n')) ++p;
    if (p >= tag.size() || tag[p] != '=') continue;
    ++p;
    while (p < tag.size() && (is_blank(tag[p]) || tag[p] == '\n')) ++p;
    if (p >= tag.size() || (tag[p] != '"' && tag[p] != '\'')) continue;
    char q = tag[p];
    std::size_t end = tag.find(q, p + 1);
    if (end == std::string_view::npos) return std::nullopt;
    return tag.substr(p + 1, end - p - 1);
  }
}

MeshData read_vtu(std::string_view name, std::string_view bytes) {
  LineCounter lines(bytes);
  auto fail_at = [&](std::size_t pos, const std::string& reason) -> void {
    throw InputError(std::string(name), lines.line_at(pos), reason);
  };
  std::size_t vtk = bytes.find("<VTKFile");
  if (vtk == std::string_view::npos) fail_at(0, "not a VTK XML file (no <VTKFile>)");

  MeshData mesh;
  std::uint64_t n = 0, m = 0;
  bool have_piece = false, have_points = false, have_conn = false, have_offsets = false, have_types = false;
  std::vector<std::int64_t> connectivity;
  unsigned seen_arrays = 0;  // one bit per array kind read so far
  std::string section;
  std::size_t pos = vtk;
  while (true) {
    std::size_t lt = bytes.find('<', pos);
    if (lt == std::string_view::npos) break;
    if (bytes.substr(lt, 4) == "<!--") {
      std::size_t end = bytes.find("-->", lt);
      if (end == std::string_view::npos) fail_at(lt, "unterminated XML comment");
      pos = end + 3;
      continue;
    }
    std::size_t gt = bytes.find('>', lt);
    if (gt == std::string_view::npos) fail_at(lt, "unterminated XML tag");
    std::string_view tag = bytes.substr(lt + 1, gt - lt - 1);
    pos = gt + 1;
    bool self_closing = !tag.empty() && tag.back() == '/';
    std::size_t name_end = 0;
    while (name_end < tag.size() && !is_blank(tag[name_end]) && tag[name_end] != '\n' && tag[name_end] != '/')
      ++name_end;
    if (!tag.empty() && tag.front() == '/') {
      name_end = 1;
      while (name_end < tag.size() && !is_blank(tag[name_end]) && tag[name_end] != '\n') ++name_end;
    }
    std::string_view tag_name = tag.substr(0, name_end);

    if (tag_name == "VTKFile") {
      auto type = xml_attribute(tag, "type");
      if (!type || *type != "UnstructuredGrid")
        fail_at(lt,
                "VTK file type " + quoted(type.value_or("")) + " is not supported (only UnstructuredGrid)");
      auto compressor = xml_attribute(tag, "compressor");
      if (compressor) fail_at(lt, "compressed VTU is not supported (only ASCII)");
    } else if (tag_name == "Piece") {
      if (have_piece) fail_at(lt, "more than one <Piece> is not supported");
      have_piece = true;
      auto np = xml_attribute(tag, "NumberOfPoints");
      auto nc = xml_attribute(tag, "NumberOfCells");
      std::int64_t a = 0, b = 0;
      if (!np || !parse_int(*np, a) || a < 0 || a >= static_cast<std::int64_t>(no_index))
        fail_at(lt, "<Piece> without a valid NumberOfPoints");
      if (!nc || !parse_int(*nc, b) || b < 0 || b >= static_cast<std::int64_t>(no_index))
        fail_at(lt, "<Piece> without a valid NumberOfCells");
      n = static_cast<std::uint64_t>(a);
      m = static_cast<std::uint64_t>(b);
    } else if (tag_name == "AppendedData") {
      fail_at(lt, "appended VTU data is not supported (only ASCII)");
    } else if (tag_name == "Points" || tag_name == "Cells" || tag_name == "PointData" ||
               tag_name == "CellData") {
      section = self_closing ? "" : std::string(tag_name);
    } else if (tag_name == "/Points" || tag_name == "/Cells" || tag_name == "/PointData" ||
               tag_name == "/CellData") {
      section.clear();
    } else if (tag_name == "DataArray") {
      if (!have_piece) fail_at(lt, "<DataArray> outside a <Piece>");
      std::string array_name(xml_attribute(tag, "Name").value_or(""));
      std::string_view content;
      std::size_t content_start = pos;
      if (!self_closing) {
        std::size_t close = bytes.find("</DataArray", pos);
        if (close == std::string_view::npos) fail_at(lt, "<DataArray> without </DataArray>");
        content = bytes.substr(pos, close - pos);
        pos = close;
      }
      enum class Kind { none, points, connectivity, offsets, types, label, steiner } kind = Kind::none;
      if (section == "Points")
        kind = Kind::points;
      else if (section == "Cells" && array_name == "connectivity")
        kind = Kind::connectivity;
      else if (section == "Cells" && array_name == "offsets")
        kind = Kind::offsets;
      else if (section == "Cells" && array_name == "types")
        kind = Kind::types;
      else if (section == "CellData" && array_name == "label")
        kind = Kind::label;
      else if (section == "PointData" && array_name == "steiner")
        kind = Kind::steiner;
      if (kind == Kind::none) continue;
      const int slot = static_cast<int>(kind);
      if (seen_arrays & (1u << slot)) fail_at(lt, "DataArray '" + array_name + "' appears twice");
      seen_arrays |= 1u << slot;
      auto format = xml_attribute(tag, "format");
      if (!format || *format != "ascii")
        fail_at(lt, "DataArray '" + array_name + "' has format " + quoted(format.value_or("")) +
                        ": only format=\"ascii\" is supported");
      Scanner s(name, content, false, lines.line_at(content_start));
      std::uint64_t expected = 0;
      switch (kind) {
        case Kind::points: {
          auto comps = xml_attribute(tag, "NumberOfComponents");
          if (!comps || *comps != "3") fail_at(lt, "Points must have NumberOfComponents=\"3\"");
          expected = 3 * n;
          have_points = true;
          break;
        }
        case Kind::connectivity:
          expected = 4 * m;
          have_conn = true;
          break;
        case Kind::offsets:
          expected = m;
          have_offsets = true;
          break;
        case Kind::types:
          expected = m;
          have_types = true;
          break;
        case Kind::label:
          expected = m;
          break;
        case Kind::steiner:
          expected = n;
          break;
        case Kind::none:
          break;
      }
      auto what = [&](std::uint64_t i) {
        return [&array_name, i, expected] {
          return "value " + std::to_string(i) + " of " + std::to_string(expected) + " in DataArray '" +
                 array_name + "'";
        };
      };
      std::size_t reserve = safe_reserve(expected, content.size(), 2);
      if (kind == Kind::points) mesh.points.xyz.reserve(reserve);
      if (kind == Kind::connectivity) connectivity.reserve(reserve);
      if (kind == Kind::label) mesh.labels.reserve(reserve);
      if (kind == Kind::steiner) mesh.steiner.reserve(reserve);
      for (std::uint64_t i = 0; i < expected; ++i) {
        if (s.at_end())
          fail_at(pos, "DataArray '" + array_name + "' ends after " + std::to_string(i) +
                           " values, expected " + std::to_string(expected));
        switch (kind) {
          case Kind::points:
            mesh.points.xyz.push_back(s.coordinate(false, what(i)));
            break;
          case Kind::connectivity: {
            std::int64_t v = s.integer(false, what(i));
            if (v < 0 || static_cast<std::uint64_t>(v) >= n)
              s.fail("vertex index " + std::to_string(v) + " out of range (" + std::to_string(n) +
                     " points)");
            connectivity.push_back(v);
            break;
          }
          case Kind::offsets: {
            std::int64_t v = s.integer(false, what(i));
            if (v != static_cast<std::int64_t>(4 * (i + 1)))
              s.fail("cell " + std::to_string(i) + " has offset " + std::to_string(v) + ", expected " +
                     std::to_string(4 * (i + 1)) + ": only tetrahedra (4 vertices each) are supported");
            break;
          }
          case Kind::types: {
            std::int64_t v = s.integer(false, what(i));
            if (v != 10)
              s.fail("cell " + std::to_string(i) + " has VTK cell type " + std::to_string(v) +
                     ": only VTK_TETRA (10) is supported");
            break;
          }
          case Kind::label: {
            std::int64_t v = s.integer(false, what(i));
            if (v < std::numeric_limits<int>::min() || v > std::numeric_limits<int>::max())
              s.fail("label out of range");
            mesh.labels.push_back(static_cast<int>(v));
            break;
          }
          case Kind::steiner: {
            std::int64_t v = s.integer(false, what(i));
            if (v < 0 || v > 255) s.fail("steiner flag " + std::to_string(v) + " is not a UInt8");
            mesh.steiner.push_back(static_cast<std::uint8_t>(v));
            break;
          }
          case Kind::none:
            break;
        }
      }
      if (!s.at_end()) {
        s.token();
        s.fail("DataArray '" + array_name + "' has more than the " + std::to_string(expected) +
               " values declared");
      }
    }
  }
  if (!have_piece) fail_at(bytes.size(), "no <Piece> element");
  if (!have_points) fail_at(bytes.size(), "no <Points> array");
  if (m > 0 && (!have_conn || !have_offsets || !have_types))
    fail_at(bytes.size(), "<Cells> needs DataArrays connectivity, offsets and types");
  mesh.tets.resize(static_cast<std::size_t>(m));
  for (std::size_t c = 0; c < m && have_conn; ++c)
    for (std::size_t k = 0; k < 4; ++k) mesh.tets[c][k] = static_cast<Index>(connectivity[4 * c + k]);
  return mesh;
}

// ---- TetGen .ele -----------------------------------------------------------------------------

void read_ele(std::string_view name, std::string_view bytes, std::int64_t base, MeshData& mesh) {
  // TetGen manual, section 5.2.4: "<# of tetrahedra> <nodes per tet. (4 or 10)> <region attribute (0 or 1)>",
  // then "<tetrahedron #> <node> <node> ... [attribute]".
  if (bytes.empty()) throw InputError(std::string(name), 1, "empty file");
  Scanner s(name, bytes, true);
  std::uint64_t m = s.count(false, "tetrahedron count");
  std::int64_t per_tet = 4, attributes = 0;
  if (!s.at_line_end()) per_tet = s.integer(true, "nodes per tetrahedron");
  if (per_tet != 4 && per_tet != 10)
    s.fail("nodes per tetrahedron must be 4 or 10, found " + std::to_string(per_tet));
  if (!s.at_line_end()) attributes = s.integer(true, "attribute count");
  if (attributes < 0) s.fail("negative attribute count");
  s.next_line();
  const std::size_t nv = mesh.points.size();
  mesh.tets.reserve(safe_reserve(m, bytes.size(), 10));
  if (attributes > 0) mesh.labels.reserve(safe_reserve(m, bytes.size(), 10));
  for (std::uint64_t c = 0; c < m; ++c) {
    s.integer(false, [&] { return "index of " + tet_what(c, m); });
    Tet t{};
    for (std::int64_t k = 0; k < per_tet; ++k) {
      std::int64_t v =
          s.integer(true, [&] { return "vertex " + std::to_string(k + 1) + " of " + tet_what(c, m); });
      if (k < 4)
        t[static_cast<std::size_t>(k)] = vertex_index(s, v, base, nv);
      else
        vertex_index(s, v, base, nv);
    }
    if (attributes > 0)
      mesh.labels.push_back(
          label_value(s, s.real(true, [&] { return "region attribute of " + tet_what(c, m); })));
    mesh.tets.push_back(t);
    s.next_line();
  }
}

// ---- Gmsh MSH 4.1 ----------------------------------------------------------------------------

/// Node tag → 0-based index, dense when the tags are compact, sorted pairs otherwise.
class TagMap {
 public:
  void build(Scanner& s, std::vector<std::pair<std::int64_t, Index>> tags, std::size_t line) {
    std::int64_t max_tag = 0;
    for (auto& [tag, i] : tags) max_tag = std::max(max_tag, tag);
    if (max_tag <= static_cast<std::int64_t>(4 * tags.size() + 1024)) {
      dense_.assign(static_cast<std::size_t>(max_tag) + 1, no_index);
      for (auto& [tag, i] : tags) {
        if (dense_[static_cast<std::size_t>(tag)] != no_index)
          s.fail_at(line, "duplicate node tag " + std::to_string(tag));
        dense_[static_cast<std::size_t>(tag)] = i;
      }
    } else {
      std::sort(tags.begin(), tags.end());
      for (std::size_t k = 1; k < tags.size(); ++k)
        if (tags[k].first == tags[k - 1].first)
          s.fail_at(line, "duplicate node tag " + std::to_string(tags[k].first));
      sparse_ = std::move(tags);
    }
  }
  Index find(std::int64_t tag) const {
    if (!dense_.empty() || sparse_.empty()) {
      return tag >= 0 && static_cast<std::uint64_t>(tag) < dense_.size()
                 ? dense_[static_cast<std::size_t>(tag)]
                 : no_index;
    }
    auto it = std::lower_bound(sparse_.begin(), sparse_.end(), std::pair<std::int64_t, Index>{tag, 0});
    return it != sparse_.end() && it->first == tag ? it->second : no_index;
  }

 private:
  std::vector<Index> dense_;
  std::vector<std::pair<std::int64_t, Index>> sparse_;
};

MeshData read_msh(std::string_view name, std::string_view bytes) {
  Scanner s(name, bytes, false);
  MeshData mesh;
  bool have_format = false, have_nodes = false;
  std::unordered_map<std::int64_t, int> volume_physical;  // volume entity tag → first physical tag
  TagMap tags;
  bool any_label = false;
  std::vector<int> labels;
  while (true) {
    std::string_view section = s.token();
    if (section.empty()) break;
    if (section.size() < 2 || section.front() != '$') s.fail("expected a $Section, found " + quoted(section));
    std::string sname(section.substr(1));
    if (!have_format && sname != "MeshFormat") s.fail("not a Gmsh MSH file: expected $MeshFormat first");
    if (sname == "MeshFormat") {
      std::string_view version = s.require(false, "MSH version");
      if (version != "4.1") s.fail("MSH version " + quoted(version) + " is not supported (only 4.1)");
      std::int64_t file_type = s.integer(true, "file type");
      if (file_type != 0) s.fail("binary MSH is not supported (only ASCII)");
      s.require(true, "data size");
      have_format = true;
    } else if (sname == "Entities") {
      std::uint64_t counts[4];
      for (int d = 0; d < 4; ++d) counts[d] = s.count(false, "entity count");
      for (int d = 0; d < 4; ++d) {
        for (std::uint64_t e = 0; e < counts[d]; ++e) {
          std::int64_t tag = s.integer(false, "entity tag");
          for (int k = 0; k < (d == 0 ? 3 : 6); ++k) s.real(false, "entity bounding box");
          std::uint64_t np = s.count(false, "physical tag count");
          for (std::uint64_t p = 0; p < np; ++p) {
            std::int64_t phys = s.integer(false, "physical tag");
            if (p == 0 && d == 3) {
              if (phys < std::numeric_limits<int>::min() || phys > std::numeric_limits<int>::max())
                s.fail("physical tag out of range");
              volume_physical[tag] = static_cast<int>(phys);
            }
          }
          if (d > 0) {
            std::uint64_t nb = s.count(false, "bounding entity count");
            for (std::uint64_t b = 0; b < nb; ++b) s.integer(false, "bounding entity tag");
          }
        }
      }
    } else if (sname == "Nodes") {
      if (have_nodes) s.fail("more than one $Nodes section");
      have_nodes = true;
      std::uint64_t blocks = s.count(false, "node block count");
      std::uint64_t total = s.count(false, "node count");
      s.integer(false, "minimum node tag");
      s.integer(false, "maximum node tag");
      std::size_t section_line = s.line();
      std::vector<std::pair<std::int64_t, Index>> node_tags;
      node_tags.reserve(safe_reserve(total, bytes.size(), 8));
      mesh.points.reserve(safe_reserve(total, bytes.size(), 8));
      for (std::uint64_t b = 0; b < blocks; ++b) {
        std::int64_t dim = s.integer(false, "entity dimension");
        s.integer(false, "entity tag");
        std::int64_t parametric = s.integer(false, "parametric flag");
        std::uint64_t count = s.count(false, "nodes in block");
        if (node_tags.size() + count > total)
          s.fail("node blocks hold more nodes than the declared " + std::to_string(total));
        std::size_t first = node_tags.size();
        for (std::uint64_t i = 0; i < count; ++i) {
          std::int64_t tag = s.integer(false, "node tag");
          if (tag <= 0) s.fail("node tag " + std::to_string(tag) + " must be positive");
          node_tags.emplace_back(tag, static_cast<Index>(first + i));
        }
        const std::int64_t extra = parametric ? std::clamp<std::int64_t>(dim, 0, 3) : 0;
        for (std::uint64_t i = 0; i < count; ++i) {
          auto what = [&] { return "coordinate of node " + std::to_string(node_tags[first + i].first); };
          double x = s.coordinate(false, what), y = s.coordinate(false, what), z = s.coordinate(false, what);
          for (std::int64_t k = 0; k < extra; ++k) s.real(false, "parametric coordinate");
          mesh.points.push_back(x, y, z);
        }
      }
      if (node_tags.size() != total)
        s.fail("$Nodes declares " + std::to_string(total) + " nodes but its blocks hold " +
               std::to_string(node_tags.size()));
      tags.build(s, std::move(node_tags), section_line);
    } else if (sname == "Elements") {
      if (!have_nodes) s.fail("$Elements before $Nodes");
      std::uint64_t blocks = s.count(false, "element block count");
      std::uint64_t total = s.count(false, "element count", std::uint64_t{1} << 62);
      s.integer(false, "minimum element tag");
      s.integer(false, "maximum element tag");
      std::uint64_t seen = 0;
      for (std::uint64_t b = 0; b < blocks; ++b) {
        s.integer(false, "entity dimension");
        std::int64_t entity = s.integer(false, "entity tag");
        std::int64_t type = s.integer(false, "element type");
        std::uint64_t count = s.count(false, "elements in block", std::uint64_t{1} << 62);
        seen += count;
        if (seen > total)
          s.fail("element blocks hold more elements than the declared " + std::to_string(total));
        if (type != 4) {
          // Not a 4-node tetrahedron (e.g. boundary triangles): one element a line, skipped.
          s.next_line();
          for (std::uint64_t i = 0; i < count; ++i) {
            if (s.at_end()) s.fail("unexpected end of file inside an element block");
            s.next_line();
          }
          continue;
        }
        auto it = volume_physical.find(entity);
        int label = it == volume_physical.end() ? 0 : it->second;
        any_label = any_label || it != volume_physical.end();
        for (std::uint64_t i = 0; i < count; ++i) {
          s.integer(false, "element tag");
          Tet t{};
          for (std::size_t k = 0; k < 4; ++k) {
            std::int64_t tag =
                s.integer(true, [&] { return "node " + std::to_string(k + 1) + " of a tetrahedron"; });
            Index v = tags.find(tag);
            if (v == no_index) s.fail("element refers to unknown node tag " + std::to_string(tag));
            t[k] = v;
          }
          mesh.tets.push_back(t);
          labels.push_back(label);
        }
      }
      if (seen != total)
        s.fail("$Elements declares " + std::to_string(total) + " elements but its blocks hold " +
               std::to_string(seen));
    } else {
      // A section we do not need ($PhysicalNames, $NodeData, $Comments, ...): skipped to its end.
      std::string end = "$End" + sname;
      while (true) {
        std::string_view t = s.token();
        if (t.empty()) s.fail("unexpected end of file: missing " + end);
        if (t == end) break;
      }
      continue;
    }
    s.expect("$End" + sname);
  }
  if (!have_format) s.fail("empty MSH file");
  if (!have_nodes) s.fail("no $Nodes section");
  if (any_label) mesh.labels = std::move(labels);
  return mesh;
}

// ---- Medit .mesh -----------------------------------------------------------------------------

bool iequals(std::string_view a, std::string_view b) {
  return a.size() == b.size() && std::equal(a.begin(), a.end(), b.begin(), [](char x, char y) {
           return std::tolower(static_cast<unsigned char>(x)) == std::tolower(static_cast<unsigned char>(y));
         });
}

MeshData read_medit(std::string_view name, std::string_view bytes) {
  Scanner s(name, bytes, true);
  MeshData mesh;
  bool have_version = false, have_vertices = false, any_label = false;
  std::vector<int> labels;
  // Sections we skip: tokens per item (Frey 2001; libMeshb keyword list).
  static const std::pair<const char*, int> skipped[] = {{"Edges", 3},
                                                        {"Triangles", 4},
                                                        {"Quadrilaterals", 5},
                                                        {"Hexahedra", 9},
                                                        {"Prisms", 7},
                                                        {"Pyramids", 6},
                                                        {"Corners", 1},
                                                        {"Ridges", 1},
                                                        {"RequiredVertices", 1},
                                                        {"RequiredEdges", 1},
                                                        {"RequiredTriangles", 1},
                                                        {"RequiredQuadrilaterals", 1},
                                                        {"Normals", 3},
                                                        {"Tangents", 3},
                                                        {"NormalAtVertices", 2},
                                                        {"TangentAtVertices", 2},
                                                        {"NormalAtTriangleVertices", 3},
                                                        {"TangentAtEdges", 3}};
  while (true) {
    std::string_view kw = s.token();
    if (kw.empty()) break;
    if (!have_version && !iequals(kw, "MeshVersionFormatted"))
      s.fail("not a Medit file: expected MeshVersionFormatted");
    if (iequals(kw, "MeshVersionFormatted")) {
      std::int64_t v = s.integer(false, "mesh version");
      if (v < 1 || v > 4) s.fail("unknown Medit version " + std::to_string(v));
      have_version = true;
    } else if (iequals(kw, "Dimension")) {
      std::int64_t d = s.integer(false, "dimension");
      if (d != 3) s.fail("dimension " + std::to_string(d) + " is not supported (only 3)");
    } else if (iequals(kw, "Vertices")) {
      if (have_vertices) s.fail("more than one Vertices section");
      have_vertices = true;
      std::uint64_t n = s.count(false, "vertex count");
      mesh.points.reserve(safe_reserve(n, bytes.size(), 8));
      for (std::uint64_t i = 0; i < n; ++i) {
        auto what = [&] {
          return "coordinate of vertex " + std::to_string(i + 1) + " of " + std::to_string(n);
        };
        double x = s.coordinate(false, what), y = s.coordinate(false, what), z = s.coordinate(false, what);
        s.integer(false, [&] { return "reference of vertex " + std::to_string(i + 1); });
        mesh.points.push_back(x, y, z);
      }
    } else if (iequals(kw, "Tetrahedra")) {
      if (!have_vertices) s.fail("Tetrahedra before Vertices");
      std::uint64_t m = s.count(false, "tetrahedron count");
      mesh.tets.reserve(safe_reserve(m, bytes.size(), 10));
      labels.reserve(safe_reserve(m, bytes.size(), 10));
      for (std::uint64_t c = 0; c < m; ++c) {
        Tet t{};
        for (std::size_t k = 0; k < 4; ++k)
          t[k] = vertex_index(
              s,
              s.integer(false,
                        [&] { return "vertex " + std::to_string(k + 1) + " of " + tet_what(c + 1, m); }),
              1, mesh.points.size());
        std::int64_t ref = s.integer(false, [&] { return "reference of " + tet_what(c + 1, m); });
        if (ref < std::numeric_limits<int>::min() || ref > std::numeric_limits<int>::max())
          s.fail("reference out of range");
        any_label = any_label || ref != 0;
        mesh.tets.push_back(t);
        labels.push_back(static_cast<int>(ref));
      }
    } else if (iequals(kw, "End")) {
      break;
    } else {
      int per_item = -1;
      for (const auto& [k, p] : skipped)
        if (iequals(kw, k)) per_item = p;
      if (per_item < 0) s.fail("unknown Medit keyword " + quoted(kw));
      if (per_item == 0) continue;
      std::uint64_t count = s.count(false, "item count", std::uint64_t{1} << 62);
      for (std::uint64_t i = 0; i < count; ++i)
        for (int k = 0; k < per_item; ++k)
          s.real(false, [&] { return std::string(kw) + " item " + std::to_string(i + 1); });
    }
  }
  if (!have_version) s.fail("empty Medit file");
  if (!have_vertices) s.fail("no Vertices section");
  // Medit has no "no reference" value: all-zero references mean the mesh carries no labels.
  if (any_label) mesh.labels = std::move(labels);
  return mesh;
}

}  // namespace
}  // namespace detail

MeshData read_tetgen_from_buffers(std::string_view node_name, std::string_view node_bytes,
                                  std::string_view ele_name, std::string_view ele_bytes) {
  if (node_bytes.empty()) throw InputError(std::string(node_name), 1, "empty file");
  detail::NodeFile node = detail::read_node_buffer(node_name, node_bytes);
  MeshData mesh;
  mesh.points = std::move(node.points);
  detail::read_ele(ele_name, ele_bytes, node.base, mesh);
  return mesh;
}

MeshData read_mesh_from_buffer(std::string_view name, std::string_view bytes, std::string_view format) {
  std::string f = detail::normalized_format(format);
  if (bytes.empty()) throw InputError(std::string(name), 1, "empty file");
  if (f == ".vtu") return detail::read_vtu(name, bytes);
  if (f == ".msh") return detail::read_msh(name, bytes);
  if (f == ".mesh") return detail::read_medit(name, bytes);
  throw InputError(std::string(name), 0,
                   "unknown single-file mesh format '" + f + "' (expected .vtu, .msh or .mesh)");
}

MeshData read_mesh(const std::filesystem::path& file) {
  std::string f = detail::normalized_format(file.extension().string());
  if (f == ".node" || f == ".ele") {
    std::filesystem::path node = file, ele = file;
    node.replace_extension(".node");
    ele.replace_extension(".ele");
    std::string node_bytes = detail::read_file_bytes(node);
    std::string ele_bytes = detail::read_file_bytes(ele);
    return read_tetgen_from_buffers(node.string(), node_bytes, ele.string(), ele_bytes);
  }
  if (f == ".tets")
    throw InputError(file.string(), 0,
                     "a .tets file holds no points: give the points too (molar check POINTS MESH.tets)");
  if (f != ".vtu" && f != ".msh" && f != ".mesh")
    throw InputError(
        file.string(), 0,
        "unknown mesh format '" + file.extension().string() + "' (expected .vtu, .node/.ele, .msh or .mesh)");
  std::string bytes = detail::read_file_bytes(file);
  return read_mesh_from_buffer(file.string(), bytes, f);
}

}  // namespace molar::io
