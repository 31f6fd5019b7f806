#pragma once
/// \file fem_export.hpp
/// The tooth mesh written for finite-element work: one writer chosen by extension, each format
/// keeping the material of every tetrahedron in the form its readers expect. Units are mm, N, MPa.
///
/// Conventions per format (the material codes are those of material_mesh.hpp: 1 enamel, 2 dentine,
/// 3 pulp); every file is written atomically (io/atomic.hpp):
/// - `.vtu` (VTK XML, ASCII): cell data "material" (Int32); point data "steiner" and "interface"
///   (UInt8, 0/1); points Float64 with 17 digits.
/// - `.msh` (Gmsh 4.1 ASCII): `$PhysicalNames` "enamel", "dentine", "pulp" (dimension 3, tag = code)
///   for the materials present; one volume entity per material whose physical tag is the code, and
///   one element block per entity; node tags 1..n; `$NodeData` views "steiner" and "interface".
/// - `.inp` (Abaqus/CalculiX): `*NODE, NSET=NALL` (ids 1..n in point order; for C3D10 the mid-edge
///   nodes follow, ids n+1.., straight-sided and shared between the elements of an edge); one
///   `*ELEMENT, TYPE=C3D4|C3D10, ELSET=EALL` block (element ids 1..m in tetrahedron order; C3D10
///   node order corners 1-4, then edges 1-2, 2-3, 3-1, 1-4, 2-4, 3-4, CalculiX manual, section
///   "Three-dimensional elements"); one `*ELSET, ELSET=ENAMEL|DENTINE|PULP` per material present,
///   at most 16 entries a line; `*MATERIAL, NAME=…` with `*ELASTIC` (E in MPa, ν) and
///   `*SOLID SECTION` per set. With a load case: `*NSET` FIXED, LOADED, DISPLACED (for C3D10 a
///   mid-edge node belongs to a set when both ends of its edge do), then one `*STEP`/`*STATIC`
///   with `*BOUNDARY` (FIXED: dofs 1-3 zero; DISPLACED: the prescribed components), `*CLOAD` (the
///   total force divided equally over the nodes of LOADED, mid-edge nodes included: the resultant
///   is exact, the distribution is not the consistent one), `*NODE PRINT, NSET=FIXED, TOTALS=YES`
///   RF, `*EL PRINT, ELSET=<material>` S per material set, `*NODE FILE` U, `*END STEP`.
///   Steiner and interface flags are not written.
/// - `.mesh` (Medit, version 2): 1-based; the material code is the tetrahedron's reference.
/// - `.node`/`.ele` (TetGen, both written): 0-based; the material code is the region attribute
///   (one integer element attribute); no point attributes (meshio's reader refuses the comment line
///   that names them in io's `.node`), so no Steiner or interface flags.
#include <array>
#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "molar/tooth/material_mesh.hpp"

namespace molar::tooth {

/// Isotropic linear elasticity: Young's modulus in MPa (N/mm²) and Poisson's ratio.
struct ElasticMaterial {
  double young_mpa;
  double poisson;
};

/// One elastic material per tissue. Defaults: enamel E = 84 100 MPa, ν = 0.33 and dentine
/// E = 18 600 MPa, ν = 0.31 (Craig & Peyton 1958, J Dent Res 37:710, dentine; Craig, Peyton & Johnson
/// 1961, J Dent Res 40:936, enamel: the pair most dental FE models use); pulp E = 2 MPa, ν = 0.45, the soft
/// tissue value common in dental FE models (see ../shared/notes/tooth-meshing-references.md).
struct MaterialTable {
  ElasticMaterial enamel{84100.0, 0.33};
  ElasticMaterial dentine{18600.0, 0.31};
  ElasticMaterial pulp{2.0, 0.45};

  /// The tissue's entry; std::invalid_argument for Material::outside.
  const ElasticMaterial& operator[](Material m) const;
  ElasticMaterial& operator[](Material m);
};

/// The defaults overridden by a JSON file such as
/// `{"enamel": {"E": 84100, "nu": 0.20}, "pulp": {"E": 2}}`: keys are tissue names, each an object
/// with "E" (MPa, finite, > 0) and/or "nu" (finite, -1 < ν < 0.5); an absent key keeps the default.
/// Malformed JSON, unknown keys, wrong types or values out of range throw io::InputError naming the
/// file.
MaterialTable read_material_table(const std::filesystem::path& file);
/// The same over text in memory; `file` names it in errors.
MaterialTable parse_material_table(std::string_view text, const std::string& file);

/// Element order of the `.inp` export: linear C3D4 or quadratic C3D10.
enum class ElementOrder { linear, quadratic };

/// A static load case for the `.inp` export. Node indices are the mesh's points (0-based); each
/// non-empty list becomes an NSET.
struct FemLoadCase {
  std::vector<triangulation::Index> fixed_nodes;        ///< NSET FIXED: all three dofs held at zero
  std::vector<triangulation::Index> loaded_nodes;       ///< NSET LOADED: total_force shared equally
  std::array<double, 3> total_force{0.0, 0.0, 0.0};     ///< N
  std::vector<triangulation::Index> displaced_nodes;    ///< NSET DISPLACED: prescribed displacement
  std::array<std::optional<double>, 3> displacement{};  ///< mm per dof; nullopt leaves it free
};

struct FemOptions {
  MaterialTable materials;
  ElementOrder order = ElementOrder::linear;  ///< `.inp` only
  std::optional<FemLoadCase> load_case;       ///< `.inp` only; none: model data without a step
  bool print_displacements = false;           ///< `.inp` with a load case: also `*NODE PRINT, NSET=NALL` U
};

/// True for the extensions write_material_mesh knows: .vtu, .msh, .inp, .mesh, .node, .ele.
bool is_fem_extension(const std::filesystem::path& file);

/// Writes `mesh` in the format named by the extension (see the file comment). Unknown extension:
/// io::InputError. A mesh whose fields do not match (labels or flags of the wrong size, a label
/// that is not a tissue, an out-of-range vertex or load-case node): std::invalid_argument.
void write_material_mesh(const std::filesystem::path& file, const MaterialMesh& mesh,
                         const FemOptions& options = {});

/// The `.inp` text itself (write_material_mesh writes it atomically); for tests and pipes.
void write_inp(std::ostream& os, const MaterialMesh& mesh, const FemOptions& options);

}  // namespace molar::tooth
