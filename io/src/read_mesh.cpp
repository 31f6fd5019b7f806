/// \file read_mesh.cpp
/// Mesh readers for `molar check MESH`: TetGen .node + .ele, Gmsh MSH 2.2 and 4.1 ASCII, Medit
/// .mesh (the .vtu reader is read_vtu.cpp). Each is a function over the file in memory.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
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

// ---- TetGen .ele -----------------------------------------------------------------------------

void read_ele(std::string_view name, std::string_view bytes, std::int64_t base, MeshData& mesh,
              ReadReport* report) {
  // TetGen manual, section 5.2.4: "<# of tetrahedra> <nodes per tet. (4 or 10)> <region attribute (0 or 1)>",
  // then "<tetrahedron #> <node> <node> ... [attribute]".
  if (bytes.empty()) throw InputError(std::string(name), 1, "empty file");
  Scanner s(name, bytes, true, 1, report);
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

/// Skips a section we do not need ($PhysicalNames, $Comments, ...) up to its $End line.
void skip_section(Scanner& s, const std::string& sname) {
  std::string end = "$End" + sname;
  while (true) {
    std::string_view t = s.token();
    if (t.empty()) s.fail("unexpected end of file: missing " + end);
    if (t == end) return;
  }
}

/// $NodeData (the same in MSH 2.2 and 4.1): string tags (the first is the view's name), real tags,
/// integer tags (time step, components, node count), then "node-tag value..." lines. A view named
/// "label" or "steiner" with one component fills the points' labels or Steiner flags; other views
/// are skipped.
void read_node_data(Scanner& s, const TagMap& tags, MeshData& mesh) {
  std::uint64_t strings = s.count(false, "string tag count", 1024);
  std::string view;
  for (std::uint64_t k = 0; k < strings; ++k) {
    std::string_view t = s.token();
    if (t.empty()) s.fail("unexpected end of file in $NodeData");
    std::string word(t);
    // A quoted string may hold blanks: read up to its closing quote.
    if (word.front() == '"')
      while (word.size() < 2 || word.back() != '"') {
        std::string_view more = s.token_in_line();
        if (more.empty()) s.fail("unterminated string tag in $NodeData");
        word += ' ';
        word += more;
      }
    if (k == 0) view = word.size() >= 2 && word.front() == '"' ? word.substr(1, word.size() - 2) : word;
  }
  std::uint64_t reals = s.count(false, "real tag count", 1024);
  for (std::uint64_t k = 0; k < reals; ++k) s.real(false, "real tag");
  std::uint64_t ints = s.count(false, "integer tag count", 1024);
  std::vector<std::int64_t> itag;
  for (std::uint64_t k = 0; k < ints; ++k) itag.push_back(s.integer(false, "integer tag"));
  const std::int64_t components = ints > 1 ? itag[1] : 1;
  const std::uint64_t count = ints > 2 ? static_cast<std::uint64_t>(std::max<std::int64_t>(itag[2], 0)) : 0;
  const bool wanted = (view == "label" || view == "steiner") && components == 1;
  if (components < 1 || components > 9)
    s.fail("$NodeData with " + std::to_string(components) + " components");
  const std::size_t n = mesh.points.size();
  if (wanted) {
    if (view == "label")
      mesh.points.labels.assign(n, 0);
    else
      mesh.points.steiner.assign(n, 0);
  }
  for (std::uint64_t i = 0; i < count; ++i) {
    std::int64_t tag = s.integer(false, "node tag in $NodeData");
    Index v = tags.find(tag);
    if (v == no_index) s.fail("$NodeData refers to unknown node tag " + std::to_string(tag));
    for (std::int64_t c = 0; c < components; ++c) {
      double value = s.real(
          true, [&] { return "value of node " + std::to_string(tag) + " in $NodeData '" + view + "'"; });
      if (!wanted) continue;
      if (view == "label") {
        if (!(value == std::floor(value)) || value < std::numeric_limits<std::int32_t>::min() ||
            value > std::numeric_limits<std::int32_t>::max())
          s.fail("label " + std::to_string(value) + " of node " + std::to_string(tag) +
                 " is not a 32-bit integer");
        mesh.points.labels[v] = static_cast<std::int32_t>(value);
      } else {
        if (value != 0 && value != 1)
          s.fail("steiner flag " + std::to_string(value) + " of node " + std::to_string(tag) +
                 " is not 0 or 1");
        mesh.points.steiner[v] = static_cast<std::uint8_t>(value);
      }
    }
  }
}

/// Gmsh MSH 2.2 ASCII (Gmsh reference manual, "Legacy formats"): $Nodes "n", then "tag x y z"
/// lines; $Elements "m", then "tag type ntags tags... nodes..." lines. A tetrahedron (type 4)
/// takes its first tag, the physical entity, as its label; all-zero physical tags mean no labels.
void read_msh2_nodes(Scanner& s, MeshData& mesh, TagMap& tags, std::size_t size) {
  std::uint64_t total = s.count(false, "node count");
  std::size_t section_line = s.line();
  std::vector<std::pair<std::int64_t, Index>> node_tags;
  node_tags.reserve(safe_reserve(total, size, 8));
  mesh.points.reserve(safe_reserve(total, size, 8));
  for (std::uint64_t i = 0; i < total; ++i) {
    std::int64_t tag = s.integer(
        false, [&] { return "tag of node " + std::to_string(i + 1) + " of " + std::to_string(total); });
    if (tag <= 0) s.fail("node tag " + std::to_string(tag) + " must be positive");
    auto what = [&] { return "coordinate of node " + std::to_string(tag); };
    double x = s.coordinate(true, what), y = s.coordinate(true, what), z = s.coordinate(true, what);
    mesh.points.push_back(x, y, z);
    node_tags.emplace_back(tag, static_cast<Index>(i));
    s.next_line();
  }
  tags.build(s, std::move(node_tags), section_line);
}

void read_msh2_elements(Scanner& s, MeshData& mesh, const TagMap& tags, std::vector<int>& labels,
                        bool& any_label) {
  std::uint64_t total = s.count(false, "element count", std::uint64_t{1} << 62);
  s.next_line();
  for (std::uint64_t c = 0; c < total; ++c) {
    s.integer(false,
              [&] { return "tag of element " + std::to_string(c + 1) + " of " + std::to_string(total); });
    std::int64_t type = s.integer(true, "element type");
    std::uint64_t ntags = s.count(true, "element tag count", 1024);
    std::int64_t physical = 0;
    for (std::uint64_t k = 0; k < ntags; ++k) {
      std::int64_t t = s.integer(true, "element tag");
      if (k == 0) physical = t;
    }
    if (type == 4) {
      Tet t{};
      for (std::size_t k = 0; k < 4; ++k) {
        std::int64_t tag =
            s.integer(true, [&] { return "node " + std::to_string(k + 1) + " of a tetrahedron"; });
        Index v = tags.find(tag);
        if (v == no_index) s.fail("element refers to unknown node tag " + std::to_string(tag));
        t[k] = v;
      }
      if (physical < std::numeric_limits<int>::min() || physical > std::numeric_limits<int>::max())
        s.fail("physical tag out of range");
      any_label = any_label || physical != 0;
      mesh.tets.push_back(t);
      labels.push_back(static_cast<int>(physical));
    }
    // Other element types (points, lines, triangles, ...) are skipped, one element a line.
    s.next_line();
  }
}

MeshData read_msh(std::string_view name, std::string_view bytes, ReadReport* report) {
  Scanner s(name, bytes, false, 1, report);
  MeshData mesh;
  bool have_format = false, have_nodes = false, legacy = false;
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
      legacy = version == "2.2" || version == "2.1" || version == "2" || version == "2.0";
      if (!legacy && version != "4.1")
        s.fail("MSH version " + quoted(version) + " is not supported (2.2 and 4.1, ASCII)");
      std::int64_t file_type = s.integer(true, "file type");
      if (file_type != 0) s.fail("binary MSH is not supported (2.2 and 4.1, ASCII only)");
      s.require(true, "data size");
      have_format = true;
    } else if (sname == "Nodes" && legacy) {
      if (have_nodes) s.fail("more than one $Nodes section");
      have_nodes = true;
      read_msh2_nodes(s, mesh, tags, bytes.size());
    } else if (sname == "Elements" && legacy) {
      if (!have_nodes) s.fail("$Elements before $Nodes");
      read_msh2_elements(s, mesh, tags, labels, any_label);
    } else if (sname == "NodeData") {
      if (!have_nodes) s.fail("$NodeData before $Nodes");
      read_node_data(s, tags, mesh);
    } else if (sname == "Entities" && !legacy) {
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
      skip_section(s, sname);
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

MeshData read_medit(std::string_view name, std::string_view bytes, ReadReport* report) {
  Scanner s(name, bytes, true, 1, report);
  std::vector<std::int32_t> vertex_refs;
  bool any_vertex_ref = false;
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
      if (v < 1 || v > 4)
        s.fail("unknown Medit version " + std::to_string(v) + " (MeshVersionFormatted 1 to 4)");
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
        std::int64_t ref = s.integer(false, [&] { return "reference of vertex " + std::to_string(i + 1); });
        if (ref < std::numeric_limits<std::int32_t>::min() || ref > std::numeric_limits<std::int32_t>::max())
          s.fail("vertex reference out of range");
        any_vertex_ref = any_vertex_ref || ref != 0;
        vertex_refs.push_back(static_cast<std::int32_t>(ref));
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
      if (per_item < 0)
        s.fail("unknown Medit keyword " + quoted(kw) +
               " (molar reads Vertices and Tetrahedra and skips the other sections of Frey's list)");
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
  // The same for vertex references, which carry the points' labels.
  if (any_vertex_ref) mesh.points.labels = std::move(vertex_refs);
  return mesh;
}

}  // namespace
}  // namespace detail

