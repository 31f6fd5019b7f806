#include "molar/experiments/run.hpp"

#include <sys/resource.h>
#include <unistd.h>

#include <algorithm>
#include <ctime>
#include <fstream>
#include <iterator>
#include <new>
#include <sstream>

#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/isolation.hpp"
#include "molar/experiments/provenance_info.hpp"
#include "molar/io/io.hpp"
#include "molar/triangulation/clock.hpp"

namespace molar::experiments {

NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(InputErrorInfo, file, line, reason)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(BoxComparison, true_tetrahedra, lost_tetrahedra,
                                                extra_tetrahedra, lost_points, box_scale)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(PhaseSeconds, read, order, insert, build, build_cpu, extract,
                                                check, check_cpu, write, total, child)
NLOHMANN_DEFINE_TYPE_NON_INTRUSIVE_WITH_DEFAULT(Provenance, commit, dirty, compiler, flags, statistics, cpu,
                                                host, date)

namespace {

using namespace molar::triangulation;
using io::canonical_tets;
using io::write_mesh;

nlohmann::json options_json(const RunOptions& o) {
  const DelaunayOptions& d = o.delaunay;
  const StrategyOptions& so = d.strategy_options;
  return {{"predicates", d.predicates},
          {"strategy", d.strategy},
          {"hull", d.hull},
          {"locate", d.locate},
          {"order", d.order},
          {"seed", d.seed},
          {"box_scale", d.box_scale},
          {"walk_step_factor", d.walk_step_factor},
          {"threads", d.threads},
          {"retries", so.retries},
          {"perturbation", so.perturbation},
          {"strategy_seed", so.seed},
          {"steiner_offset", so.steiner_offset},
          {"check", o.check},
          {"check_threads", o.check_threads},
          {"output", o.output.string()},
          {"isolate", o.isolated()},
          {"timeout", o.timeout_seconds},
          {"memory_limit_mb", o.memory_limit_mb}};
}

RunOptions options_from_json(const nlohmann::json& j) {
  RunOptions o;
  DelaunayOptions& d = o.delaunay;
  StrategyOptions& so = d.strategy_options;
  d.predicates = j.value("predicates", d.predicates);
  d.strategy = j.value("strategy", d.strategy);
  d.hull = j.value("hull", d.hull);
  d.locate = j.value("locate", d.locate);
  d.order = j.value("order", d.order);
  d.seed = j.value("seed", d.seed);
  d.box_scale = j.value("box_scale", d.box_scale);
  d.walk_step_factor = j.value("walk_step_factor", d.walk_step_factor);
  d.threads = j.value("threads", d.threads);
  so.retries = j.value("retries", so.retries);
  so.perturbation = j.value("perturbation", so.perturbation);
  so.seed = j.value("strategy_seed", so.seed);
  so.steiner_offset = j.value("steiner_offset", so.steiner_offset);
  o.check = j.value("check", o.check);
  o.check_threads = j.value("check_threads", o.check_threads);
  o.output = j.value("output", std::string());
  o.isolate = j.value("isolate", false);
  o.timeout_seconds = j.value("timeout", 0.0);
  o.memory_limit_mb = j.value("memory_limit_mb", std::size_t{0});
  return o;
}

/// Box mode against the true triangulation of the same points, backend and strategy.
BoxComparison compare_box(const PointSet& points, const RunOptions& o, const DelaunayResult& boxed) {
  DelaunayOptions d = o.delaunay;
  d.hull = HullMode::infinite;
  d.progress = {};
  const DelaunayResult truth = degeneracy::triangulate(points, d);
  const auto t = canonical_tets(truth.tets), b = canonical_tets(boxed.tets);
  std::vector<Tet> lost, extra;
  std::set_difference(t.begin(), t.end(), b.begin(), b.end(), std::back_inserter(lost));
  std::set_difference(b.begin(), b.end(), t.begin(), t.end(), std::back_inserter(extra));
  return {t.size(), lost.size(), extra.size(), boxed.stats.box_lost_points, o.delaunay.box_scale};
}

/// The run itself, in this process.
RunRecord run_here(PointSet points, const std::string& source, const RunOptions& o,
                   DelaunayResult* mesh_out) {
  const Stopwatch total;
  RunRecord rec;
  rec.input = source;
  rec.options = o;
  rec.provenance = current_provenance();
  DelaunayResult r;
  try {
    // The core takes the coordinates over for the build (one copy fewer at the peak) and hands
    // them back with the mesh; the labels stay here.
    PointSet lent;
    lent.xyz = std::move(points.xyz);
    // The adjacency is handed out only for a reader: the checker (which then matches no faces) or
    // the caller. Without it the hand-out allocates nothing beside the mesh (tet_mesh.hpp).
    DelaunayOptions d = o.delaunay;
    d.neighbours = d.neighbours && (o.check || mesh_out != nullptr);
    r = degeneracy::triangulate(std::move(lent), d);
    points.xyz = std::move(r.input_xyz);
  } catch (const DegenerateInput& e) {
    rec.input_error = InputErrorInfo{source, 0, e.what()};
    rec.outcome = Outcome::failed;
    rec.failure = e.what();
    return rec;
  }
  rec.counts = r.stats;
  rec.predicates = std::move(r.predicate_stats);
  rec.strategy = std::move(r.strategy_stats);
  rec.seconds.order = r.stats.seconds_order;
  rec.seconds.insert = r.stats.seconds_insert;
  rec.seconds.build = r.stats.seconds_order + r.stats.seconds_insert;
  rec.seconds.build_cpu = r.stats.cpu_seconds_build;
  rec.seconds.extract = r.stats.seconds_extract;
  rec.outcome = r.outcome;
  rec.failure = r.failure;
  if (r.outcome == Outcome::failed) {
    rec.seconds.total = total.seconds();
    rec.peak_rss_bytes = peak_rss_bytes();
    if (mesh_out) *mesh_out = std::move(r);
    return rec;
  }

  // Steiner points follow the input points (DESIGN.md): the checker and the writers see both, and
  // the checker requires only the input points to be vertices.
  const std::size_t n = points.size();
  const std::size_t steiner = r.steiner_points.size() / 3;
  if (o.delaunay.hull == HullMode::box) rec.box = compare_box(points, o, r);
  if (steiner) points.xyz.insert(points.xyz.end(), r.steiner_points.begin(), r.steiner_points.end());
  if (o.check) {
    const Stopwatch clock;
    CheckOptions co;
    co.require_convex_hull = o.delaunay.hull == HullMode::infinite;
    co.input_points = n;
    co.threads = o.check_threads;
    const CheckReport report = check_mesh(points, r.tets, co, r.neighbours);
    rec.seconds.check = clock.seconds();
    rec.seconds.check_cpu = clock.cpu_seconds();
    rec.outcome = report.outcome;
    rec.check = report.counts;
  } else {
    rec.outcome = Outcome::unchecked;
  }
  if (!o.output.empty()) {
    const Stopwatch clock;
    MeshData mesh;
    mesh.points = std::move(points);
    mesh.tets = mesh_out ? r.tets : std::move(r.tets);
    if (steiner) {
      mesh.points.steiner.assign(n + steiner, 0);
      std::fill(mesh.points.steiner.begin() + std::ptrdiff_t(n), mesh.points.steiner.end(), 1);
    }
    // Input point labels (an .xyz 4th column) do not cover the Steiner points: label those 0.
    if (!mesh.points.labels.empty()) mesh.points.labels.resize(mesh.points.size(), 0);
    write_mesh(o.output, mesh);
    rec.seconds.write = clock.seconds();
  }
  rec.seconds.total = total.seconds();
  rec.peak_rss_bytes = peak_rss_bytes();
  if (mesh_out) *mesh_out = std::move(r);
  return rec;
}

/// The run in a child process (isolation.hpp): the child sends its record as JSON; a crash, a
/// timeout or an exhausted memory limit becomes the outcome of a record made by the parent.
RunRecord run_isolated_record(const PointSet& points, const std::string& source, const RunOptions& o) {
  RunOptions inner = o;
  inner.isolate = false;
  inner.timeout_seconds = 0;
  inner.memory_limit_mb = 0;
  const IsolatedRun run = run_isolated(
      [&](std::string& payload) {
        try {
          RunRecord rec = run_here(points, source, inner, nullptr);
          rec.options = o;
          payload = nlohmann::json(rec).dump();
          return 0;
        } catch (const std::bad_alloc&) {
          payload = "out of memory (--memory-limit)";
          return 3;
        }
      },
      {o.timeout_seconds, o.memory_limit_mb});
  RunRecord rec;
  if (run.end == IsolatedRun::End::returned && run.exit_code == 0) {
    const nlohmann::json j = nlohmann::json::parse(run.payload, nullptr, false);
    if (!j.is_discarded()) {
      rec = j.get<RunRecord>();
      rec.seconds.child = run.seconds;
      return rec;
    }
  }
  rec.input = source;
  rec.options = o;
  rec.provenance = current_provenance();
  rec.seconds.child = run.seconds;
  rec.peak_rss_bytes = run.peak_rss_bytes;
  record_abnormal_end(rec, run, "child");
  return rec;
}

std::string read_cpu_model() {
  std::ifstream f("/proc/cpuinfo");
  std::string line;
  while (std::getline(f, line))
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) return line.substr(line.find_first_not_of(' ', colon + 1));
    }
  return "unknown";
}

}  // namespace

