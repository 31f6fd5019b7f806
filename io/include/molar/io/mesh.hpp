#pragma once
/// \file mesh.hpp
/// Mesh readers (for `molar check MESH`) and writers. Writers choose the format by extension and
/// write atomically (atomic.hpp).
///
/// Mesh readers: `.vtu` (ASCII, inline binary base64, appended raw or base64, each optionally
/// zlib-compressed; any integer type, Float32, Float64; VTK_TETRA cells), TetGen `.node`+`.ele`
/// (given either name), Gmsh `.msh` 2.2 and 4.1 ASCII, Medit `.mesh`. A UTF-8 byte order mark at
/// the start is skipped.
/// Writers: `.tets` (canonical, tets.hpp), `.vtu`, `.node` (+ `.ele` beside it), `.msh` 4.1, `.mesh`.
///
/// What each mesh format keeps besides points and tetrahedra (and the readers read back):
/// - `.vtu`: tetrahedron labels as cell data "label" (Int32); point labels as point data "label"
///   (Int32), Steiner flags as point data "steiner" (UInt8); points as Float64, 17 digits.
/// - `.node`/`.ele`: 0-based; tetrahedron labels as the region attribute (one element attribute);
///   point labels and Steiner flags as point attributes named by a "# molar point attributes:"
///   comment (points.hpp).
/// - `.msh` 4.1: one volume entity without labels; with labels one volume entity per distinct label,
///   whose physical tag is the label (MSH attaches physical tags to entities). Node tags are 1..n;
///   reading maps any tags to 0-based indices in file order. Point labels and Steiner flags as
///   $NodeData views "label" and "steiner". Elements of other types are skipped. MSH 2.2 (read
///   only): the first element tag (physical) is the label.
/// - `.mesh` (Medit): 1-based; the tetrahedron label is its reference, the point label the vertex
///   reference. On reading, all-zero references mean "no labels". No Steiner flags.
/// - `.tets`: tetrahedra only.
/// Numbers are written with std::to_chars (shortest round-trip form), so doubles read back bit-exact.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "molar/io/error.hpp"
#include "molar/triangulation/mesh_data.hpp"

namespace molar::io {

using triangulation::MeshData;

/// Reads a tetrahedral mesh (points and tetrahedra) by extension.
MeshData read_mesh(const std::filesystem::path& file, ReadReport* report = nullptr);

/// Writes by extension (see the file comment); the format's companion files too (.node → .ele).
void write_mesh(const std::filesystem::path& file, const MeshData& mesh);

/// What a caller may add to the generic fields (used by the FEM exports, tooth/fem_export.hpp).
struct WriteOptions {
  /// `.vtu`: the name of the tetrahedron-label cell data ("label" is what read_mesh reads back).
  std::string cell_label_name = "label";
  /// `.msh`: `$PhysicalNames` entries (dimension 3, tag = label, name), written before `$Entities`.
  std::vector<std::pair<int, std::string>> physical_names;
  /// Further per-point 0/1 flags, each exactly one per point: `.vtu` point data (UInt8) and `.msh`
  /// `$NodeData` views of that name; the other formats do not carry them.
  std::vector<std::pair<std::string, std::vector<std::uint8_t>>> point_flags;
  /// `.node`: write point labels and Steiner flags as named point attributes. meshio 7's TetGen
  /// reader stops at the naming comment line after the header, so a file for it goes without.
  bool node_point_attributes = true;
};

/// write_mesh with names and fields added by `options` (see WriteOptions).
void write_mesh(const std::filesystem::path& file, const MeshData& mesh, const WriteOptions& options);

/// True when the extension names a format write_mesh knows.
bool is_mesh_extension(const std::filesystem::path& file);

/// Single-file mesh formats over bytes in memory: vtu, msh, mesh (see read_points_from_buffer for
/// `name` and `format`). TetGen's pair: read_tetgen_from_buffers.
MeshData read_mesh_from_buffer(std::string_view name, std::string_view bytes, std::string_view format,
                               ReadReport* report = nullptr);

/// TetGen `.node` + `.ele`; the region attribute (first element attribute) becomes the label.
MeshData read_tetgen_from_buffers(std::string_view node_name, std::string_view node_bytes,
                                  std::string_view ele_name, std::string_view ele_bytes,
                                  ReadReport* report = nullptr);

}  // namespace molar::io
