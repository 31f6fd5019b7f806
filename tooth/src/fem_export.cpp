/// \file fem_export.cpp
/// The FEM writers: `.vtu`, `.msh`, `.mesh` and `.node`/`.ele` through io's generic writers (with the
/// FEM names and flags added by io::WriteOptions), `.inp` here; the materials file.
#include "molar/tooth/fem_export.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <nlohmann/json.hpp>
#include <ostream>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "molar/io/atomic.hpp"
#include "molar/io/error.hpp"
#include "molar/io/mesh.hpp"

namespace molar::tooth {

using triangulation::Index;
using triangulation::Tet;

// ---- materials ---------------------------------------------------------------------------------

const ElasticMaterial& MaterialTable::operator[](Material m) const {
  switch (m) {
    case Material::enamel:
      return enamel;
    case Material::dentine:
      return dentine;
    case Material::pulp:
      return pulp;
    case Material::outside:
      break;
  }
  throw std::invalid_argument("no elastic material for material code " + std::to_string(static_cast<int>(m)));
}

ElasticMaterial& MaterialTable::operator[](Material m) {
  return const_cast<ElasticMaterial&>(static_cast<const MaterialTable&>(*this)[m]);
}

MaterialTable parse_material_table(std::string_view text, const std::string& file) {
  using nlohmann::json;
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    throw io::InputError(file, 0, "malformed JSON: " + std::string(e.what()));
  }
  if (!j.is_object())
    throw io::InputError(file, 0, "a materials file is a JSON object of tissues, not " + j.dump());
  MaterialTable table;
  for (const auto& [key, entry] : j.items()) {
    std::optional<Material> m = parse_material(key);
    if (!m)
      throw io::InputError(file, 0, "unknown tissue \"" + key + "\" (expected enamel, dentine or pulp)");
    if (!entry.is_object())
      throw io::InputError(file, 0,
                           "\"" + key + "\" must be an object with \"E\" and/or \"nu\", not " + entry.dump());
    ElasticMaterial& out = table[*m];
    for (const auto& [field, value] : entry.items()) {
      if (field != "E" && field != "nu")
        throw io::InputError(file, 0, "unknown key \"" + field + "\" in \"" + key + "\" (expected E and nu)");
      // nlohmann refuses 1e999 while parsing and JSON has no NaN: the finiteness check is a guard.
      if (!value.is_number() || !std::isfinite(value.get<double>()))
        throw io::InputError(file, 0, key + "." + field + " must be a finite number, not " + value.dump());
      const double v = value.get<double>();
      if (field == "E") {
        if (!(v > 0)) throw io::InputError(file, 0, key + ".E must be > 0 MPa, not " + value.dump());
        out.young_mpa = v;
      } else {
        // Isotropic elasticity is positive definite only for -1 < nu < 1/2.
        if (!(v > -1 && v < 0.5))
          throw io::InputError(file, 0, key + ".nu must lie in (-1, 0.5), not " + value.dump());
        out.poisson = v;
      }
    }
  }
  return table;
}

MaterialTable read_material_table(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw io::InputError(file.string(), 0, "cannot open the materials file");
  std::ostringstream text;
  text << in.rdbuf();
  return parse_material_table(text.str(), file.string());
}

// ---- checks ------------------------------------------------------------------------------------

