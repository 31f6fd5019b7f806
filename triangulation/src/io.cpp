/// \file io.cpp
/// InputError, atomic writes, the canonical .tets form and every writer. Readers are in
/// io_points.cpp (point sets) and io_mesh.cpp (meshes).
#include "molar/triangulation/io.hpp"

#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <system_error>

#include "io_scan.hpp"

namespace molar::triangulation {

namespace {
std::string input_error_message(const std::string& file, std::size_t line, const std::string& reason) {
  return line == 0 ? file + ": " + reason : file + ":" + std::to_string(line) + ": " + reason;
}
}  // namespace

InputError::InputError(std::string file, std::size_t line, const std::string& reason)
    : std::runtime_error(input_error_message(file, line, reason)), file_(std::move(file)), line_(line) {}

namespace detail {

std::string normalized_format(std::string_view format_or_extension) {
  std::string f(format_or_extension);
  for (char& c : f) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (f.empty() || f.front() != '.') f.insert(f.begin(), '.');
  return f;
}

std::string read_file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, std::string("cannot open: ") + std::strerror(errno));
  std::error_code ec;
  auto size = std::filesystem::file_size(file, ec);
  std::string bytes;
  if (!ec) bytes.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0)
    bytes.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw InputError(file.string(), 0, "read error");
  return bytes;
}

}  // namespace detail

// ---- atomic writes ---------------------------------------------------------------------------

void write_files_atomically(
    const std::vector<std::pair<std::filesystem::path, std::function<void(std::ostream&)>>>& files) {
  std::vector<std::filesystem::path> temps;
  std::size_t renamed = 0;
  auto clean_up = [&] {
    std::error_code ignored;
    for (std::size_t i = 0; i < temps.size(); ++i) std::filesystem::remove(temps[i], ignored);
    // A companion already moved into place belongs to a write that failed as a whole.
    for (std::size_t i = 0; i < renamed; ++i) std::filesystem::remove(files[i].first, ignored);
  };
  try {
    for (const auto& [file, body] : files) {
      std::filesystem::path temp = file;
      temp += ".tmp." + std::to_string(::getpid());
      temps.push_back(temp);
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out)
        throw InputError(file.string(), 0, std::string("cannot open for writing: ") + std::strerror(errno));
      body(out);
      out.flush();
      if (!out) throw InputError(file.string(), 0, "write failed (disk full?)");
      out.close();
      if (out.fail()) throw InputError(file.string(), 0, "write failed on close");
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
      std::error_code ec;
      std::filesystem::rename(temps[i], files[i].first, ec);
      if (ec) throw InputError(files[i].first.string(), 0, "cannot rename temporary file: " + ec.message());
      ++renamed;
    }
  } catch (...) {
    clean_up();
    throw;
  }
}

void write_atomically(const std::filesystem::path& file, const std::function<void(std::ostream&)>& body) {
  write_files_atomically({{file, body}});
}

// ---- canonical tetrahedra --------------------------------------------------------------------

std::vector<Tet> canonical_tets(std::vector<Tet> tets) {
  for (Tet& t : tets) std::sort(t.begin(), t.end());
  std::sort(tets.begin(), tets.end());
  return tets;
}

namespace {

void write_tets_text(detail::OutBuffer& out, const std::vector<Tet>& sorted) {
  for (const Tet& t : sorted) {
    out.integer(t[0]).ch(' ').integer(t[1]).ch(' ').integer(t[2]).ch(' ').integer(t[3]).ch('\n');
  }
}

}  // namespace

std::string canonical_tets_text(const std::vector<Tet>& tets) {
  std::ostringstream s;
  {
    detail::OutBuffer out(s);
    write_tets_text(out, canonical_tets(tets));
    out.flush();
  }
  return std::move(s).str();
}

// ---- writers ---------------------------------------------------------------------------------

