#pragma once
/// \file run.hpp
/// One Delaunay run and its typed record: points → order → Watson → strategy → exact checker →
/// record → writers. The command line, the benchmark, process isolation and the tests all call
/// `run_delaunay`; apps/ only parses options and prints the record. The record's JSON form
/// (`to_json`/`from_json`, schema in experiments/records.md) is the `--stats` file, the payload an
/// isolated child sends back, and the line an experiment grid appends.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "molar/experiments/isolation.hpp"
#include "molar/triangulation/checker.hpp"
#include "molar/triangulation/delaunay_types.hpp"
#include "molar/triangulation/mesh_data.hpp"
#include "molar/triangulation/outcome.hpp"

namespace molar::experiments {

/// Everything that decides a run, and what to do with its mesh.
struct RunOptions {
  triangulation::DelaunayOptions delaunay;
  bool check = true;             ///< run the exact checker (the outcome is `unchecked` otherwise)
  unsigned check_threads = 0;    ///< the checker's threads (CheckOptions::threads); 0 = all cores
  std::filesystem::path output;  ///< mesh file to write (format by extension); empty = none
  /// Process isolation (isolation.hpp): on when `isolate` or a limit is set.
  bool isolate = false;
  double timeout_seconds = 0;       ///< 0 = none
  std::size_t memory_limit_mb = 0;  ///< 0 = none
  bool isolated() const noexcept { return isolate || timeout_seconds > 0 || memory_limit_mb > 0; }
};

/// An input the run could not use (exit code 2 at the command line): the file, the line (0 when
/// none) and the reason, as separate fields so a parent process rebuilds the same error.
struct InputErrorInfo {
  std::string file;
  std::size_t line = 0;
  std::string reason;
};

/// Box mode: the paper's bounding box against the true (ghost-vertex) triangulation of the same
/// points, backend and strategy.
struct BoxComparison {
  std::size_t true_tetrahedra = 0;
  std::size_t lost_tetrahedra = 0;   ///< in the true triangulation, not in the box one
  std::size_t extra_tetrahedra = 0;  ///< in the box one, not in the true triangulation
  std::size_t lost_points = 0;       ///< input vertices left in no tetrahedron
  double box_scale = 0;
};

/// Seconds per phase; `build` = order + insert, `build_cpu` its CPU time; `check_cpu` the checker's
/// CPU time (all its threads); `child` the isolated child's wall time.
struct PhaseSeconds {
  double read = 0, order = 0, insert = 0, build = 0, build_cpu = 0, extract = 0, check = 0, check_cpu = 0,
         write = 0, total = 0, child = 0;
};

/// Where and with what a record was made.
struct Provenance {
  std::string commit;      ///< git commit of the source tree at build time ("unknown" outside git)
  bool dirty = false;      ///< the tree had uncommitted changes
  std::string compiler;    ///< e.g. "GCC 12.2.0"
  std::string flags;       ///< build type and compile flags
  bool statistics = true;  ///< MOLAR_STATS
  std::string cpu;         ///< /proc/cpuinfo model name
  std::string host;
  std::string date;  ///< UTC, ISO 8601
};
Provenance current_provenance();
/// current_provenance() in a run record's JSON form, for the other records papers/ reads (failure
/// maps, bench rows, molar mesh --stats).
nlohmann::json current_provenance_json();

struct RunRecord {
  static constexpr int schema_version = 2;
  std::string input;  ///< file name or generator recipe
  RunOptions options;
  triangulation::Outcome outcome = triangulation::Outcome::failed;
  std::optional<InputErrorInfo> input_error;  ///< set: bad input, no mesh
  std::string failure;                        ///< outcome failed: why
  std::string signal;                         ///< outcome crashed: the signal's name
  triangulation::DelaunayStats counts;        ///< the core's counts (times are in `seconds`)
  std::optional<triangulation::CheckCounts> check;
  std::optional<BoxComparison> box;
  PhaseSeconds seconds;
  std::size_t peak_rss_bytes = 0;
  nlohmann::json predicates;  ///< stage statistics of the backend (predicates::to_json)
  nlohmann::json strategy;    ///< the strategy's own counters
  Provenance provenance;
};

void to_json(nlohmann::json& j, const RunRecord& r);
void from_json(const nlohmann::json& j, RunRecord& r);

/// Triangulates `points` (called `source` in the record), checks, compares box mode with the true
/// triangulation, writes options.output, and returns the record. Never throws for a weak
/// combination (its failure is the outcome); an input with no 3D triangulation is returned as
/// `input_error`. Runs in an isolated child when options.isolated(): a crash or a timeout is then
/// the outcome. `mesh`, when given (in-process runs only: std::invalid_argument otherwise),
/// receives the mesh itself, for callers that judge it further (the property tests' brute-force
/// verdicts).
RunRecord run_delaunay(triangulation::PointSet points, const std::string& source, const RunOptions& options,
                       triangulation::DelaunayResult* mesh = nullptr);

/// The record for a person: counts, build time, memory per point, box comparison, failure or
/// signal, the checker's violations (never its sizes) and the outcome, a few lines.
std::string summary_text(const RunRecord& r);

/// Peak resident memory of this process so far.
std::size_t peak_rss_bytes();

/// The outcome of an isolated run that ended without a record: `crashed` with its signal,
/// `timeout`, `out-of-memory` (exit code 3; `failure` is the child's message) or `failed` naming
/// `who` and its exit code (127: command not found). The one rule for molar's own children and the
/// peers' commands alike.
void record_abnormal_end(RunRecord& rec, const IsolatedRun& run, const std::string& who);

}  // namespace molar::experiments
