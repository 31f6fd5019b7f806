// molar-mesh3-phantom: CGAL Mesh_3's mesh of the phantom molar, the reference `molar mesh` is
// compared with (experiments/mesh3_reference.hpp; tooth/README.md, "Quality").
//
//   molar-mesh3-phantom [--facet-angle 25] [--facet-size 0.6] [--facet-distance 0.03]
//                       [--cell-radius-edge-ratio 3] [--cell-size 0.8] [--relative-error-bound 1e-6]
//                       [--no-perturb] [--no-exude] [--perturb-time-limit 0] [--exude-time-limit 0]
//                       [--seed 0] [-o MESH.vtu|.mesh|...] [--json FILE]
//
// Prints the quality table (tooth/quality.hpp), the meshing time and the per-material volumes;
// --json writes them as one object. Exit codes: 0 success, 2 usage, 1 failure.
#include <CGAL/version_macros.h>

#include <CLI/CLI.hpp>
#include <cstdio>
#include <exception>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>

#include "molar/experiments/mesh3_reference.hpp"
#include "molar/io/atomic.hpp"
#include "molar/io/mesh.hpp"
#include "molar/tooth/quality.hpp"

int main(int argc, char** argv) {
  namespace ex = molar::experiments;
  ex::Mesh3Options o;
  std::string output, json_file;
  bool no_perturb = false, no_exude = false;

  CLI::App app{"CGAL Mesh_3 reference mesh of the phantom lower first molar (enamel 1, dentine 2, pulp 3)"};
  app.set_version_flag("--version", "molar-mesh3-phantom 0.1.0");
  auto positive = CLI::PositiveNumber;
  app.add_option("--facet-angle", o.facet_angle, "lower bound on surface facet angles (degrees, <= 30)")
      ->check(CLI::Range(1.0, 30.0))
      ->capture_default_str();
  app.add_option("--facet-size", o.facet_size, "upper bound on surface Delaunay ball radii (mm)")
      ->check(positive)
      ->capture_default_str();
  app.add_option("--facet-distance", o.facet_distance, "upper bound on facet to surface distance (mm)")
      ->check(positive)
      ->capture_default_str();
  app.add_option("--cell-radius-edge-ratio", o.cell_radius_edge_ratio,
                 "upper bound on tetrahedron circumradius / shortest edge (>= 2)")
      ->check(CLI::Range(2.0, 1e6))
      ->capture_default_str();
  app.add_option("--cell-size", o.cell_size, "upper bound on tetrahedron circumradii (mm)")
      ->check(positive)
      ->capture_default_str();
  app.add_option("--relative-error-bound", o.relative_error_bound,
                 "surface bisection stops below this times half the box diagonal")
      ->check(CLI::Range(1e-12, 1e-1))
      ->capture_default_str();
  app.add_flag("--no-perturb", no_perturb, "skip sliver perturbation");
  app.add_flag("--no-exude", no_exude, "skip sliver exudation");
  app.add_option("--perturb-time-limit", o.perturb_time_limit,
                 "seconds, 0 = none (CGAL's default: the refinement time)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--exude-time-limit", o.exude_time_limit,
                 "seconds, 0 = none (CGAL's default: the refinement time)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--seed", o.seed, "CGAL::Random seed of the initial surface points")->capture_default_str();
  app.add_option("-o,--output", output, "labelled mesh (.vtu, .mesh, .msh, .node, .tets)");
  app.add_option("--json", json_file, "quality report, time and volumes as JSON");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  if (!output.empty() && !molar::io::is_mesh_extension(output)) {
    std::cerr << "molar-mesh3-phantom: " << output
              << ": not a mesh extension (.vtu .mesh .msh .node .tets)\n";
    return 2;
  }
  o.perturb = !no_perturb;
  o.exude = !no_exude;

  try {
    const molar::tooth::MolarPhantom phantom;
    const ex::Mesh3Result r = ex::mesh3_phantom(phantom, o);
    const molar::tooth::QualityReport q = molar::tooth::quality(r.mesh);
    std::cout << "CGAL Mesh_3 (sequential) of the phantom: " << r.mesh.mesh.points.size() << " vertices, "
              << r.mesh.tet_count() << " tetrahedra, " << r.surface_facets << " surface facets, "
              << r.seconds_mesh << " s (CPU " << r.cpu_seconds_mesh << " s)\n"
              << molar::tooth::quality_table(q);
    if (r.reoriented) std::cout << r.reoriented << " tetrahedra were reoriented\n";
    if (!output.empty()) {
      molar::io::write_mesh(output, r.mesh.mesh);
      std::cout << "wrote " << output << "\n";
    }
    if (!json_file.empty()) {
      nlohmann::json volumes = nlohmann::json::object();
      for (const auto& m : q.materials) volumes[m.name] = m.volume;
      const nlohmann::json j{{"mesher", "CGAL Mesh_3 " CGAL_STR(CGAL_VERSION) " (Sequential_tag)"},
                             {"criteria",
                              {{"facet_angle", o.facet_angle},
                               {"facet_size", o.facet_size},
                               {"facet_distance", o.facet_distance},
                               {"cell_radius_edge_ratio", o.cell_radius_edge_ratio},
                               {"cell_size", o.cell_size},
                               {"relative_error_bound", o.relative_error_bound},
                               {"perturb", o.perturb},
                               {"exude", o.exude},
                               {"perturb_time_limit", o.perturb_time_limit},
                               {"exude_time_limit", o.exude_time_limit},
                               {"seed", o.seed}}},
                             {"vertices", r.mesh.mesh.points.size()},
                             {"tetrahedra", r.mesh.tet_count()},
                             {"surface_facets", r.surface_facets},
                             {"reoriented", r.reoriented},
                             {"seconds", r.seconds_mesh},
                             {"cpu_seconds", r.cpu_seconds_mesh},
                             {"volumes", volumes},
                             {"quality", molar::tooth::to_json(q)}};
      molar::io::write_atomically(json_file, [&](std::ostream& out) { out << j.dump(2) << "\n"; });
      std::cout << "wrote " << json_file << "\n";
    }
  } catch (const std::exception& e) {
    std::cerr << "molar-mesh3-phantom: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
