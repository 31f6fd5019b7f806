// `molar delaunay`: triangulate a point set with a chosen backend × strategy, check it exactly,
// write it, and report statistics.
#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/families.hpp"
#include "molar/experiments/isolation.hpp"
#include "molar/triangulation/checker.hpp"
#include "molar/io/io.hpp"

namespace molar::apps {
namespace {

using namespace molar::triangulation;
using namespace molar::io;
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
  bool isolate = false;
  double timeout = 0;
  std::size_t memory_limit_mb = 0;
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
          {"huge_cavities", s.huge_cavities},
          {"inconsistent_cavities", s.inconsistent_cavities},
          {"refused", s.refused},
          {"deferred", s.deferred},
          {"steiner_points", s.steiner_points},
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

/// The options part of the stats JSON (everything that decides the result).
nlohmann::json options_json(const DelaunayArgs& a, const DelaunayOptions& options) {
  const StrategyOptions& so = options.strategy_options;
  return {{"predicates", options.predicates},
          {"strategy", options.strategy},
          {"hull", options.hull == HullMode::box ? "box" : "infinite"},
          {"locate", options.locate == LocateMode::scan ? "scan" : "walk"},
          {"order", options.order == InsertionOrder::brio      ? "brio"
                    : options.order == InsertionOrder::hilbert ? "hilbert"
                                                               : "input"},
          {"seed", a.seed},
          {"box_scale", options.box_scale},
          {"retries", so.retries},
          {"perturbation", so.perturbation},
          {"strategy_seed", so.seed},
          {"steiner_offset", so.steiner_offset},
          {"isolate", a.isolate || a.timeout > 0 || a.memory_limit_mb > 0},
          {"timeout", a.timeout},
          {"memory_limit_mb", a.memory_limit_mb}};
}

/// Triangulate, check and write: everything that may crash or hang with a weak combination, so
/// that --isolate can run it in a child. Returns the stats JSON (without the stats file written).
/// Throws InputError for an input with no 3D triangulation.
nlohmann::json compute(PointSet points, const std::string& source, const DelaunayArgs& a,
                       const DelaunayOptions& options, double t_read) {
  DelaunayResult r;
  try {
    r = degeneracy::triangulate(points, options);
  } catch (const degeneracy::DegenerateInput& e) {
    throw InputError(source, 0, e.what());
  }

  nlohmann::json j;
  j["input"] = source;
  j["options"] = options_json(a, options);
  j.update(stats_json(r.stats));
  j["predicates"] = r.predicate_stats;
  j["strategy"] = r.strategy_stats;

  // Steiner points follow the input points (DESIGN.md): the checker and the writers see both, and
  // the checker requires only the input points to be vertices.
  const std::size_t n = points.size();
  const std::size_t steiner = r.steiner_points.size() / 3;
  if (steiner) points.xyz.insert(points.xyz.end(), r.steiner_points.begin(), r.steiner_points.end());

  Outcome outcome = r.outcome;
  double t_check = 0;
  if (r.outcome == Outcome::failed) {
    j["failure"] = r.failure;
  } else if (!a.no_check) {
    auto tc = clock_type::now();
    CheckOptions co;
    co.require_convex_hull = options.hull == HullMode::infinite;
    co.input_points = n;
    const CheckReport report = check_mesh(points, r.tets, co, r.neighbours);
    t_check = since(tc);
    outcome = report.outcome;
    j["check"] = to_json(report.counts);
  } else {
    j["check"] = nullptr;
  }
  if (options.hull == HullMode::box && r.outcome != Outcome::failed) {
    PointSet input;
    input.xyz.assign(points.xyz.begin(), points.xyz.begin() + 3 * std::ptrdiff_t(n));
    j["box"] = compare_box(input, a, r);
  }
  j["outcome"] = a.no_check && outcome != Outcome::failed ? "unchecked" : std::string(to_string(outcome));

  double t_write = 0;
  if (!a.output.empty() && r.outcome != Outcome::failed) {
    auto tw = clock_type::now();
    MeshData mesh;
    mesh.points = std::move(points);
    mesh.tets = std::move(r.tets);
    if (steiner) {
      mesh.points.steiner.assign(n + steiner, 0);
      std::fill(mesh.points.steiner.begin() + std::ptrdiff_t(n), mesh.points.steiner.end(), 1);
    }
    // Input point labels (an .xyz 4th column) do not cover the Steiner points: label those 0.
    if (!mesh.points.labels.empty()) mesh.points.labels.resize(mesh.points.size(), 0);
    write_mesh(a.output, mesh);
    t_write = since(tw);
  }
  j["seconds"] = {{"read", t_read},
                  {"order", r.stats.seconds_order},
                  {"insert", r.stats.seconds_insert},
                  {"build", r.stats.seconds_order + r.stats.seconds_insert},
                  {"build_cpu", r.stats.cpu_seconds_build},
                  {"extract", r.stats.seconds_extract},
                  {"check", t_check},
                  {"write", t_write}};
  j["peak_rss_bytes"] = peak_rss_bytes();
  return j;
}

/// --isolate: compute() in a child process (experiments/isolation.hpp). A crash or a timeout
/// becomes the outcome, and the parent still has a stats JSON to write.
nlohmann::json compute_isolated(const PointSet& points, const std::string& source, const DelaunayArgs& a,
                                const DelaunayOptions& options, double t_read) {
  experiments::IsolationLimits limits;
  limits.timeout_seconds = a.timeout;
  limits.memory_mb = a.memory_limit_mb;
  const experiments::IsolatedRun run = experiments::run_isolated(
      [&](std::string& payload) {
        try {
          payload = compute(points, source, a, options, t_read).dump();
          return 0;
        } catch (const InputError& e) {
          // what() is "FILE[:LINE]: reason"; send the parts so the parent rethrows the same error.
          std::string reason = e.what();
          const std::string prefix = e.file() + (e.line() ? ":" + std::to_string(e.line()) : std::string()) + ": ";
          if (reason.rfind(prefix, 0) == 0) reason = reason.substr(prefix.size());
          payload = nlohmann::json{{"input_error", {{"file", e.file()}, {"line", e.line()}, {"reason", reason}}}}.dump();
          return 2;
        } catch (const std::bad_alloc&) {
          payload = nlohmann::json{{"failure", "out of memory (--memory-limit)"}}.dump();
          return 3;
        }
      },
      limits);
  using End = experiments::IsolatedRun::End;
  nlohmann::json j;
  if (run.end == End::returned && (run.exit_code == 0 || run.exit_code == 2 || run.exit_code == 3)) {
    const nlohmann::json child = nlohmann::json::parse(run.payload, nullptr, false);
    if (!child.is_discarded()) {
      if (run.exit_code == 2 && child.contains("input_error")) {
        const auto& e = child["input_error"];
        throw InputError(e.value("file", source), e.value("line", std::size_t{0}), e.value("reason", std::string()));
      }
      if (run.exit_code == 0) return child;
      j = child;
    }
  }
  if (j.is_null()) j = nlohmann::json::object();
  j["input"] = source;
  j["options"] = options_json(a, options);
  switch (run.end) {
    case End::crashed:
      j["outcome"] = to_string(Outcome::crashed);
      j["signal"] = run.signal_name;
      break;
    case End::timeout:
      j["outcome"] = to_string(Outcome::timeout);
      break;
    case End::fork_failed:
      j["outcome"] = to_string(Outcome::failed);
      j["failure"] = "could not start the isolated child process";
      break;
    case End::returned:
      j["outcome"] = to_string(Outcome::failed);
      if (!j.contains("failure"))
        j["failure"] = "child exited with code " + std::to_string(run.exit_code) +
                       (run.payload.empty() ? std::string() : ": " + run.payload.substr(0, 500));
      break;
  }
  j["seconds"] = {{"read", t_read}, {"child", run.seconds}};
  return j;
}

int run_delaunay(const DelaunayArgs& a) {
  const auto t_start = clock_type::now();
  if (a.input.empty() == (a.random_points == 0))
    throw UsageError("give exactly one of INPUT or --random-points N");
  if (!a.output.empty() && !is_mesh_extension(a.output))
    throw UsageError("-o " + a.output + ": unknown output extension (expected .tets, .vtu, .node, .msh, .mesh)");
  try {
    degeneracy::validate(a.options.strategy_options);
  } catch (const std::invalid_argument& e) {
    throw UsageError(e.what());
  }
  if (a.timeout < 0 || !std::isfinite(a.timeout)) throw UsageError("--timeout: expected seconds >= 0");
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

  DelaunayOptions options = a.options;
  options.seed = a.seed;
  const bool isolate = a.isolate || a.timeout > 0 || a.memory_limit_mb > 0;
  options.progress = progress_bar(a.quiet);
  nlohmann::json j;
  if (isolate) {
    j = compute_isolated(points, source, a, options, t_read);
  } else {
    j = compute(std::move(points), source, a, options, t_read);
  }
  j["seconds"]["total"] = since(t_start);
  if (!isolate) j["peak_rss_bytes"] = peak_rss_bytes();
  if (!a.stats_file.empty())
    write_atomically(a.stats_file, [&](std::ostream& os) { os << j.dump(2) << '\n'; });

  const std::string outcome = j.value("outcome", std::string("failed"));
  if (!a.quiet) {
    const auto num = [&](const char* k) { return j.value(k, std::size_t{0}); };
    std::cout << "molar delaunay " << source << ": " << options.predicates << "/" << options.strategy
              << (isolate ? " (isolated)" : "") << "\n";
    if (j.contains("tetrahedra")) {
      const double build = j["seconds"].value("build", 0.0);
      std::cout << "  points " << num("points") << ", vertices " << num("vertices") << ", duplicates "
                << num("duplicates") << ", unresolved " << num("unresolved") << ", steiner "
                << num("steiner_points") << "\n"
                << "  tetrahedra " << num("tetrahedra") << ", build " << build << " s, peak "
                << double(num("peak_rss_bytes")) / double(std::max<std::size_t>(num("points"), 1))
                << " bytes/point\n";
    }
    if (j.contains("box")) std::cout << "  box: " << j["box"].dump() << "\n";
    if (j.contains("failure")) std::cout << "  failed: " << j["failure"].get<std::string>() << "\n";
    if (j.contains("signal")) std::cout << "  crashed: " << j["signal"].get<std::string>() << "\n";
    if (j.contains("check") && !j["check"].is_null()) {
      std::cout << "  check:";
      for (auto& [k, v] : j["check"].items())
        if (v.is_number() && v.get<double>() != 0 && k != "vertices" && k != "tetrahedra" && k != "boundary_faces")
          std::cout << " " << k << "=" << v;
      std::cout << "\n";
    }
    std::cout << "  outcome " << outcome << "\n";
  }
  if (a.no_check) return outcome == "unchecked" ? 0 : 1;
  return outcome == "valid-delaunay" ? 0 : 1;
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
  StrategyOptions& so = args->options.strategy_options;
  cmd->add_option("--retries", so.retries,
                  "reject, steiner: deferrals (retries after the other points) of a refused point before it is "
                  "perturbed; 0..50")
      ->capture_default_str();
  cmd->add_option("--perturbation", so.perturbation,
                  "perturb, reject, steiner: random move per coordinate, relative to the bounding box's largest "
                  "side; in (0, 1)")
      ->capture_default_str();
  cmd->add_option("--strategy-seed", so.seed, "seed of the strategies' perturbations")->capture_default_str();
  cmd->add_option("--steiner-offset", so.steiner_offset,
                  "steiner: distance of a Steiner point off the offending face, relative to the face's longest edge; "
                  "in (0, 1)")
      ->capture_default_str();
  cmd->add_flag("--isolate", args->isolate,
                "run the triangulation in a child process: a crash becomes the outcome 'crashed' (with the signal), "
                "a hang 'timeout'; the stats JSON is still written");
  cmd->add_option("--timeout", args->timeout, "with --isolate (implied): kill the child after S seconds (0 = none)")
      ->capture_default_str();
  cmd->add_option("--memory-limit", args->memory_limit_mb,
                  "with --isolate (implied): address-space limit of the child in MiB (0 = none)")
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output, "mesh file: .tets, .vtu, .node (+.ele), .msh, .mesh");
  cmd->add_option("--stats", args->stats_file, "write statistics as JSON");
  cmd->add_flag("--no-check", args->no_check, "skip the exact checker");
  cmd->add_flag("--quiet", args->quiet, "print nothing on success");
  cmd->callback([args, &exit_code] { exit_code = run_delaunay(*args); });
  cmd->footer(
      "Exit codes: 0 valid Delaunay, 1 the check failed (invalid, not Delaunay, failed, crashed, timeout), 2 bad "
      "input or usage.");
}

}  // namespace molar::apps
