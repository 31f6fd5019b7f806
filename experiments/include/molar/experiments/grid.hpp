#pragma once
/// \file grid.hpp
/// The experiment grid (`molar experiment`): a TOML config crosses predicate backends × degeneracy
/// strategies × input families × sizes × seeds (and the per-axis options: hull, locate, order, the
/// cures' parameters), plus the peers (CGAL's Delaunay_triangulation_3, TetGen, Qhull) on the same
/// points. Every cell runs in its own process under the config's time and memory limits
/// (isolation.hpp), so a crash, a hang or an exhausted memory limit is a recorded outcome, never a
/// stopped grid. Each cell gives one JSON line (schema 2, experiments/records.md): the run record
/// plus `tool` and `cell`. Lines are appended whole with one write(2) and fsync'd, so an interrupted
/// run loses at most the cells in flight; a rerun skips cells already recorded for the same commit.
///
/// The config format is documented in experiments/configs/README.md; the shipped configs are
/// experiments/configs/quick.toml and paper.toml.
#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <string>
#include <vector>

#include "molar/experiments/run.hpp"
#include "molar/triangulation/mesh_data.hpp"

namespace molar::experiments {

/// The peers a grid can run beside molar (the record's `tool`).
inline constexpr const char* peer_tools[] = {"cgal", "tetgen", "qdelaunay"};

/// The kinds of the fuzzing generators (generators.hpp) a config names as `gen:KIND`.
std::vector<std::string> generator_kind_names();

/// One cell of the grid: everything that decides its run.
struct Cell {
  std::string id;      ///< 16 hex digits: FNV-1a of the canonical JSON of `key()`
  std::string tool;    ///< "molar" or a peer
  std::string family;  ///< families.hpp name, `gen:KIND`, `tooth-phantom`, or `file:PATH`
  std::size_t size = 0;
  std::uint64_t seed = 0;
  RunOptions options;  ///< molar's options (predicates, strategy, modes, cures' parameters, limits)
  /// The per-axis options that the config varies (the record's cell keys beyond the fixed ones).
  nlohmann::json varied = nlohmann::json::object();
  /// The parameters that define the cell (the id hashes them): tool, family, size, seed, and for
  /// molar every option of RunOptions that decides the run.
  nlohmann::json key() const;
  /// The record's `cell` object: id, config, family, size, seed, predicates, strategy, `varied`.
  nlohmann::json record_json(const std::string& config_name) const;
};

/// Where Slurm's `#SBATCH` lines come from (the `[slurm]` table).
struct SlurmOptions {
  std::string time;           ///< "HH:MM:SS" per array task; default from the limits × cells per task
  std::size_t memory_mb = 0;  ///< default: the cell memory limit + 512 MiB
  std::string partition;      ///< empty: the cluster's default
  std::size_t cells_per_task = 1;
  std::vector<std::string> extra;  ///< further `#SBATCH` lines, verbatim (e.g. "--account=geo")
};

struct GridConfig {
  std::filesystem::path file;  ///< absolute path of the TOML file
  std::string name;            ///< the record's cell.config
  double timeout_seconds = 60;
  std::size_t memory_mb = 4096;
  SlurmOptions slurm;
  std::vector<Cell> cells;  ///< in config order, no two with the same id
};

/// Parses and expands a config. Every error — TOML syntax, an unknown key, an unknown value, a
/// wrong type, an empty axis — is an io::InputError naming the file and the line.
GridConfig load_config(const std::filesystem::path& file);
GridConfig parse_config(const std::string& text, const std::filesystem::path& file);

/// The points of a cell's input (the same for molar and every peer of that family, size and seed),
/// and the input's recipe for the record's `input`.
triangulation::PointSet cell_points(const Cell& cell, std::string* recipe = nullptr);

/// Runs one cell in its own process under the config's limits and returns its record line (a JSON
/// object of schema 2). Never throws for a failing run: crashes, timeouts, exhausted memory and a
/// missing peer program are outcomes.
nlohmann::json run_cell(const Cell& cell, const GridConfig& config);

/// The record line's key for resumption and de-duplication: cell id, commit and dirty flag.
std::string record_key(const nlohmann::json& record);

struct GridRunOptions {
  int jobs = 1;                   ///< cells at once (each its own worker process)
  std::filesystem::path out_dir;  ///< records go to out_dir/records_file
  std::string records_file = "records.jsonl";
  std::vector<std::size_t> only;  ///< cell indices to run (empty: every cell)
  bool progress = false;          ///< draw a progress bar on stderr
};

struct GridRunSummary {
  std::size_t cells = 0;    ///< cells asked for
  std::size_t skipped = 0;  ///< already recorded for this commit
  std::size_t ran = 0;
  std::map<std::string, std::size_t> outcomes;  ///< of the cells run now
  double seconds = 0;
};

/// Runs the grid: skips cells recorded in out_dir/records_file for this build's commit and dirty
/// flag, runs the rest with `jobs` worker processes (forked before any thread is started; each cell
/// in its own isolated child), appending each line whole and fsync'd.
GridRunSummary run_grid(const GridConfig& config, const GridRunOptions& options);

/// Reads a JSON Lines record file; `bad_lines` counts lines that are not a JSON object (a line cut
/// short by a killed writer), which are skipped.
std::vector<nlohmann::json> read_records(const std::filesystem::path& file, std::size_t* bad_lines = nullptr);

struct MergeReport {
  std::size_t files = 0;
  std::size_t records = 0;     ///< lines read
  std::size_t duplicates = 0;  ///< same cell id, commit and dirty flag seen again (first kept)
  std::size_t bad_lines = 0;
  std::vector<nlohmann::json> merged;
  std::size_t expected = 0;             ///< cells named by the config and the manifests found
  std::vector<nlohmann::json> missing;  ///< their `cell` objects (with `tool`) that have no record
};

/// Writes `dir/cells.json`, the manifest of a config's cells (name, file, and every cell's record
/// `cell` object with its tool), so that `merge` finds missing cells without the config.
void write_manifest(const GridConfig& config, const std::filesystem::path& dir);

/// Joins the `*.jsonl` files of the given files or directories (recursively), drops duplicates and
/// lists the cells with no record: those of `config` (when given) and of every `cells.json`
/// manifest found in the directories.
MergeReport merge_records(const std::vector<std::filesystem::path>& inputs, const GridConfig* config);

/// Writes a Slurm job-array script `dir/<name>.sbatch` (one array task per
/// `slurm.cells_per_task` cells, each writing `dir/records/task-<i>.jsonl`) and returns its path.
/// `molar` is the executable the tasks run (absolute).
std::filesystem::path emit_slurm(const GridConfig& config, const std::filesystem::path& dir,
                                 const std::filesystem::path& molar);
/// Writes one self-contained shell command per cell (for GNU parallel), each writing
/// `records_dir/cell-<index>.jsonl`.
void emit_parallel(const GridConfig& config, const std::filesystem::path& file,
                   const std::filesystem::path& records_dir, const std::filesystem::path& molar);

}  // namespace molar::experiments
