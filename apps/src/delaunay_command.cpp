// `molar delaunay`: options → experiments::run_delaunay → the record, printed and written.
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>

#include "cli_support.hpp"
#include "commands.hpp"
#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/families.hpp"
#include "molar/experiments/run.hpp"
#include "molar/io/io.hpp"
#include "molar/triangulation/clock.hpp"
#include "molar/triangulation/thread_policy.hpp"

namespace molar::apps {
namespace {

using namespace molar::triangulation;
using namespace molar::io;

struct DelaunayArgs {
  std::string input;
  std::size_t random_points = 0;
  std::string family = "uniform";
  std::uint64_t seed = 1;
  std::string stats_file;
  bool quiet = false;
  bool no_check = false;
  bool threads_given = false;  ///< --threads on the command line; else thread_policy.hpp decides
  experiments::RunOptions run;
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

int run_delaunay(DelaunayArgs& a) {
  const Stopwatch clock;
  if (a.input.empty() == (a.random_points == 0))
    throw UsageError("give exactly one of INPUT or --random-points N");
  if (!a.run.output.empty() && !is_mesh_extension(a.run.output))
    throw UsageError("-o " + a.run.output.string() +
                     ": unknown output extension (expected .tets, .vtu, .node, .msh, .mesh)");
  try {
    degeneracy::validate(a.run.delaunay.strategy_options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (a.run.timeout_seconds < 0 || !std::isfinite(a.run.timeout_seconds))
    throw UsageError("--timeout: expected seconds >= 0");
  // Outputs never overwrite an input or each other (by file identity), checked before any work.
  std::vector<std::filesystem::path> inputs, outputs;
  if (!a.input.empty()) inputs.push_back(a.input);
  if (!a.run.output.empty()) outputs.push_back(a.run.output);
  if (!a.stats_file.empty()) outputs.push_back(a.stats_file);
  require_distinct_files(inputs, outputs);
  a.run.delaunay.seed = a.seed;
  a.run.check = !a.no_check;
  a.run.delaunay.progress = progress_bar(a.quiet);
  PointSet points;
  std::string source;
  if (a.random_points) {
    points = experiments::family(a.family, a.random_points, a.seed);
    source = (a.family == "uniform" ? std::string("random") : a.family) + ":" +
             std::to_string(a.random_points) + ":seed=" + std::to_string(a.seed);
  } else {
    ReadReport report;
    points = read_points(a.input, &report);
    for (const std::string& w : report.warnings()) std::cerr << "molar delaunay: warning: " << w << '\n';
    source = a.input;
  }
  // Without --threads: all cores, but one thread where the slabs would be too thin (thread_policy.hpp).
  if (!a.threads_given) {
    const ThreadChoice choice = choose_insertion_threads(points);
    a.run.delaunay.threads = choice.threads;
    if (!a.quiet && isatty(STDERR_FILENO)) std::cerr << "molar delaunay: " << choice.reason << '\n';
  }
  const double t_read = clock.seconds();
  experiments::RunRecord r = experiments::run_delaunay(std::move(points), source, a.run);
  if (r.input_error) throw InputError(r.input_error->file, r.input_error->line, r.input_error->reason);
  r.seconds.read = t_read;
  r.seconds.total = clock.seconds();
  if (!a.run.isolated()) r.peak_rss_bytes = experiments::peak_rss_bytes();
  if (!a.stats_file.empty())
    write_atomically(a.stats_file, [&](std::ostream& os) { os << nlohmann::json(r).dump(2) << '\n'; });
  if (!a.quiet) std::cout << experiments::summary_text(r);
  if (a.no_check) return r.outcome == Outcome::unchecked ? 0 : 1;
  return r.outcome == Outcome::valid_delaunay ? 0 : 1;
}

}  // namespace

void add_delaunay_command(CLI::App& app, int& exit_code) {
  auto args = std::make_shared<DelaunayArgs>();
  CLI::App* cmd = app.add_subcommand(
      "delaunay",
      "Triangulate a point set (3D Delaunay, Watson's algorithm) with a chosen predicate backend and "
      "degeneracy strategy, check the result exactly and write it");
  cmd->add_option("INPUT", args->input, "points: .xyz, .node, .off or .ply");
  cmd->add_option("--random-points", args->random_points, "instead of INPUT: N generated points of --family");
  std::string families;
  for (const auto& f : experiments::family_table)
    families += std::string("\n  ") + f.name + ": " + f.description;
  cmd->add_option("--family", args->family, "with --random-points, the point family:" + families)
      ->check(CLI::IsMember(experiments::family_names()))
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of --random-points and of the brio shuffle")
      ->capture_default_str();
  cmd->add_option("--predicates", args->run.delaunay.predicates,
                  "predicate backend:\n" + degeneracy::describe_backends())
      ->check(CLI::IsMember(degeneracy::backend_names()))
      ->capture_default_str();
  cmd->add_option("--strategy", args->run.delaunay.strategy,
                  "degeneracy strategy:\n" + degeneracy::describe_strategies())
      ->check(CLI::IsMember(degeneracy::strategy_names()))
      ->capture_default_str();
  const std::map<std::string, HullMode> hulls{{"infinite", HullMode::infinite}, {"box", HullMode::box}};
  cmd->add_option(
         "--hull", args->run.delaunay.hull,
         "infinite: ghost vertex, exact convex hull; box: the paper's 8-vertex box, deleted at the end")
      ->transform(CLI::CheckedTransformer(hulls))
      ->default_str("infinite");
  cmd->add_option("--box-scale", args->run.delaunay.box_scale,
                  "box mode: box half-width / points' half-extent")
      ->check(finite_positive)
      ->capture_default_str();
  const std::map<std::string, LocateMode> locates{{"walk", LocateMode::walk}, {"scan", LocateMode::scan}};
  cmd->add_option("--locate", args->run.delaunay.locate,
                  "walk: visibility walk + cavity search; scan: test every tetrahedron (the paper's Table 1)")
      ->transform(CLI::CheckedTransformer(locates))
      ->default_str("walk");
  const std::map<std::string, InsertionOrder> orders{
      {"brio", InsertionOrder::brio}, {"hilbert", InsertionOrder::hilbert}, {"input", InsertionOrder::input}};
  cmd->add_option("--order", args->run.delaunay.order, "insertion order")
      ->transform(CLI::CheckedTransformer(orders))
      ->default_str("brio");
  StrategyOptions& so = args->run.delaunay.strategy_options;
  cmd->add_option(
         "--retries", so.retries,
         "reject, steiner: deferrals (retries after the other points) of a refused point before it is "
         "perturbed; 0..50")
      ->capture_default_str();
  cmd->add_option(
         "--perturbation", so.perturbation,
         "perturb, reject, steiner: random move per coordinate, relative to the bounding box's largest "
         "side; in (0, 1)")
      ->capture_default_str();
  cmd->add_option("--strategy-seed", so.seed, "seed of the strategies' perturbations")->capture_default_str();
  cmd->add_option(
         "--steiner-offset", so.steiner_offset,
         "steiner: distance of a Steiner point off the offending face, relative to the face's longest edge; "
         "in (0, 1)")
      ->capture_default_str();
  cmd->add_flag(
      "--isolate", args->run.isolate,
      "run the triangulation in a child process: a crash becomes the outcome 'crashed' (with the signal), "
      "a hang 'timeout'; the stats JSON is still written");
  cmd->add_option("--timeout", args->run.timeout_seconds,
                  "with --isolate (implied): kill the child after S seconds (0 = none)")
      ->capture_default_str();
  cmd->add_option("--memory-limit", args->run.memory_limit_mb,
                  "with --isolate (implied): address-space limit of the child in MiB (0 = none)")
      ->capture_default_str();
  cmd->add_option("-o,--output", args->run.output, "mesh file: .tets, .vtu, .node (+.ele), .msh, .mesh");
  cmd->add_option("--stats", args->stats_file, "write statistics as JSON");
  cmd->add_flag("--no-check", args->no_check, "skip the exact checker");
  cmd->add_option("--check-threads", args->run.check_threads,
                  "threads of the exact checker; 0 = all cores (fewer for small meshes); the verdict and "
                  "counts are the same for every count")
      ->capture_default_str();
  args->run.delaunay.threads = 0;
  CLI::Option* threads = cmd->add_option(
      "--threads", args->run.delaunay.threads,
      "insertion threads; 0 = all cores. Parallel only with an exact backend (adaptive, exact, cgal), "
      "strategy symbolic, --hull infinite and --locate walk, where the Delaunay tetrahedralization is "
      "unique and the .tets are byte-identical for every count; strategies none, reject, perturb and "
      "steiner, the box hull and the scan locate insert sequentially whatever N is. Not given: all "
      "cores, except 1 thread where the slabs of the parallel insertion would be under two point spacings "
      "thick: the mean point spacing (bounding-box volume / points)^(1/3) is half or more of the "
      "thinnest slab (the box's shortest side / cores: a thin column), or the box is flat. Measured at "
      "1M points, 2 threads against 1: uniform 1.7x, grid 1.7x, rings 1.76x, contours 1.45x, sphere "
      "1.02x");
  threads->default_str("chosen from the input");
  cmd->add_flag("--quiet", args->quiet, "print nothing on success");
  cmd->callback([args, threads, &exit_code] {
    args->threads_given = threads->count() > 0;
    exit_code = run_delaunay(*args);
  });
  cmd->footer(
      "Exit codes: 0 valid Delaunay, 1 the check failed (invalid, not Delaunay, failed, crashed, timeout), 2 "
      "bad "
      "input or usage.");
}

}  // namespace molar::apps
