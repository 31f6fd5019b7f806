// `molar mesh`: slices (a slice file, or the built-in phantom) to a labelled, carved, repaired
// multi-material tetrahedral mesh, written in the FEM formats the extensions name.
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "commands.hpp"
#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/run.hpp"
#include "molar/io/atomic.hpp"
#include "molar/io/mesh.hpp"
#include "molar/tooth/fem_export.hpp"
#include "molar/tooth/phantom.hpp"
#include "molar/tooth/quality.hpp"
#include "molar/tooth/slices.hpp"
#include "molar/tooth/solids.hpp"
#include "molar/tooth/tooth_mesher.hpp"
#include "molar/triangulation/checker.hpp"
#include "molar/triangulation/clock.hpp"
#include "surface_slicing.hpp"

namespace molar::apps {
namespace {

struct MeshArgs {
  std::vector<std::string> inputs;
  SurfaceSlicingArgs slicing;
  std::string materials = "enamel,dentine,pulp";
  std::string predicates = "adaptive";
  std::string strategy = "symbolic";
  double point_spacing = 0.25;
  double tolerance = 0.05;
  std::string interior = "auto";
  std::string layers = "none";
  std::string repair = "on";
  std::string flips = "on";
  double flip_target = 20.0;
  std::string labels = "auto";
  int phantom_slices = 12;
  double phantom_spacing = 1.0;
  std::optional<double> phantom_start;
  std::vector<std::string> outputs;
  std::string stats;
  std::string element = "C3D4";
  std::string materials_file;
  std::optional<double> load;
};

/// Nodes whose height along the slicing axis is that of the lowest or the highest cut.
std::vector<triangulation::Index> nodes_at_height(const tooth::MaterialMesh& mesh,
                                                  const tooth::SliceFrame& frame, double height) {
  std::vector<triangulation::Index> out;
  const double tolerance = 1e-9 * std::max(1.0, std::abs(height));
  const auto& p = mesh.mesh.points;
  for (std::size_t i = 0; i < p.size(); ++i) {
    double h = 0;
    for (int k = 0; k < 3; ++k) h += (p[i][k] - frame.origin[k]) * frame.axis[k];
    if (std::abs(h - height) <= tolerance) out.push_back(static_cast<triangulation::Index>(i));
  }
  return out;
}

constexpr const char* mesh_description =
    R"(Mesh a tooth into labelled tetrahedra (enamel 1, dentine 2, pulp 3).

INPUT is a slice file (.json, `molar slices`); or closed surfaces (.stl .off .ply) with one --material
each, cut first with the options of `molar slices from-stl` (--spacing, --axis or --axes/--tooth,
--cej, --convention nested|tissue|auto, --strict, ...); or nothing: the built-in lower molar phantom
cut into 12 slices 1 mm apart (the published method's set-up). Stages (tooth/README.md, "The tooth mesh"):
  1 points     the contours' B-spline points (--point-spacing) and, with --interior auto, a grid on
               each cut inside the tooth, as fine as the cuts are apart, kept half a spacing off the
               contours; with --layers, planes of points between the cuts: on each, the labelling
               fields' zero sets (the cuts' contour points moved onto them) a point spacing apart,
               and on the middle one the interior grid;
  2 delaunay   the chosen --predicates x --strategy (default adaptive/symbolic);
  3 conformity every tetrahedron between two adjacent cuts (a point on the crossed cut kills each
               one that spans a cut) and every contour segment a mesh edge (encroached segments
               split at their midpoints), each point inserted through the core;
  4 labels     a tetrahedron with a face in a cut takes that face's region in the slice; the others
               the shape-based interpolation of the slices' signed distances at their centroid, or
               the true solids where the input has them (the phantom's implicit tissues; the
               surfaces, by CGAL's Side_of_triangle_mesh and AABB distances), corrected to agree
               with the slices on every cut (--labels slices forces the slice rule);
  5 carving    the outside removed; detached pieces and islands of a material below 0.1 % of the
               tooth's volume removed or absorbed by their surroundings; a piece left apart (its
               tetrahedra in a cut keep the slice's label) joined to another piece of its material
               through at most 4 tetrahedra between the cuts, which take that material;
  6 repair     tetrahedra whose label disagrees with the field at an edge midpoint or face centroid by
               more than 0.05 mm, and material surfaces with non-manifold edges, repaired by inserting
               the zero crossing (or midpoint) of the longest offending edge, at most 8 rounds, no
               edge shorter than 0.2 x the point spacing; what is left is reported.
  7 flips      sliver removal: 2-3, 3-2 and 4-4 flips inside each material, each new tetrahedron
               exactly positive and within one slab, for tetrahedra with an angle within
               --flip-target degrees of 0 or 180; points, cut faces, interfaces and the outer
               surface stay, the mesh is no longer Delaunay (--flips off keeps it Delaunay);
  8 quality    dihedral angles, radius ratio, aspect and edge ratios, scaled Jacobian per material.
Outputs (-o, several allowed, format by extension; tooth/README.md, "FEM exports"): .vtu (cell
data "material", point data "steiner" and "interface"), .msh (Gmsh 4.1, one physical group per
material with its name), .inp (Abaqus/CalculiX: C3D4 or --element C3D10, one *ELSET per material,
*MATERIAL/*ELASTIC/*SOLID SECTION in mm-N-MPa from the defaults or --materials-file; with --load F a
static step: the lowest cut's nodes fixed, a total force F (N) along -axis shared by the highest
cut's nodes), .mesh (Medit, material as reference), .node (+.ele, region attribute), .tets.
--stats writes the report as JSON. Exit codes: 0 success, 1 the exact checker found the mesh
invalid, 2 bad input or usage (nothing is written).)";

}  // namespace

void add_mesh_command(CLI::App& app, int& exit_code) {
  auto a = std::make_shared<MeshArgs>();
  auto* sub = app.add_subcommand("mesh", "Labelled multi-material tetrahedral mesh of a tooth");
  sub->description(mesh_description);
  sub->add_option("input", a->inputs,
                  "slice file (.json), or closed surfaces (.stl .off .ply); none: the built-in phantom")
      ->check(CLI::ExistingFile);
  add_surface_slicing_options(sub, a->slicing);
  sub->add_option("--materials", a->materials,
                  "enamel,dentine,pulp (three tissues) or enamel (the tooth as one solid, the paper's "
                  "enamel-only mesh)")
      ->check(CLI::IsMember({"enamel,dentine,pulp", "enamel"}))
      ->capture_default_str();
  sub->add_option("--predicates", a->predicates, "predicate backend")
      ->check(CLI::IsMember(degeneracy::backend_names()))
      ->capture_default_str();
  sub->add_option("--strategy", a->strategy, "degeneracy strategy")
      ->check(CLI::IsMember(degeneracy::strategy_names()))
      ->capture_default_str();
  sub->add_option("--point-spacing", a->point_spacing, "arc length between contour points (mm)")
      ->check(finite_positive)
      ->capture_default_str();
  sub->add_option("--tolerance", a->tolerance, "B-spline fit tolerance (mm)")
      ->check(finite_positive)
      ->capture_default_str();
  sub->add_option("--interior", a->interior, "interior points on each cut: auto or none")
      ->check(CLI::IsMember({"auto", "none"}))
      ->capture_default_str();
  sub->add_option("--layers", a->layers,
                  "points between the cuts: none (the published method), auto (layers about one point "
                  "spacing apart) or a number of layers per slab; each layer gets the material "
                  "boundaries' points and its middle one an interior grid")
      ->check(CLI::IsMember({"none", "auto"}) | CLI::Range(0, 64))
      ->capture_default_str();
  sub->add_option("--repair", a->repair, "interface repair: on or off")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  sub->add_option("--flips", a->flips,
                  "sliver flips inside each material after the repair: on or off (off keeps the "
                  "Delaunay mesh)")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  sub->add_option("--flip-target", a->flip_target,
                  "flips work on tetrahedra with a dihedral angle within this many degrees of 0 or 180")
      ->check(CLI::Range(0.1, 60.0))
      ->capture_default_str();
  sub->add_option("--labels", a->labels,
                  "between cuts: auto (the true solids where the input has them, else the slices) or "
                  "slices")
      ->check(CLI::IsMember({"auto", "slices"}))
      ->capture_default_str();
  sub->add_option("--phantom-slices", a->phantom_slices, "phantom: number of cuts")
      ->check(CLI::Range(2, 10000))
      ->capture_default_str();
  sub->add_option("--phantom-spacing", a->phantom_spacing, "phantom: distance between cuts (mm)")
      ->check(finite_positive)
      ->capture_default_str();
  sub->add_option("--phantom-start", a->phantom_start,
                  "phantom: height of the first cut (mm above the CEJ; default: the cuts centred as "
                  "the paper's, -4.5 for 12 cuts 1 mm apart)")
      ->check(CLI::Number);
  sub->add_option("-o,--output", a->outputs, "mesh files to write (.vtu .msh .inp .mesh .node .tets)");
  sub->add_option("--element", a->element, ".inp element: C3D4 or C3D10 (straight-sided mid-edge nodes)")
      ->check(CLI::IsMember({"C3D4", "C3D10"}))
      ->capture_default_str();
  sub->add_option("--materials-file", a->materials_file,
                  "elastic constants (JSON: {\"enamel\": {\"E\": 84100, \"nu\": 0.33}, ...}, MPa)")
      ->check(CLI::ExistingFile);
  sub->add_option("--load", a->load,
                  ".inp: a static step, the lowest cut fixed and this total force (N) on the highest cut")
      ->check(finite_positive);
  sub->add_option("--stats", a->stats, "write the report as JSON");
  sub->callback([a, &exit_code] {
    std::vector<std::filesystem::path> inputs, outputs;
    const bool slice_file =
        a->inputs.size() == 1 && std::filesystem::path(a->inputs[0]).extension() == ".json";
    for (const auto& i : slice_file ? a->inputs : slicing_inputs(a->inputs, a->slicing))
      inputs.emplace_back(i);
    if (!a->materials_file.empty()) inputs.emplace_back(a->materials_file);
    for (const auto& o : a->outputs) {
      const std::filesystem::path path(o);
      if (!tooth::is_fem_extension(path) && path.extension() != ".tets")
        throw UsageError("mesh: " + o + ": unknown mesh extension (.vtu .msh .inp .mesh .node .tets)");
      outputs.emplace_back(o);  // a .node's .ele is among its companions (io::companion_files)
    }
    if (!a->stats.empty()) outputs.emplace_back(a->stats);
    io::require_distinct_files(inputs, outputs);

    tooth::SliceSet set;
    tooth::SolidOracle solid;
    std::string file = a->inputs.empty() ? std::string("phantom") : a->inputs.front();
    if (a->inputs.empty()) {
      file = "phantom";
      const auto heights = tooth::phantom_heights(a->phantom_slices, a->phantom_spacing, a->phantom_start);
      if (stderr_is_terminal()) std::cerr << "cutting the phantom at " << heights.size() << " heights...\n";
      auto phantom = std::make_shared<const tooth::MolarPhantom>();
      set = tooth::phantom_slices(*phantom, heights);
      solid = tooth::phantom_solids(phantom);
    } else if (slice_file) {
      set = tooth::read_slices(a->inputs[0]);
    } else {
      auto sliced = slice_surface_files(a->inputs, a->slicing, "mesh");
      std::cout << sliced.result.report.to_text();
      set = std::move(sliced.result.slices);
      solid = tooth::surface_solids(sliced.surfaces, sliced.boundaries, sliced.result.report.used, set.frame);
    }
    tooth::FemOptions fem;
    if (!a->materials_file.empty()) fem.materials = tooth::read_material_table(a->materials_file);
    fem.order = a->element == "C3D10" ? tooth::ElementOrder::quadratic : tooth::ElementOrder::linear;
    tooth::ToothMeshOptions o;
    o.enamel_only = a->materials == "enamel";
    o.predicates = a->predicates;
    o.strategy = a->strategy;
    o.points.point_spacing = a->point_spacing;
    o.points.fit.tolerance = a->tolerance;
    o.interior_spacing = a->interior == "auto" ? -1.0 : 0.0;
    o.layers = a->layers == "auto" ? -1 : a->layers == "none" ? 0 : std::stoi(a->layers);
    o.repair = a->repair == "on";
    o.improve = a->flips == "on";
    o.flip_target_degrees = a->flip_target;
    o.slice_labels = a->labels == "slices";
    if (stderr_is_terminal())
      o.progress = [](const std::string& stage) { std::cerr << "mesh: " << stage << "...\n"; };
    tooth::ToothMeshReport report;
    const tooth::MaterialMesh mesh = tooth::mesh_slices(set, o, report, solid, file);

    triangulation::CheckOptions co;
    co.require_convex_hull = false;
    triangulation::Stopwatch check_clock;
    const auto check = triangulation::check_mesh(mesh.mesh.points, mesh.mesh.tets, co);
    const double check_seconds = check_clock.seconds();
    triangulation::Stopwatch quality_clock;
    const tooth::QualityReport quality = tooth::quality(mesh);
    const double quality_seconds = quality_clock.seconds();
    const bool valid =
        check.outcome != triangulation::Outcome::invalid && check.outcome != triangulation::Outcome::failed;
    if (a->load) {
      tooth::FemLoadCase load;
      load.fixed_nodes = nodes_at_height(mesh, set.frame, set.slices.front().height);
      load.loaded_nodes = nodes_at_height(mesh, set.frame, set.slices.back().height);
      for (int k = 0; k < 3; ++k) load.total_force[k] = -*a->load * set.frame.axis[k];
      fem.load_case = load;
    }
    for (const auto& out : a->outputs) {
      if (std::filesystem::path(out).extension() == ".tets")
        io::write_mesh(out, mesh.mesh);
      else
        tooth::write_material_mesh(out, mesh, fem);
    }
    if (!a->stats.empty()) {
      nlohmann::json j = tooth::to_json(report);
      j["source"] = file;
      j["check"] = triangulation::to_json(check);
      j["quality"] = tooth::to_json(quality);
      j["seconds"]["check"] = check_seconds;
      j["seconds"]["quality"] = quality_seconds;
      j["options"] = {{"materials", a->materials},    {"predicates", a->predicates},
                      {"strategy", a->strategy},      {"point_spacing", a->point_spacing},
                      {"tolerance", a->tolerance},    {"interior", a->interior},
                      {"layers", a->layers},          {"repair", a->repair},
                      {"labels", a->labels},          {"flips", a->flips},
                      {"flip_target", a->flip_target}};
      j["provenance"] = experiments::current_provenance_json();  // papers/ names it in its captions
      io::write_atomically(a->stats, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
    }
    std::cout << "mesh of " << file << " (" << report.slices << " slices, " << a->predicates << "/"
              << a->strategy << ")\n"
              << tooth::summary_text(report) << tooth::quality_table(quality)
              << "exact check: " << to_string(check.outcome) << "\n";
    for (const auto& out : a->outputs) std::cout << "wrote " << out << "\n";
    exit_code = valid ? 0 : 1;
  });
}

}  // namespace molar::apps
