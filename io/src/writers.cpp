/// \file writers.cpp
/// Every mesh writer and the `.xyz` point writer. Readers are in read_points.cpp (point sets),
/// read_mesh.cpp (meshes) and tets.cpp (`.tets`).
#include <algorithm>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "molar/io/atomic.hpp"
#include "molar/io/mesh.hpp"
#include "molar/io/points.hpp"
#include "molar/io/tets.hpp"
#include "scan.hpp"

namespace molar::io {

// ---- writers ---------------------------------------------------------------------------------

namespace {

void check_point_fields(const std::filesystem::path& file, const PointSet& points) {
  if (!points.labels.empty() && points.labels.size() != points.size())
    throw std::invalid_argument(file.string() + ": point labels has " + std::to_string(points.labels.size()) +
                                " entries for " + std::to_string(points.size()) + " points");
  if (!points.steiner.empty() && points.steiner.size() != points.size())
    throw std::invalid_argument(file.string() + ": steiner has " + std::to_string(points.steiner.size()) +
                                " entries for " + std::to_string(points.size()) + " points");
}

void check_mesh_fields(const std::filesystem::path& file, const MeshData& mesh) {
  if (!mesh.labels.empty() && mesh.labels.size() != mesh.tets.size())
    throw std::invalid_argument(file.string() + ": labels has " + std::to_string(mesh.labels.size()) +
                                " entries for " + std::to_string(mesh.tets.size()) + " tetrahedra");
  check_point_fields(file, mesh.points);
  for (const Tet& t : mesh.tets)
    for (Index v : t)
      if (v >= mesh.points.size())
        throw std::invalid_argument(file.string() + ": tetrahedron refers to vertex " + std::to_string(v) +
                                    " of " + std::to_string(mesh.points.size()));
}

void write_tets_file(std::ostream& os, const MeshData& mesh) {
  detail::OutBuffer out(os);
  detail::write_tets_text(out, canonical_tets(mesh.tets));
  out.flush();
}

/// VTK XML UnstructuredGrid, ASCII ("VTK User's Guide", 11th ed., "VTK File Formats": XML formats).
void write_vtu(std::ostream& os, const MeshData& mesh, const WriteOptions& options) {
  detail::OutBuffer out(os);
  const std::size_t n = mesh.points.size();
  out.text("<?xml version=\"1.0\"?>\n")
      .text(
          "<VTKFile type=\"UnstructuredGrid\" version=\"1.0\" byte_order=\"LittleEndian\" "
          "header_type=\"UInt64\">\n")
      .text("  <UnstructuredGrid>\n")
      .text("    <Piece NumberOfPoints=\"")
      .integer(static_cast<std::int64_t>(n))
      .text("\" NumberOfCells=\"")
      .integer(static_cast<std::int64_t>(mesh.tets.size()))
      .text("\">\n");
  const PointSet& points = mesh.points;
  auto flags = [&](std::string_view name, const std::vector<std::uint8_t>& values) {
    out.text("        <DataArray type=\"UInt8\" Name=\"").text(name).text("\" format=\"ascii\">\n");
    for (std::uint8_t s : values) out.integer(s).ch('\n');
    out.text("        </DataArray>\n");
  };
  if (!points.steiner.empty() || !points.labels.empty() || !options.point_flags.empty()) {
    out.text(points.steiner.empty() ? "      <PointData Scalars=\"label\">\n"
                                    : "      <PointData Scalars=\"steiner\">\n");
    if (!points.steiner.empty()) flags("steiner", points.steiner);
    for (const auto& [name, values] : options.point_flags) flags(name, values);
    if (!points.labels.empty()) {
      out.text("        <DataArray type=\"Int32\" Name=\"label\" format=\"ascii\">\n");
      for (std::int32_t l : points.labels) out.integer(l).ch('\n');
      out.text("        </DataArray>\n");
    }
    out.text("      </PointData>\n");
  }
  if (!mesh.labels.empty()) {
    out.text("      <CellData Scalars=\"")
        .text(options.cell_label_name)
        .text("\">\n        <DataArray type=\"Int32\" Name=\"")
        .text(options.cell_label_name)
        .text("\" format=\"ascii\">\n");
    for (int l : mesh.labels) out.integer(l).ch('\n');
    out.text("        </DataArray>\n      </CellData>\n");
  }
  out.text(
      "      <Points>\n        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n");
  for (std::size_t i = 0; i < n; ++i) {
    const double* p = mesh.points[i];
    out.real17(p[0]).ch(' ').real17(p[1]).ch(' ').real17(p[2]).ch('\n');
  }
  out.text("        </DataArray>\n      </Points>\n      <Cells>\n")
      .text("        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">\n");
  for (const Tet& t : mesh.tets)
    out.integer(t[0]).ch(' ').integer(t[1]).ch(' ').integer(t[2]).ch(' ').integer(t[3]).ch('\n');
  out.text("        </DataArray>\n        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">\n");
  for (std::size_t c = 0; c < mesh.tets.size(); ++c)
    out.integer(static_cast<std::int64_t>(4 * (c + 1))).ch('\n');
  out.text("        </DataArray>\n        <DataArray type=\"UInt8\" Name=\"types\" format=\"ascii\">\n");
  for (std::size_t c = 0; c < mesh.tets.size(); ++c) out.text("10\n");  // VTK_TETRA
  out.text("        </DataArray>\n      </Cells>\n    </Piece>\n  </UnstructuredGrid>\n</VTKFile>\n");
  out.flush();
}

/// TetGen .node, 0-based (TetGen manual, section 5.2.1). Point labels and Steiner flags are point
/// attributes, named on a comment line (TetGen skips '#' lines) so that they read back as what
/// they are.
void write_node(std::ostream& os, const PointSet& points, bool attributes) {
  detail::OutBuffer out(os);
  const bool labels = attributes && !points.labels.empty(), steiner = attributes && !points.steiner.empty();
  out.integer(static_cast<std::int64_t>(points.size()))
      .text(" 3 ")
      .integer(int(labels) + int(steiner))
      .text(" 0\n");
  if (labels || steiner)
    out.text("# molar point attributes:")
        .text(labels ? " label" : "")
        .text(steiner ? " steiner" : "")
        .ch('\n');
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double* p = points[i];
    out.integer(static_cast<std::int64_t>(i)).ch(' ').real(p[0]).ch(' ').real(p[1]).ch(' ').real(p[2]);
    if (labels) out.ch(' ').integer(points.labels[i]);
    if (steiner) out.ch(' ').integer(points.steiner[i]);
    out.ch('\n');
  }
  out.flush();
}

/// TetGen .ele, 0-based, the label as the region attribute (TetGen manual, section 5.2.4).
void write_ele(std::ostream& os, const MeshData& mesh) {
  detail::OutBuffer out(os);
  const bool labels = !mesh.labels.empty();
  out.integer(static_cast<std::int64_t>(mesh.tets.size())).text(labels ? " 4 1\n" : " 4 0\n");
  for (std::size_t c = 0; c < mesh.tets.size(); ++c) {
    const Tet& t = mesh.tets[c];
    out.integer(static_cast<std::int64_t>(c));
    for (Index v : t) out.ch(' ').integer(v);
    if (labels) out.ch(' ').integer(mesh.labels[c]);
    out.ch('\n');
  }
  out.flush();
}

/// Gmsh MSH 4.1 ASCII (Gmsh reference manual, section "MSH file format"). All nodes lie in volume
/// entity 1; without labels there is that one entity, with labels one volume entity per distinct
/// label whose physical tag is the label, since MSH attaches physical tags to entities, not elements.
void write_msh(std::ostream& os, const MeshData& mesh, const WriteOptions& options) {
  detail::OutBuffer out(os);
  const std::size_t n = mesh.points.size();
  double lo[3] = {0, 0, 0}, hi[3] = {0, 0, 0};
  for (std::size_t i = 0; i < n; ++i)
    for (int a = 0; a < 3; ++a) {
      double v = mesh.points[i][a];
      if (i == 0 || v < lo[a]) lo[a] = v;
      if (i == 0 || v > hi[a]) hi[a] = v;
    }
  std::vector<int> distinct(mesh.labels.begin(), mesh.labels.end());
  std::sort(distinct.begin(), distinct.end());
  distinct.erase(std::unique(distinct.begin(), distinct.end()), distinct.end());
  const bool labels = !mesh.labels.empty();
  const std::size_t entities = labels ? std::max<std::size_t>(distinct.size(), 1) : 1;

  out.text("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n");
  if (!options.physical_names.empty()) {
    out.text("$PhysicalNames\n").integer(static_cast<std::int64_t>(options.physical_names.size())).ch('\n');
    for (const auto& [tag, name] : options.physical_names)
      out.text("3 ").integer(tag).text(" \"").text(name).text("\"\n");
    out.text("$EndPhysicalNames\n");
  }
  out.text("$Entities\n0 0 0 ").integer(static_cast<std::int64_t>(entities)).ch('\n');
  for (std::size_t e = 0; e < entities; ++e) {
    out.integer(static_cast<std::int64_t>(e + 1));
    for (int a = 0; a < 3; ++a) out.ch(' ').real(lo[a]);
    for (int a = 0; a < 3; ++a) out.ch(' ').real(hi[a]);
    if (labels && !distinct.empty())
      out.text(" 1 ").integer(distinct[e]).text(" 0\n");
    else
      out.text(" 0 0\n");
  }
  out.text("$EndEntities\n$Nodes\n");
  out.text(n ? "1 " : "0 ")
      .integer(static_cast<std::int64_t>(n))
      .text(" 1 ")
      .integer(static_cast<std::int64_t>(n))
      .ch('\n');
  if (n) {
    out.text("3 1 0 ").integer(static_cast<std::int64_t>(n)).ch('\n');
    for (std::size_t i = 0; i < n; ++i) out.integer(static_cast<std::int64_t>(i + 1)).ch('\n');
    for (std::size_t i = 0; i < n; ++i) {
      const double* p = mesh.points[i];
      out.real(p[0]).ch(' ').real(p[1]).ch(' ').real(p[2]).ch('\n');
    }
  }
  out.text("$EndNodes\n$Elements\n");
  // Group the tetrahedra by entity (label), keeping file order within each.
  std::vector<std::vector<std::size_t>> blocks(entities);
  for (std::size_t c = 0; c < mesh.tets.size(); ++c) {
    std::size_t e = 0;
    if (labels)
      e = static_cast<std::size_t>(std::lower_bound(distinct.begin(), distinct.end(), mesh.labels[c]) -
                                   distinct.begin());
    blocks[e].push_back(c);
  }
  std::size_t used = 0;
  for (const auto& b : blocks) used += !b.empty();
  const auto m = static_cast<std::int64_t>(mesh.tets.size());
  out.integer(static_cast<std::int64_t>(used)).ch(' ').integer(m).text(" 1 ").integer(m).ch('\n');
  std::int64_t tag = 1;
  for (std::size_t e = 0; e < entities; ++e) {
    if (blocks[e].empty()) continue;
    out.text("3 ")
        .integer(static_cast<std::int64_t>(e + 1))
        .text(" 4 ")
        .integer(static_cast<std::int64_t>(blocks[e].size()))
        .ch('\n');
    for (std::size_t c : blocks[e]) {
      out.integer(tag++);
      for (Index v : mesh.tets[c]) out.ch(' ').integer(static_cast<std::int64_t>(v) + 1);
      out.ch('\n');
    }
  }
  out.text("$EndElements\n");
  // Per-node attributes as $NodeData views (one string tag, the name; one real tag, the time;
  // three integer tags: time step, components, node count), which Gmsh and meshio read back.
  auto node_data = [&](const char* view, auto const& values) {
    out.text("$NodeData\n1\n\"")
        .text(view)
        .text("\"\n1\n0\n3\n0\n1\n")
        .integer(static_cast<std::int64_t>(n))
        .ch('\n');
    for (std::size_t i = 0; i < n; ++i)
      out.integer(static_cast<std::int64_t>(i + 1))
          .ch(' ')
          .integer(static_cast<std::int64_t>(values[i]))
          .ch('\n');
    out.text("$EndNodeData\n");
  };
  if (!mesh.points.labels.empty()) node_data("label", mesh.points.labels);
  if (!mesh.points.steiner.empty()) node_data("steiner", mesh.points.steiner);
  for (const auto& [name, values] : options.point_flags) node_data(name.c_str(), values);
  out.flush();
}

/// Medit .mesh (Frey, "MEDIT: an interactive mesh visualization software", INRIA RT-0253, 2001):
/// version 2 = double precision; 1-based; the label is the tetrahedron's reference.
void write_medit(std::ostream& os, const MeshData& mesh) {
  detail::OutBuffer out(os);
  out.text("MeshVersionFormatted 2\n\nDimension 3\n\nVertices\n")
      .integer(static_cast<std::int64_t>(mesh.points.size()))
      .ch('\n');
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    const double* p = mesh.points[i];
    out.real(p[0]).ch(' ').real(p[1]).ch(' ').real(p[2]).ch(' ');
    out.integer(mesh.points.labels.empty() ? 0 : mesh.points.labels[i]).ch('\n');
  }
  out.text("\nTetrahedra\n").integer(static_cast<std::int64_t>(mesh.tets.size())).ch('\n');
  for (std::size_t c = 0; c < mesh.tets.size(); ++c) {
    for (Index v : mesh.tets[c]) out.integer(static_cast<std::int64_t>(v) + 1).ch(' ');
    out.integer(mesh.labels.empty() ? 0 : mesh.labels[c]).ch('\n');
  }
  out.text("\nEnd\n");
  out.flush();
}

}  // namespace

bool is_mesh_extension(const std::filesystem::path& file) {
  std::string e = detail::normalized_format(file.extension().string());
  return e == ".tets" || e == ".vtu" || e == ".node" || e == ".ele" || e == ".msh" || e == ".mesh";
}

void write_mesh(const std::filesystem::path& file, const MeshData& mesh) {
  write_mesh(file, mesh, WriteOptions{});
}

void write_mesh(const std::filesystem::path& file, const MeshData& mesh, const WriteOptions& options) {
  check_mesh_fields(file, mesh);
  for (const auto& [name, values] : options.point_flags)
    if (values.size() != mesh.points.size())
      throw std::invalid_argument(file.string() + ": point flag " + name + " has " +
                                  std::to_string(values.size()) + " entries for " +
                                  std::to_string(mesh.points.size()) + " points");
  std::string e = detail::normalized_format(file.extension().string());
  if (e == ".tets") return write_atomically(file, [&](std::ostream& os) { write_tets_file(os, mesh); });
  if (e == ".vtu") return write_atomically(file, [&](std::ostream& os) { write_vtu(os, mesh, options); });
  if (e == ".msh") return write_atomically(file, [&](std::ostream& os) { write_msh(os, mesh, options); });
  if (e == ".mesh") return write_atomically(file, [&](std::ostream& os) { write_medit(os, mesh); });
  if (e == ".node" || e == ".ele") {
    std::filesystem::path node = file, ele = file;
    node.replace_extension(".node");
    ele.replace_extension(".ele");
    return write_files_atomically(
        {{node, [&](std::ostream& os) { write_node(os, mesh.points, options.node_point_attributes); }},
         {ele, [&](std::ostream& os) { write_ele(os, mesh); }}});
  }
  throw InputError(file.string(), 0,
                   "unknown mesh format '" + file.extension().string() +
                       "' (expected .tets, .vtu, .node, .ele, .msh or .mesh)");
}

void write_points(const std::filesystem::path& file, const PointSet& points) {
  check_point_fields(file, points);
  write_atomically(file, [&](std::ostream& os) {
    detail::OutBuffer out(os);
    const bool labels = !points.labels.empty();
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double* p = points[i];
      out.real(p[0]).ch(' ').real(p[1]).ch(' ').real(p[2]);
      if (labels) out.ch(' ').integer(points.labels[i]);
      out.ch('\n');
    }
    out.flush();
  });
}

}  // namespace molar::io
