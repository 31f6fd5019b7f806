// `molar delaunay`: triangulate a point set with a chosen backend × strategy, check it exactly,
// write it, and report statistics.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/families.hpp"
#include "molar/triangulation/checker.hpp"
#include "molar/triangulation/io.hpp"

namespace molar::apps {
namespace {

using namespace molar::triangulation;
using clock_type = std::chrono::steady_clock;

double since(clock_type::time_point t0) {
  return std::chrono::duration<double>(clock_type::now() - t0).count();
}

std::size_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux reports kilobytes
}

struct DelaunayArgs {
  std::string input;
  std::size_t random_points = 0;
  std::uint64_t seed = 1;
  std::string output;
  std::string stats_file;
  bool no_check = false;
  bool quiet = false;
  DelaunayOptions options;
};

/// A progress line on stderr, only when stderr is a terminal.
std::function<void(std::size_t, std::size_t)> progress_bar(bool quiet) {
  if (quiet || !isatty(STDERR_FILENO)) return {};
  return [](std::size_t done, std::size_t total) {
    const int pct = total ? static_cast<int>(100.0 * double(done) / double(total)) : 100;
    std::fprintf(stderr, "\rinserting %zu/%zu points (%d%%)%s", done, total, pct, done == total ? "\n" : "");
    std::fflush(stderr);
  };
}

nlohmann::json stats_json(const DelaunayStats& s) {
  return {{"points", s.points},
          {"vertices", s.vertices},
          {"duplicates", s.duplicates},
          {"tetrahedra", s.tetrahedra},
          {"unresolved", s.unresolved},
          {"walk_steps", s.walk_steps},
          {"conflict_tests", s.conflict_tests},
          {"cavity_tets", s.cavity_tets},
          {"max_cavity", s.max_cavity},
          {"inconsistent_cavities", s.inconsistent_cavities},
          {"mesh_bytes", s.mesh_bytes}};
}

/// Box mode: how the paper's bounding box changes the result against the true (infinite-mode)
/// triangulation of the same points, backend and strategy.
nlohmann::json compare_box(const PointSet& points, const DelaunayArgs& a, const DelaunayResult& boxed) {
  DelaunayOptions o = a.options;
  o.hull = HullMode::infinite;
  o.progress = {};
  const DelaunayResult truth = degeneracy::triangulate(points, o);
  const auto t = canonical_tets(truth.tets), b = canonical_tets(boxed.tets);
  std::vector<Tet> lost, extra;
  std::set_difference(t.begin(), t.end(), b.begin(), b.end(), std::back_inserter(lost));
  std::set_difference(b.begin(), b.end(), t.begin(), t.end(), std::back_inserter(extra));
  return {{"true_tetrahedra", t.size()},
          {"lost_tetrahedra", lost.size()},
          {"extra_tetrahedra", extra.size()},
          {"lost_points", boxed.stats.box_lost_points},
          {"box_scale", a.options.box_scale}};
}

int run_delaunay(const DelaunayArgs& a) {
  const auto t_start = clock_type::now();
  if (a.input.empty() == (a.random_points == 0))
    throw UsageError("give exactly one of INPUT or --random-points N");
  PointSet points;
  std::string source;
  auto t0 = clock_type::now();
  if (a.random_points) {
    points = experiments::uniform_cube(a.random_points, a.seed);
    source = "random:" + std::to_string(a.random_points) + ":seed=" + std::to_string(a.seed);
  } else {
    points = read_points(a.input);
    source = a.input;
  }
  const double t_read = since(t0);
  if (!a.output.empty() && !is_mesh_extension(a.output))
    throw UsageError("-o " + a.output + ": unknown output extension (expected .tets, .vtu, .node, .msh, .mesh)");

  DelaunayOptions options = a.options;
  options.seed = a.seed;
  options.progress = progress_bar(a.quiet);
  DelaunayResult r;
  try {
    r = degeneracy::triangulate(points, options);
  } catch (const degeneracy::DegenerateInput& e) {
    throw InputError(source, 0, e.what());
  }

  nlohmann::json j;
  j["input"] = source;
  j["options"] = {{"predicates", options.predicates},
                  {"strategy", options.strategy},
                  {"hull", options.hull == HullMode::box ? "box" : "infinite"},
                  {"locate", options.locate == LocateMode::scan ? "scan" : "walk"},
                  {"order", options.order == InsertionOrder::brio      ? "brio"
                            : options.order == InsertionOrder::hilbert ? "hilbert"
                                                                       : "input"},
                  {"seed", a.seed},
                  {"box_scale", options.box_scale}};
  j.update(stats_json(r.stats));
  j["predicates"] = r.predicate_stats;
  j["strategy"] = r.strategy_stats;

  Outcome outcome = r.outcome;
  double t_check = 0;
  if (r.outcome == Outcome::failed) {
    j["failure"] = r.failure;
  } else if (!a.no_check) {
    auto tc = clock_type::now();
    CheckOptions co;
    co.require_convex_hull = options.hull == HullMode::infinite;
    const CheckReport report = check_mesh(points, r.tets, co, r.neighbours);
    t_check = since(tc);
    outcome = report.outcome;
    j["check"] = to_json(report.counts);
  } else {
    j["check"] = nullptr;
  }
  if (options.hull == HullMode::box && r.outcome != Outcome::failed) j["box"] = compare_box(points, a, r);
  j["outcome"] = a.no_check && outcome != Outcome::failed ? "unchecked" : std::string(to_string(outcome));

  double t_write = 0;
  if (!a.output.empty() && r.outcome != Outcome::failed) {
    auto tw = clock_type::now();
    MeshData mesh;
    mesh.points = std::move(points);
    mesh.tets = std::move(r.tets);
    write_mesh(a.output, mesh);
    t_write = since(tw);
  }
  j["seconds"] = {{"read", t_read},
                  {"order", r.stats.seconds_order},
                  {"insert", r.stats.seconds_insert},
                  {"build", r.stats.seconds_order + r.stats.seconds_insert},
                  {"extract", r.stats.seconds_extract},
                  {"check", t_check},
                  {"write", t_write},
                  {"total", since(t_start)}};
  j["peak_rss_bytes"] = peak_rss_bytes();
  if (!a.stats_file.empty())
    write_atomically(a.stats_file, [&](std::ostream& os) { os << j.dump(2) << '\n'; });

  if (!a.quiet) {
    std::cout << "molar delaunay " << source << ": " << options.predicates << "/" << options.strategy << "\n"
              << "  points " << r.stats.points << ", vertices " << r.stats.vertices << ", duplicates "
              << r.stats.duplicates << ", unresolved " << r.stats.unresolved << "\n"
              << "  tetrahedra " << r.stats.tetrahedra << ", build " << r.stats.seconds_order + r.stats.seconds_insert
              << " s, peak " << double(peak_rss_bytes()) / double(std::max<std::size_t>(r.stats.points, 1))
              << " bytes/point\n";
    if (j.contains("box")) std::cout << "  box: " << j["box"].dump() << "\n";
    if (r.outcome == Outcome::failed) std::cout << "  failed: " << r.failure << "\n";
    if (j.contains("check") && !j["check"].is_null()) {
      std::cout << "  check:";
      for (auto& [k, v] : j["check"].items())
        if (v.is_number() && v.get<double>() != 0 && k != "vertices" && k != "tetrahedra" && k != "boundary_faces")
          std::cout << " " << k << "=" << v;
      std::cout << "\n";
    }
    std::cout << "  outcome " << j["outcome"].get<std::string>() << "\n";
  }
  if (a.no_check) return outcome == Outcome::failed ? 1 : 0;
  return outcome == Outcome::valid_delaunay ? 0 : 1;
}

}  // namespace

