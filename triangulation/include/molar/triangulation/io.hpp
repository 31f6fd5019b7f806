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
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <stdexcept>
#include <string>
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

}  // namespace molar::triangulation