namespace {

std::string lower_extension(const std::filesystem::path& file) {
  std::string e = file.extension().string();
  std::transform(e.begin(), e.end(), e.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return e;
}

void check_material_mesh(const std::filesystem::path& file, const MaterialMesh& m,
                         const FemOptions& options) {
  const std::string f = file.string() + ": ";
  const std::size_t n = m.mesh.points.size();
  if (m.mesh.labels.size() != m.mesh.tets.size())
    throw std::invalid_argument(f + "labels has " + std::to_string(m.mesh.labels.size()) + " entries for " +
                                std::to_string(m.mesh.tets.size()) + " tetrahedra");
  for (std::size_t c = 0; c < m.mesh.labels.size(); ++c)
    if (m.mesh.labels[c] < 1 || m.mesh.labels[c] > 3)
      throw std::invalid_argument(f + "tetrahedron " + std::to_string(c) + " has material code " +
                                  std::to_string(m.mesh.labels[c]) + " (expected 1, 2 or 3)");
  if (!m.interface.empty() && m.interface.size() != n)
    throw std::invalid_argument(f + "interface has " + std::to_string(m.interface.size()) + " entries for " +
                                std::to_string(n) + " points");
  for (const Tet& t : m.mesh.tets)
    for (Index v : t)
      if (v >= n) throw std::invalid_argument(f + "tetrahedron refers to vertex " + std::to_string(v));
  if (const auto& lc = options.load_case) {
    for (const auto* set : {&lc->fixed_nodes, &lc->loaded_nodes, &lc->displaced_nodes})
      for (Index v : *set)
        if (v >= n) throw std::invalid_argument(f + "load case refers to node " + std::to_string(v));
    if (lc->loaded_nodes.empty() &&
        (lc->total_force[0] != 0 || lc->total_force[1] != 0 || lc->total_force[2] != 0))
      throw std::invalid_argument(f + "load case has a force but no loaded nodes");
  }
}

// ---- .inp --------------------------------------------------------------------------------------

/// Text built in memory and handed to the stream in large pieces.
class InpText {
 public:
  explicit InpText(std::ostream& os) : os_(os) {}
  InpText& operator<<(std::string_view s) {
    buf_.append(s);
    if (buf_.size() > (1u << 20)) flush();
    return *this;
  }
  InpText& operator<<(char c) {
    buf_.push_back(c);
    return *this;
  }
  InpText& integer(std::int64_t v) {
    char tmp[32];
    buf_.append(tmp, std::to_chars(tmp, tmp + sizeof tmp, v).ptr);
    return *this;
  }
  /// Shortest form that reads back as the same double when it fits in 20 characters, else the most
  /// significant digits that fit: CalculiX reads every real of a data line through a 20-character
  /// Fortran field (`f20.0`), so "-9.046255866951823E-05" (22 characters) is a fatal "*ERROR reading
  /// *NODE" there.
  InpText& real(double v) {
    char tmp[64];
    char* end = std::to_chars(tmp, tmp + sizeof tmp, v).ptr;
    for (int digits = 16; end - tmp > max_real_width && digits > 1; --digits)
      end = std::to_chars(tmp, tmp + sizeof tmp, v, std::chars_format::general, digits).ptr;
    buf_.append(tmp, end);
    return *this;
  }
  static constexpr std::ptrdiff_t max_real_width = 20;
  void flush() {
    os_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  std::ostream& os_;
  std::string buf_;
};

/// Upper-case set and material names: Abaqus folds names to upper case anyway.
std::string set_name(Material m) {
  std::string s(material_name(m));
  for (char& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
  return s;
}

/// Writes the ids as data lines of at most 16 entries (the Abaqus/CalculiX limit for set lines).
void write_ids(InpText& out, const std::vector<std::int64_t>& ids) {
  for (std::size_t i = 0; i < ids.size(); ++i) {
    out.integer(ids[i]);
    out << ((i + 1) % 16 == 0 || i + 1 == ids.size() ? "\n" : ", ");
  }
}

/// C3D10's edges in CalculiX order: nodes 5..10 are the midpoints of 1-2, 2-3, 3-1, 1-4, 2-4, 3-4.
constexpr std::array<std::array<int, 2>, 6> c3d10_edges{{{0, 1}, {1, 2}, {2, 0}, {0, 3}, {1, 3}, {2, 3}}};

}  // namespace

void write_inp(std::ostream& os, const MaterialMesh& m, const FemOptions& options) {
  InpText out(os);
  const auto& pts = m.mesh.points;
  const std::size_t n = pts.size();
  const bool quadratic = options.order == ElementOrder::quadratic;

  // Mid-edge nodes (C3D10): numbered n+1.. in the order their edges first appear, one per edge so
  // that neighbouring elements share it; each at the exact midpoint (straight-sided elements).
  std::vector<std::array<std::int64_t, 10>> elements(m.mesh.tets.size());
  std::vector<std::array<Index, 2>> mid_edges;
  {
    std::unordered_map<std::uint64_t, std::int64_t> edge_id;
    for (std::size_t c = 0; c < m.mesh.tets.size(); ++c) {
      const Tet& t = m.mesh.tets[c];
      for (int k = 0; k < 4; ++k) elements[c][k] = static_cast<std::int64_t>(t[k]) + 1;
      if (!quadratic) continue;
      for (int e = 0; e < 6; ++e) {
        Index a = t[c3d10_edges[e][0]], b = t[c3d10_edges[e][1]];
        const std::uint64_t key = (std::uint64_t{std::min(a, b)} << 32) | std::max(a, b);
        auto [it, fresh] = edge_id.emplace(key, static_cast<std::int64_t>(n + mid_edges.size()) + 1);
        if (fresh) mid_edges.push_back({std::min(a, b), std::max(a, b)});
        elements[c][4 + e] = it->second;
      }
    }
  }

  out << "** molar tooth mesh for CalculiX/Abaqus; units mm, N, MPa\n*HEADING\nmolar tooth mesh"
      << (m.source.empty() ? "" : " from ") << m.source << "\n*NODE, NSET=NALL\n";
  auto node_line = [&](std::int64_t id, double x, double y, double z) {
    out.integer(id) << ", ";
    out.real(x) << ", ";
    out.real(y) << ", ";
    out.real(z) << '\n';
  };
  for (std::size_t i = 0; i < n; ++i)
    node_line(static_cast<std::int64_t>(i) + 1, pts[i][0], pts[i][1], pts[i][2]);
  for (std::size_t k = 0; k < mid_edges.size(); ++k) {
    const double *a = pts[mid_edges[k][0]], *b = pts[mid_edges[k][1]];
    node_line(static_cast<std::int64_t>(n + k) + 1, 0.5 * (a[0] + b[0]), 0.5 * (a[1] + b[1]),
              0.5 * (a[2] + b[2]));
  }
  out << (quadratic ? "*ELEMENT, TYPE=C3D10, ELSET=EALL\n" : "*ELEMENT, TYPE=C3D4, ELSET=EALL\n");
  const int per = quadratic ? 10 : 4;
  for (std::size_t c = 0; c < elements.size(); ++c) {
    out.integer(static_cast<std::int64_t>(c) + 1);
    for (int k = 0; k < per; ++k) (out << ", ").integer(elements[c][k]);
    out << '\n';
  }

  std::vector<Material> present;
  for (Material t : tissues) {
    std::vector<std::int64_t> ids;
    for (std::size_t c = 0; c < m.mesh.labels.size(); ++c)
      if (m.material(c) == t) ids.push_back(static_cast<std::int64_t>(c) + 1);
    if (ids.empty()) continue;
    present.push_back(t);
    out << "*ELSET, ELSET=" << set_name(t) << '\n';
    write_ids(out, ids);
  }
  for (Material t : present) {
    const ElasticMaterial& e = options.materials[t];
    out << "*MATERIAL, NAME=" << set_name(t) << "\n*ELASTIC\n";
    out.real(e.young_mpa) << ", ";
    out.real(e.poisson) << "\n*SOLID SECTION, ELSET=" << set_name(t) << ", MATERIAL=" << set_name(t) << '\n';
  }
  if (!options.load_case) return out.flush();

  // Node sets: a corner node by its index, a mid-edge node when both ends of its edge are in the set.
  const FemLoadCase& lc = *options.load_case;
  auto node_set = [&](const char* name, const std::vector<Index>& nodes) -> std::size_t {
    std::vector<std::uint8_t> in(n, 0);
    for (Index v : nodes) in[v] = 1;
    std::vector<std::int64_t> ids;
    for (std::size_t i = 0; i < n; ++i)
      if (in[i]) ids.push_back(static_cast<std::int64_t>(i) + 1);
    for (std::size_t k = 0; k < mid_edges.size(); ++k)
      if (in[mid_edges[k][0]] && in[mid_edges[k][1]]) ids.push_back(static_cast<std::int64_t>(n + k) + 1);
    if (ids.empty()) return 0;
    out << "*NSET, NSET=" << name << '\n';
    write_ids(out, ids);
    return ids.size();
  };
  const std::size_t fixed = node_set("FIXED", lc.fixed_nodes);
  const std::size_t loaded = node_set("LOADED", lc.loaded_nodes);
  const std::size_t displaced = node_set("DISPLACED", lc.displaced_nodes);

  out << "*STEP\n*STATIC\n";
  if (fixed || displaced) {
    out << "*BOUNDARY\n";
    if (fixed) out << "FIXED, 1, 3\n";
    for (int d = 0; d < 3; ++d)
      if (displaced && lc.displacement[d]) {
        out << "DISPLACED, ";
        out.integer(d + 1) << ", ";
        out.integer(d + 1) << ", ";
        out.real(*lc.displacement[d]) << '\n';
      }
  }
  if (loaded) {
    out << "*CLOAD\n";
    for (int d = 0; d < 3; ++d)
      if (lc.total_force[d] != 0) {
        out << "LOADED, ";
        out.integer(d + 1) << ", ";
        out.real(lc.total_force[d] / static_cast<double>(loaded)) << '\n';
      }
  }
  if (fixed) out << "*NODE PRINT, NSET=FIXED, TOTALS=YES\nRF\n";
  if (options.print_displacements) out << "*NODE PRINT, NSET=NALL\nU\n";
  for (Material t : present) out << "*EL PRINT, ELSET=" << set_name(t) << "\nS\n";
  out << "*NODE FILE\nU\n*END STEP\n";
  out.flush();
}

// ---- dispatch ----------------------------------------------------------------------------------

bool is_fem_extension(const std::filesystem::path& file) {
  const std::string e = lower_extension(file);
  return e == ".vtu" || e == ".msh" || e == ".inp" || e == ".mesh" || e == ".node" || e == ".ele";
}

void write_material_mesh(const std::filesystem::path& file, const MaterialMesh& mesh,
                         const FemOptions& options) {
  const std::string e = lower_extension(file);
  if (!is_fem_extension(file))
    throw io::InputError(file.string(), 0,
                         "unknown FEM format '" + file.extension().string() +
                             "' (expected .vtu, .msh, .inp, .mesh, .node or .ele)");
  check_material_mesh(file, mesh, options);
  if (e == ".inp") return io::write_atomically(file, [&](std::ostream& os) { write_inp(os, mesh, options); });
  io::WriteOptions w;
  if (e == ".vtu") {
    w.cell_label_name = "material";
    const std::vector<std::uint8_t> zeros(mesh.mesh.points.size(), 0);
    if (mesh.mesh.points.steiner.empty()) w.point_flags.emplace_back("steiner", zeros);
    w.point_flags.emplace_back("interface", mesh.interface.empty() ? zeros : mesh.interface);
  } else if (e == ".msh") {
    for (Material t : tissues)
      if (std::find(mesh.mesh.labels.begin(), mesh.mesh.labels.end(), static_cast<int>(t)) !=
          mesh.mesh.labels.end())
        w.physical_names.emplace_back(static_cast<int>(t), std::string(material_name(t)));
    if (!mesh.interface.empty()) w.point_flags.emplace_back("interface", mesh.interface);
  } else if (e == ".node" || e == ".ele") {
    w.node_point_attributes = false;  // the region attribute only, which every TetGen reader reads
  }
  io::write_mesh(file, mesh.mesh, w);
}

}  // namespace molar::tooth
