#pragma once
/// \file io.hpp
/// Readers and writers. Readers reject malformed input with an InputError that names the file and
/// line; writers choose the format by extension and write to a temporary name, then rename, so a
/// failed run leaves no partial file.
///
/// Point readers: `.xyz` (x y z per line, `#` comments, extra columns ignored), TetGen `.node`,
/// `.off` and `.ply` (ASCII and binary little/big endian; vertices only).
/// Mesh readers (for `molar check MESH`): `.vtu` (ASCII, as molar writes it), TetGen `.node`+`.ele`
/// (given either name), Gmsh `.msh` 4.1 ASCII, Medit `.mesh`.
/// Writers: `.tets` (canonical, DESIGN.md), `.vtu`, `.node` (+ `.ele` beside it), `.msh` 4.1, `.mesh`.
///
/// What each mesh format keeps besides points and tetrahedra (and the readers read back):
/// - `.vtu`: labels as cell data "label" (Int32), Steiner flags as point data "steiner" (UInt8);
///   points as Float64 with 17 significant digits.
/// - `.node`/`.ele`: 0-based; labels as the region attribute (one element attribute). No Steiner flags.
/// - `.msh` 4.1: one volume entity without labels; with labels one volume entity per distinct label,
///   whose physical tag is the label (MSH attaches physical tags to entities). Node tags are 1..n;
///   reading maps any tags to 0-based indices in file order. Elements of other types are skipped.
/// - `.mesh` (Medit): 1-based; the label is the tetrahedron reference; vertex references are 0. On
///   reading, all-zero references mean "no labels".
/// - `.tets`: tetrahedra only.
/// Numbers are written with std::to_chars (shortest round-trip form), so doubles read back bit-exact.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "molar/triangulation/mesh_data.hpp"

namespace molar::triangulation {

/// Bad input: the message is "FILE:LINE: reason" (LINE omitted when 0). Exit code 2 at the CLI.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::size_t line, const std::string& reason);
  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

/// Reads a point set by extension. Non-finite coordinates are an InputError.
PointSet read_points(const std::filesystem::path& file);

/// Reads a tetrahedral mesh (points and tetrahedra) by extension.
MeshData read_mesh(const std::filesystem::path& file);

/// Reads a `.tets` file (any sorting accepted; indices checked against `vertex_count` when given).
std::vector<Tet> read_tets(const std::filesystem::path& file, std::size_t vertex_count = 0);

/// Writes by extension (see the file comment); the format's companion files too (.node → .ele).
void write_mesh(const std::filesystem::path& file, const MeshData& mesh);

/// Writes `.xyz` points (one point a line, full precision, round-trips exactly).
void write_points(const std::filesystem::path& file, const PointSet& points);

/// The canonical form of DESIGN.md: each tetrahedron's indices ascending, lines sorted.
std::vector<Tet> canonical_tets(std::vector<Tet> tets);
std::string canonical_tets_text(const std::vector<Tet>& tets);

/// Runs `body` on a stream to `file`.tmp.<pid>, then renames it onto `file`; on an exception the
/// temporary is removed and the exception rethrown.
void write_atomically(const std::filesystem::path& file, const std::function<void(std::ostream&)>& body);

/// True when the extension names a format write_mesh knows.
bool is_mesh_extension(const std::filesystem::path& file);

// Buffer entry points: the same readers over bytes already in memory, so they can be called (and
// fuzzed) without a file. `name` is used only in error messages; `format` is the extension with or
// without its dot, any case ("ply", ".PLY").

/// Point formats: xyz, node, off, ply.
PointSet read_points_from_buffer(std::string_view name, std::string_view bytes, std::string_view format);

/// Single-file mesh formats: vtu, msh, mesh. (TetGen's pair: read_tetgen_from_buffers.)
MeshData read_mesh_from_buffer(std::string_view name, std::string_view bytes, std::string_view format);

/// TetGen `.node` + `.ele`; the region attribute (first element attribute) becomes the label.
MeshData read_tetgen_from_buffers(std::string_view node_name, std::string_view node_bytes,
                                  std::string_view ele_name, std::string_view ele_bytes);

/// `.tets` content (see read_tets).
std::vector<Tet> read_tets_from_buffer(std::string_view name, std::string_view bytes,
                                       std::size_t vertex_count = 0);

/// Like write_atomically for several files that belong together (.node + .ele): all are written to
/// temporaries first and renamed only when every body succeeded; on failure none is left behind.
void write_files_atomically(
    const std::vector<std::pair<std::filesystem::path, std::function<void(std::ostream&)>>>& files);

}  // namespace molar::triangulation
