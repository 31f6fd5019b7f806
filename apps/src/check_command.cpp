// `molar check`: judge a tetrahedral mesh with the exact checker (triangulation/checker.hpp).
//
//   molar check MESH                 a mesh file (.vtu, .node/.ele, .msh, .mesh; io.hpp read_mesh)
//   molar check POINTS MESH.tets     a point file and a canonical .tets file indexing it
//                                    (unoriented: each tetrahedron is oriented positively first)
//
// Exit code 0 when the mesh is valid (Delaunay or not), 1 when it is invalid, 2 for bad input.
#include <chrono>
#include <cstddef>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <utility>
#include <vector>

#include "commands.hpp"
#include "molar/io/io.hpp"
#include "molar/triangulation/checker.hpp"

namespace molar::apps {
namespace {

namespace tri = molar::triangulation;

struct CheckArgs {
  std::vector<std::string> inputs;
  bool no_hull = false;
  std::string json_file;
  bool quiet = false;
  unsigned threads = 0;
};

/// The index of the first Steiner vertex: Steiner points follow the input points (DESIGN.md), so
/// the checker excuses every point from there on. Flags that are not a suffix would excuse input
/// points too: that file is refused.
std::size_t first_steiner(const tri::MeshData& mesh, const std::string& file) {
  const auto& flags = mesh.points.steiner;
  std::size_t first = flags.size();
  for (std::size_t i = 0; i < flags.size(); ++i)
    if (flags[i] != 0) {
      first = i;
      break;
    }
  for (std::size_t i = first; i < flags.size(); ++i)
    if (flags[i] == 0)
      throw io::InputError(file, 0,
                           "point " + std::to_string(first) + " is flagged Steiner but point " +
                               std::to_string(i) +
                               " after it is not: Steiner points must follow the input points");
  return first == flags.size() ? mesh.points.size() : first;
}

void print_summary(std::ostream& out, const tri::CheckReport& report, std::size_t points, double seconds) {
  const tri::CheckCounts& c = report.counts;
  out << "outcome: " << tri::to_string(report.outcome) << '\n';
  out << "  " << points << " points, " << c.vertices << " vertices, " << c.tetrahedra << " tetrahedra, "
      << c.boundary_faces << " boundary faces (checked in " << std::setprecision(3) << seconds << " s)\n";
  // Every count except the sizes printed above; only the non-zero ones, so a clean mesh prints none.
  const nlohmann::json counts = tri::to_json(c);
  for (const auto& [key, value] : counts.items()) {
    if (key == "vertices" || key == "tetrahedra" || key == "boundary_faces" || key == "interior_faces")
      continue;
    if (value.is_number() && value.get<double>() != 0) out << "  " << key << ": " << value << '\n';
  }
}

int run_check(const CheckArgs& args) {
  // Before any work: the report must not replace a mesh it judges (`check c.vtu --json c.vtu`).
  const std::vector<std::filesystem::path> inputs(args.inputs.begin(), args.inputs.end());
  const std::vector<std::filesystem::path> outputs{args.json_file};
  io::require_distinct_files(inputs, outputs);
  tri::MeshData mesh;
  io::ReadReport read_report;
  if (args.inputs.size() == 1) {
    if (std::filesystem::path(args.inputs[0]).extension() == ".tets")
      throw UsageError("a .tets file holds no points: use `molar check POINTS " + args.inputs[0] + "`");
    mesh = io::read_mesh(args.inputs[0], &read_report);
  } else {
    mesh.points = io::read_points(args.inputs[0], &read_report);
    mesh.tets = io::read_tets(args.inputs[1], mesh.points.size());
    // Canonical .tets lists each tetrahedron's indices ascending, without orientation: orient each
    // one positively first, so only flat tetrahedra (not inverted ones) can show up from this form.
    tri::orient_positively(mesh.points, mesh.tets);
  }

  // Points flagged as Steiner points (by a writer that can carry the flag) need not be vertices.
  const std::size_t input_points = first_steiner(mesh, args.inputs[0]);
  for (const std::string& w : read_report.warnings()) std::cerr << "molar check: warning: " << w << '\n';

  tri::CheckOptions options;
  options.require_convex_hull = !args.no_hull;
  options.input_points = input_points;
  options.threads = args.threads;
  const auto start = std::chrono::steady_clock::now();
  const tri::CheckReport report = tri::check_mesh(mesh.points, mesh.tets, options);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!args.json_file.empty()) {
    nlohmann::json j = tri::to_json(report);
    j["points"] = mesh.points.size();
    j["inputs"] = args.inputs;
    j["require_convex_hull"] = options.require_convex_hull;
    j["seconds"] = seconds;
    j["threads"] = args.threads;
    io::write_atomically(args.json_file, [&j](std::ostream& out) { out << j.dump(2) << '\n'; });
  }
  if (!args.quiet) print_summary(std::cout, report, mesh.points.size(), seconds);
  return tri::is_valid(report.outcome) ? 0 : 1;
}

}  // namespace

void add_check_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<CheckArgs>();
  auto* cmd =
      app.add_subcommand("check",
                         "Judge a tetrahedral mesh with exact predicates: MESH, or POINTS MESH.tets.\n"
                         "Exit code 0 valid (Delaunay or not), 1 invalid, 2 bad input.");
  cmd->add_option("files", args->inputs, "MESH (.vtu .node .ele .msh .mesh), or POINTS and MESH.tets")
      ->required()
      ->expected(1, 2)
      ->type_name("MESH | POINTS MESH.tets");
  cmd->add_flag("--no-hull", args->no_hull,
                "do not require the boundary to be the convex hull (box-mode meshes)");
  cmd->add_option("--json", args->json_file, "write the report (outcome and every count) to FILE");
  cmd->add_option("--threads", args->threads,
                  "threads for the checker's passes; 0 = all cores (fewer for small meshes). The report "
                  "is the same for every thread count")
      ->capture_default_str();
  cmd->add_flag("--quiet,-q", args->quiet, "print nothing; the exit code tells the outcome");
  cmd->callback([args, &exit_code] { exit_code = run_check(*args); });
}

}  // namespace molar::apps
