// `molar experiment`: run a grid config, emit it as cluster jobs, merge record files.
#include <iostream>
#include <memory>

#include "cli_support.hpp"
#include "commands.hpp"
#include "molar/experiments/grid.hpp"
#include "molar/io/io.hpp"

namespace molar::apps {

namespace {

std::filesystem::path self_executable() {
  std::error_code ec;
  auto p = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) throw UsageError("cannot find the molar executable (/proc/self/exe)");
  return p;
}

}  // namespace

void add_experiment_command(CLI::App& app, int& exit_code) {
  CLI::App* ex = app.add_subcommand(
      "experiment",
      "Experiment grids: backends × strategies × input families × sizes × seeds and the peers (CGAL, TetGen, "
      "Qhull), each cell isolated, one JSON line per cell (experiments/records.md)");
  ex->require_subcommand(1);

  struct RunArgs {
    std::string config, out = "experiment-records", records_file = "records.jsonl";
    int jobs = 1;
    long chunk = -1;
    std::size_t chunk_size = 1;
    bool list = false, quiet = false;
  };
  auto r = std::make_shared<RunArgs>();
  CLI::App* run = ex->add_subcommand(
      "run",
      "Runs every cell of CONFIG not yet recorded in DIR/records.jsonl for this build's commit: each cell in "
      "its own process under the config's time and memory limits; one whole, fsync'd line per cell");
  run->add_option("CONFIG", r->config, "the TOML grid config (experiments/configs/README.md)")
      ->required()
      ->check(CLI::ExistingFile);
  run->add_option("-j,--jobs", r->jobs, "cells at once (worker processes)")
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  run->add_option("--out", r->out, "directory of the records (created)")->capture_default_str();
  run->add_option("--records-file", r->records_file, "the record file's name inside --out")
      ->capture_default_str();
  run->add_option("--chunk", r->chunk, "run only cells [I*K, I*K+K) of the config (a Slurm array task)")
      ->check(CLI::NonNegativeNumber);
  run->add_option("--chunk-size", r->chunk_size, "K, the cells per chunk")
      ->check(CLI::Range(std::size_t{1}, std::size_t{1} << 30))
      ->capture_default_str();
  run->add_flag("--list", r->list, "print the cells (index, id, tool, parameters) and run nothing");
  run->add_flag("-q,--quiet", r->quiet, "no progress bar and no summary");
  run->callback([r, &exit_code] {
    const experiments::GridConfig config = experiments::load_config(r->config);
    if (r->list) {
      for (std::size_t i = 0; i < config.cells.size(); ++i) {
        const auto& c = config.cells[i];
        std::cout << i << ' ' << c.id << ' ' << c.tool << ' ' << c.record_json(config.name).dump() << '\n';
      }
      exit_code = 0;
      return;
    }
    experiments::GridRunOptions o;
    o.jobs = r->jobs;
    o.out_dir = r->out;
    o.records_file = r->records_file;
    if (o.records_file.empty() || o.records_file.find('/') != std::string::npos)
      throw UsageError("--records-file: a file name, without a directory");
    o.progress = !r->quiet && stderr_is_terminal();
    if (r->chunk >= 0) {
      const std::size_t from = static_cast<std::size_t>(r->chunk) * r->chunk_size;
      if (from >= config.cells.size())
        throw UsageError("--chunk " + std::to_string(r->chunk) + ": the config has only " +
                         std::to_string(config.cells.size()) + " cells");
      for (std::size_t i = from; i < std::min(config.cells.size(), from + r->chunk_size); ++i)
        o.only.push_back(i);
    } else {
      experiments::write_manifest(config, o.out_dir);
    }
    const auto s = experiments::run_grid(config, o);
    if (!r->quiet) {
      std::cerr << "molar experiment " << config.name << ": " << s.cells << " cells, " << s.skipped
                << " already recorded, " << s.ran << " run in " << s.seconds << " s";
      for (const auto& [k, v] : s.outcomes) std::cerr << ", " << k << " " << v;
      std::cerr << " → " << (o.out_dir / o.records_file).string() << "\n";
    }
    exit_code = 0;
  });

  struct EmitArgs {
    std::string config, slurm, parallel, records;
  };
  auto e = std::make_shared<EmitArgs>();
  CLI::App* emit =
      ex->add_subcommand("emit-jobs",
                         "Writes CONFIG as cluster jobs: a Slurm job array (--slurm DIR: DIR/NAME.sbatch, "
                         "records in DIR/records/) "
                         "and/or one self-contained command per cell for GNU parallel (--parallel FILE)");
  emit->add_option("CONFIG", e->config, "the TOML grid config")->required()->check(CLI::ExistingFile);
  emit->add_option("--slurm", e->slurm, "directory of the job-array script, its logs and records");
  emit->add_option("--parallel", e->parallel, "file of commands, one per cell");
  emit->add_option(
      "--records", e->records,
      "where the --parallel commands write their record files (default: FILE's directory/records)");
  emit->callback([e, &exit_code] {
    if (e->slurm.empty() && e->parallel.empty()) throw UsageError("give --slurm DIR and/or --parallel FILE");
    const experiments::GridConfig config = experiments::load_config(e->config);
    const auto molar = self_executable();
    if (!e->slurm.empty()) {
      const auto script = experiments::emit_slurm(config, e->slurm, molar);
      std::cout << "wrote " << script.string() << " (" << config.cells.size() << " cells; sbatch it)\n";
    }
    if (!e->parallel.empty()) {
      const std::filesystem::path file = std::filesystem::absolute(e->parallel);
      const std::filesystem::path records =
          e->records.empty() ? file.parent_path() / "records" : std::filesystem::path(e->records);
      experiments::emit_parallel(config, file, records, molar);
      std::cout << "wrote " << file.string() << " (" << config.cells.size() << " commands; parallel -j N < "
                << file.filename().string() << ")\n";
    }
    exit_code = 0;
  });

  struct MergeArgs {
    std::vector<std::string> inputs;
    std::string output, config;
  };
  auto m = std::make_shared<MergeArgs>();
  CLI::App* merge = ex->add_subcommand(
      "merge",
      "Joins record files (directories are searched for *.jsonl), drops duplicate cells (same id, commit and "
      "dirty flag; the first is kept) and lists the cells with no record (those of --config and of every "
      "cells.json manifest found). Exit code 1 when a cell is missing (the output is written anyway)");
  merge->add_option("INPUTS", m->inputs, "record files or directories")->required();
  merge->add_option("-o,--output", m->output, "the merged JSON Lines file")->required();
  merge->add_option("--config", m->config, "the grid config whose cells must all be present")
      ->check(CLI::ExistingFile);
  merge->callback([m, &exit_code] {
    std::vector<std::filesystem::path> in(m->inputs.begin(), m->inputs.end());
    std::optional<experiments::GridConfig> config;
    if (!m->config.empty()) config = experiments::load_config(m->config);
    const auto rep = experiments::merge_records(in, config ? &*config : nullptr);
    io::write_atomically(m->output, [&](std::ostream& os) {
      for (const auto& j : rep.merged) os << j.dump() << '\n';
    });
    std::cout << "merged " << rep.records << " records from " << rep.files << " files: " << rep.merged.size()
              << " kept, " << rep.duplicates << " duplicates dropped, " << rep.bad_lines
              << " unreadable lines";
    if (rep.expected) std::cout << "; " << rep.missing.size() << " of " << rep.expected << " cells missing";
    std::cout << " → " << m->output << "\n";
    for (std::size_t i = 0; i < rep.missing.size() && i < 50; ++i)
      std::cout << "missing " << rep.missing[i].dump() << "\n";
    if (rep.missing.size() > 50) std::cout << "... and " << rep.missing.size() - 50 << " more\n";
    exit_code = rep.missing.empty() ? 0 : 1;
  });
}

}  // namespace molar::apps