namespace {

void check_mesh_fields(const std::filesystem::path& file, const MeshData& mesh) {
  if (!mesh.labels.empty() && mesh.labels.size() != mesh.tets.size())
    throw std::invalid_argument(file.string() + ": labels has " + std::to_string(mesh.labels.size()) +
                                " entries for " + std::to_string(mesh.tets.size()) + " tetrahedra");
  if (!mesh.steiner.empty() && mesh.steiner.size() != mesh.points.size())
    throw std::invalid_argument(file.string() + ": steiner has " + std::to_string(mesh.steiner.size()) +
                                " entries for " + std::to_string(mesh.points.size()) + " points");
  for (const Tet& t : mesh.tets)
    for (Index v : t)
      if (v >= mesh.points.size())
        throw std::invalid_argument(file.string() + ": tetrahedron refers to vertex " + std::to_string(v) +
                                    " of " + std::to_string(mesh.points.size()));
}

void write_tets_file(std::ostream& os, const MeshData& mesh) {
  detail::OutBuffer out(os);
  write_tets_text(out, canonical_tets(mesh.tets));
  out.flush();
}

/// VTK XML UnstructuredGrid, ASCII ("VTK User's Guide", 11th ed., "VTK File Formats": XML formats).
void write_vtu(std::ostream& os, const MeshData& mesh) {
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
  if (!mesh.steiner.empty()) {
    out.text("      <PointData Scalars=\"steiner\">\n")
        .text("        <DataArray type=\"UInt8\" Name=\"steiner\" format=\"ascii\">\n");
    for (std::uint8_t s : mesh.steiner) out.integer(s).ch('\n');
    out.text("        </DataArray>\n      </PointData>\n");
  }
  if (!mesh.labels.empty()) {
    out.text("      <CellData Scalars=\"label\">\n")
        .text("        <DataArray type=\"Int32\" Name=\"label\" format=\"ascii\">\n");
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

/// TetGen .node, 0-based (TetGen manual, section 5.2.1).
void write_node(std::ostream& os, const PointSet& points) {
  detail::OutBuffer out(os);
  out.integer(static_cast<std::int64_t>(points.size())).text(" 3 0 0\n");
  for (std::size_t i = 0; i < points.size(); ++i) {
    const double* p = points[i];
    out.integer(static_cast<std::int64_t>(i))
        .ch(' ')
        .real(p[0])
        .ch(' ')
        .real(p[1])
        .ch(' ')
        .real(p[2])
        .ch('\n');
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
void write_msh(std::ostream& os, const MeshData& mesh) {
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

  out.text("$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$Entities\n0 0 0 ")
      .integer(static_cast<std::int64_t>(entities))
      .ch('\n');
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
    out.real(p[0]).ch(' ').real(p[1]).ch(' ').real(p[2]).text(" 0\n");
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
  check_mesh_fields(file, mesh);
  std::string e = detail::normalized_format(file.extension().string());
  if (e == ".tets") return write_atomically(file, [&](std::ostream& os) { write_tets_file(os, mesh); });
  if (e == ".vtu") return write_atomically(file, [&](std::ostream& os) { write_vtu(os, mesh); });
  if (e == ".msh") return write_atomically(file, [&](std::ostream& os) { write_msh(os, mesh); });
  if (e == ".mesh") return write_atomically(file, [&](std::ostream& os) { write_medit(os, mesh); });
  if (e == ".node" || e == ".ele") {
    std::filesystem::path node = file, ele = file;
    node.replace_extension(".node");
    ele.replace_extension(".ele");
    return write_files_atomically({{node, [&](std::ostream& os) { write_node(os, mesh.points); }},
                                   {ele, [&](std::ostream& os) { write_ele(os, mesh); }}});
  }
  throw InputError(file.string(), 0,
                   "unknown mesh format '" + file.extension().string() +
                       "' (expected .tets, .vtu, .node, .ele, .msh or .mesh)");
}

void write_points(const std::filesystem::path& file, const PointSet& points) {
  write_atomically(file, [&](std::ostream& os) {
    detail::OutBuffer out(os);
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double* p = points[i];
      out.real(p[0]).ch(' ').real(p[1]).ch(' ').real(p[2]).ch('\n');
    }
    out.flush();
  });
}

// ---- .tets reader ----------------------------------------------------------------------------

std::vector<Tet> read_tets_from_buffer(std::string_view name, std::string_view bytes,
                                       std::size_t vertex_count) {
  if (bytes.empty()) throw InputError(std::string(name), 1, "empty file");
  detail::Scanner s(name, bytes, false);
  std::vector<Tet> tets;
  tets.reserve(detail::safe_reserve(bytes.size() / 16, bytes.size(), 8));
  while (!s.at_end()) {
    Tet t{};
    for (int k = 0; k < 4; ++k) {
      std::int64_t v = s.integer(k != 0, [&] {
        return "index " + std::to_string(k + 1) + " of tetrahedron " + std::to_string(tets.size());
      });
      if (v < 0 || v >= static_cast<std::int64_t>(no_index))
        s.fail("vertex index " + std::to_string(v) + " out of range");
      if (vertex_count != 0 && static_cast<std::uint64_t>(v) >= vertex_count)
        s.fail("vertex index " + std::to_string(v) + " out of range (" + std::to_string(vertex_count) +
               " points)");
      t[static_cast<std::size_t>(k)] = static_cast<Index>(v);
    }
    if (!s.at_line_end()) s.fail("more than 4 indices on a line");
    tets.push_back(t);
    s.next_line();
  }
  return tets;
}

std::vector<Tet> read_tets(const std::filesystem::path& file, std::size_t vertex_count) {
  std::string bytes = detail::read_file_bytes(file);
  return read_tets_from_buffer(file.string(), bytes, vertex_count);
}

}  // namespace molar::triangulation