MeshData read_tetgen_from_buffers(std::string_view node_name, std::string_view node_bytes,
                                  std::string_view ele_name, std::string_view ele_bytes, ReadReport* report) {
  node_bytes = detail::strip_bom(node_bytes);
  ele_bytes = detail::strip_bom(ele_bytes);
  if (node_bytes.empty()) throw InputError(std::string(node_name), 1, "empty file");
  detail::NodeFile node = detail::read_node_buffer(node_name, node_bytes, report);
  MeshData mesh;
  mesh.points = std::move(node.points);
  detail::read_ele(ele_name, ele_bytes, node.base, mesh, report);
  return mesh;
}

MeshData read_mesh_from_buffer(std::string_view name, std::string_view bytes, std::string_view format,
                               ReadReport* report) {
  std::string f = detail::normalized_format(format);
  bytes = detail::strip_bom(bytes);
  if (bytes.empty()) throw InputError(std::string(name), 1, "empty file");
  if (f == ".vtu") return detail::read_vtu(name, bytes, report);
  if (f == ".msh") return detail::read_msh(name, bytes, report);
  if (f == ".mesh") return detail::read_medit(name, bytes, report);
  throw InputError(std::string(name), 0,
                   "unknown single-file mesh format '" + f + "' (expected .vtu, .msh or .mesh)");
}

MeshData read_mesh(const std::filesystem::path& file, ReadReport* report) {
  std::string f = detail::normalized_format(file.extension().string());
  if (f == ".node" || f == ".ele") {
    std::filesystem::path node = file, ele = file;
    node.replace_extension(".node");
    ele.replace_extension(".ele");
    std::string node_bytes = detail::read_file_bytes(node);
    std::string ele_bytes = detail::read_file_bytes(ele);
    return read_tetgen_from_buffers(node.string(), node_bytes, ele.string(), ele_bytes, report);
  }
  if (f == ".tets")
    throw InputError(file.string(), 0,
                     "a .tets file holds no points: give the points too (molar check POINTS MESH.tets)");
  if (f != ".vtu" && f != ".msh" && f != ".mesh")
    throw InputError(
        file.string(), 0,
        "unknown mesh format '" + file.extension().string() + "' (expected .vtu, .node/.ele, .msh or .mesh)");
  std::string bytes = detail::read_file_bytes(file);
  return read_mesh_from_buffer(file.string(), bytes, f, report);
}

}  // namespace molar::io