void record_abnormal_end(RunRecord& rec, const IsolatedRun& run, const std::string& who) {
  switch (run.end) {
    case IsolatedRun::End::crashed:
      rec.outcome = Outcome::crashed;
      rec.signal = run.signal_name;
      break;
    case IsolatedRun::End::timeout:
      rec.outcome = Outcome::timeout;
      break;
    case IsolatedRun::End::fork_failed:
      rec.outcome = Outcome::failed;
      rec.failure = "could not start the isolated child process";
      break;
    case IsolatedRun::End::returned:
      rec.outcome = run.exit_code == 3 ? Outcome::out_of_memory : Outcome::failed;
      if (run.exit_code == 3)
        rec.failure = run.payload.empty() ? who + ": out of memory" : run.payload;
      else if (run.exit_code == 127)
        rec.failure = who + ": command not found";
      else
        rec.failure = who + " exited with code " + std::to_string(run.exit_code) +
                      (run.payload.empty() ? std::string() : ": " + run.payload.substr(0, 500));
      break;
  }
}

std::size_t peak_rss_bytes() {
  rusage u{};
  getrusage(RUSAGE_SELF, &u);
  return static_cast<std::size_t>(u.ru_maxrss) * 1024;  // Linux reports kilobytes
}

Provenance current_provenance() {
  Provenance p;
  p.commit = build_info::git_commit;
  p.dirty = build_info::git_dirty;
  p.compiler = build_info::compiler;
  p.flags = build_info::flags;
  p.statistics = MOLAR_STATS;
  static const std::string cpu = read_cpu_model();
  p.cpu = cpu;
  char host[256] = {};
  if (gethostname(host, sizeof host - 1) == 0) p.host = host;
  const std::time_t now = std::time(nullptr);
  char date[32];
  std::strftime(date, sizeof date, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  p.date = date;
  return p;
}

nlohmann::json current_provenance_json() { return nlohmann::json(current_provenance()); }

void to_json(nlohmann::json& j, const RunRecord& r) {
  j = nlohmann::json(r.counts);  // the core's counts at the top level
  j["schema"] = RunRecord::schema_version;
  j["input"] = r.input;
  j["options"] = options_json(r.options);
  j["outcome"] = std::string(to_string(r.outcome));
  if (r.input_error) j["input_error"] = *r.input_error;
  if (!r.failure.empty()) j["failure"] = r.failure;
  if (!r.signal.empty()) j["signal"] = r.signal;
  j["check"] = r.check ? to_json(*r.check) : nlohmann::json(nullptr);
  if (r.box) j["box"] = *r.box;
  j["seconds"] = r.seconds;
  j["peak_rss_bytes"] = r.peak_rss_bytes;
  // A run that never reached the core (crashed, timeout) has no statistics: empty objects, not null.
  j["predicates"] = r.predicates.is_null() ? nlohmann::json::object() : r.predicates;
  j["strategy"] = r.strategy.is_null() ? nlohmann::json::object() : r.strategy;
  j["provenance"] = r.provenance;
}

void from_json(const nlohmann::json& j, RunRecord& r) {
  r = RunRecord{};
  r.counts = j.get<DelaunayStats>();
  r.input = j.value("input", std::string());
  if (j.contains("options")) r.options = options_from_json(j["options"]);
  const auto outcome = outcome_from_string(j.value("outcome", std::string()));
  if (!outcome)
    throw std::invalid_argument("run record: unknown outcome '" + j.value("outcome", std::string()) + "'");
  r.outcome = *outcome;
  if (j.contains("input_error")) r.input_error = j["input_error"].get<InputErrorInfo>();
  r.failure = j.value("failure", std::string());
  r.signal = j.value("signal", std::string());
  if (j.contains("check") && !j["check"].is_null()) r.check = j["check"].get<CheckCounts>();
  if (j.contains("box")) r.box = j["box"].get<BoxComparison>();
  r.seconds = j.value("seconds", PhaseSeconds{});
  r.peak_rss_bytes = j.value("peak_rss_bytes", std::size_t{0});
  r.predicates = j.value("predicates", nlohmann::json::object());
  r.strategy = j.value("strategy", nlohmann::json::object());
  r.provenance = j.value("provenance", Provenance{});
}

/// The checker's counts that are violations (never the sizes: vertices, tetrahedra, faces).
std::string violations(const CheckCounts& c) {
  std::string s;
  const nlohmann::json counts = c;
  for (const auto& [k, v] : counts.items())
    if (v.get<std::size_t>() != 0 && k != "vertices" && k != "tetrahedra" && k != "boundary_faces" &&
        k != "interior_faces")
      s += " " + k + "=" + v.dump();
  return s;
}

std::string summary_text(const RunRecord& r) {
  std::ostringstream out;
  const bool isolated = r.options.isolated();
  const DelaunayStats& c = r.counts;
  const DelaunayOptions& o = r.options.delaunay;
  out << "molar delaunay " << r.input << ": " << o.predicates << "/" << o.strategy
      << (isolated ? " (isolated)" : "") << "\n";
  if (c.tetrahedra || r.outcome != Outcome::crashed) {
    out << "  points " << c.points << ", vertices " << c.vertices << ", duplicates " << c.duplicates
        << ", unresolved " << c.unresolved << ", steiner " << c.steiner_points << "\n"
        << "  tetrahedra " << c.tetrahedra << ", build " << r.seconds.build << " s, peak "
        << double(r.peak_rss_bytes) / double(std::max<std::size_t>(c.points, 1)) << " bytes/point\n";
  }
  if (r.box)
    out << "  box: true tetrahedra " << r.box->true_tetrahedra << ", lost " << r.box->lost_tetrahedra
        << ", extra " << r.box->extra_tetrahedra << ", lost points " << r.box->lost_points << "\n";
  if (!r.failure.empty()) out << "  failed: " << r.failure << "\n";
  if (!r.signal.empty()) out << "  crashed: " << r.signal << "\n";
  if (r.check) {
    const std::string v = violations(*r.check);
    if (!v.empty()) out << "  check:" << v << "\n";
  }
  out << "  outcome " << to_string(r.outcome) << "\n";
  return out.str();
}

RunRecord run_delaunay(PointSet points, const std::string& source, const RunOptions& options,
                       DelaunayResult* mesh) {
  if (options.isolated()) {
    if (mesh) throw std::invalid_argument("run_delaunay: an isolated run cannot hand back its mesh");
    return run_isolated_record(points, source, options);
  }
  return run_here(std::move(points), source, options, mesh);
}

}  // namespace molar::experiments