void add_delaunay_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<DelaunayArgs>();
  CLI::App* cmd = app.add_subcommand(
      "delaunay",
      "Triangulate a point set (3D Delaunay, Watson's algorithm) with a chosen predicate backend and "
      "degeneracy strategy, check the result exactly and write it");
  cmd->add_option("INPUT", args->input, "points: .xyz, .node, .off or .ply");
  cmd->add_option("--random-points", args->random_points, "instead of INPUT: N uniform points in the unit cube");
  cmd->add_option("--seed", args->seed, "seed of --random-points and of the brio shuffle")->capture_default_str();
  cmd->add_option("--predicates", args->options.predicates, "predicate backend")
      ->check(CLI::IsMember({"floating", "adaptive", "exact", "cgal"}))
      ->capture_default_str();
  cmd->add_option("--strategy", args->options.strategy, "degeneracy strategy")
      ->check(CLI::IsMember(degeneracy::strategy_names()))
      ->capture_default_str();
  const std::map<std::string, HullMode> hulls{{"infinite", HullMode::infinite}, {"box", HullMode::box}};
  cmd->add_option("--hull", args->options.hull,
                  "infinite: ghost vertex, exact convex hull; box: the paper's 8-vertex box, deleted at the end")
      ->transform(CLI::CheckedTransformer(hulls))
      ->default_str("infinite");
  cmd->add_option("--box-scale", args->options.box_scale, "box mode: box half-width / points' half-extent")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  const std::map<std::string, LocateMode> locates{{"walk", LocateMode::walk}, {"scan", LocateMode::scan}};
  cmd->add_option("--locate", args->options.locate,
                  "walk: visibility walk + cavity search; scan: test every tetrahedron (the paper's Table 1)")
      ->transform(CLI::CheckedTransformer(locates))
      ->default_str("walk");
  const std::map<std::string, InsertionOrder> orders{
      {"brio", InsertionOrder::brio}, {"hilbert", InsertionOrder::hilbert}, {"input", InsertionOrder::input}};
  cmd->add_option("--order", args->options.order, "insertion order")
      ->transform(CLI::CheckedTransformer(orders))
      ->default_str("brio");
  cmd->add_option("-o,--output", args->output, "mesh file: .tets, .vtu, .node (+.ele), .msh, .mesh");
  cmd->add_option("--stats", args->stats_file, "write statistics as JSON");
  cmd->add_flag("--no-check", args->no_check, "skip the exact checker");
  cmd->add_flag("--quiet", args->quiet, "print nothing on success");
  cmd->callback([args, &exit_code] { exit_code = run_delaunay(*args); });
  cmd->footer(
      "Exit codes: 0 valid Delaunay, 1 the check failed (invalid, not Delaunay, failed), 2 bad input or usage.");
}

}  // namespace molar::apps
