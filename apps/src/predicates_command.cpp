// `molar predicates bench|failure-map`: the predicate backends measured (ns per call on three input
// families) and broken (the classroom failure map of Kettner et al. 2008).
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "commands.hpp"
#include "molar/experiments/failure_map.hpp"
#include "molar/experiments/predicate_bench.hpp"
#include "molar/experiments/predicate_inputs.hpp"
#include "molar/io/io.hpp"
#include "molar/predicates/backends.hpp"

namespace molar::apps {
namespace {

namespace pr = molar::predicates;
namespace xp = molar::experiments;

// ---- bench -----------------------------------------------------------------------------------

int run_bench(const xp::PredicateTableOptions& o, const std::string& json) {
  if (o.calls < 1) throw UsageError("--calls must be at least 1");
  if (!(o.max_seconds > 0)) throw UsageError("--max-seconds must be positive");
  if (!json.empty()) {
    const std::filesystem::path out[] = {json};
    io::require_distinct_files({}, out);
  }
  const bool tty = isatty(STDERR_FILENO);
  std::printf("%-9s %-16s", "predicate", "family");
  for (auto n : pr::backend_names) std::printf(" %20s", std::string(n).c_str());
  std::printf("\n");
  const auto print_cell = [&](const nlohmann::json& cell) {
    if (tty) std::cerr << "\r" << std::string(60, ' ') << "\r";
    std::printf("%-9s %-16s", cell["predicate"].get<std::string>().c_str(),
                cell["family"].get<std::string>().c_str());
    for (auto n : pr::backend_names) {
      const auto& b = cell["backends"][std::string(n)];
      char text[64];
      std::snprintf(text, sizeof text, "%9.2f ns (%6.2fx)", b["ns_per_call"].get<double>(),
                    b["ratio_to_floating"].get<double>());
      std::printf(" %20s", text);
    }
    std::printf("\n");
    std::fflush(stdout);
  };
  const auto progress = [&](const std::string& line) {
    std::cerr << "\r" << line << "          " << std::flush;
  };
  const nlohmann::json table =
      xp::run_predicate_table(o, print_cell, tty ? progress : std::function<void(const std::string&)>{});
  if (!json.empty()) io::write_atomically(json, [&](std::ostream& os) { os << table.dump(2) << '\n'; });
  return 0;
}

// ---- failure-map ---------------------------------------------------------------------------------

struct MapOptions {
  std::string predicate = "orient2d";
  std::string backend;
  int size = 256;
  std::string output;
  std::string record;
};

int run_failure_map(const MapOptions& o) {
  pr::Predicate p;
  if (o.predicate == "orient2d")
    p = pr::Predicate::orient2d;
  else if (o.predicate == "orient3d")
    p = pr::Predicate::orient3d;
  else
    throw UsageError("--predicate must be orient2d or orient3d, not '" + o.predicate + "'");
  if (!pr::is_backend_name(o.backend))
    throw UsageError("--backend must be one of " + pr::backend_names_joined() + ", not '" + o.backend + "'");
  if (o.size < 1 || o.size > 8192) throw UsageError("--size must be in [1, 8192]");
  const std::filesystem::path out(o.output);
  const std::string ext = out.extension().string();
  if (ext != ".pgm" && ext != ".png") throw UsageError("-o must end in .pgm or .png: " + o.output);
  const std::string csv = std::filesystem::path(out).replace_extension(".csv").string();
  {
    std::vector<std::filesystem::path> outs = {out, csv};
    if (!o.record.empty()) outs.emplace_back(o.record);
    io::require_distinct_files({}, outs);
  }

  const auto m = xp::compute_failure_map(p, o.backend, o.size);
  if (ext == ".pgm")
    xp::write_failure_map_pgm(m, o.output);
  else
    xp::write_failure_map_png(m, o.output);
  xp::write_failure_map_csv(m, csv);
  const auto cells = static_cast<long long>(o.size) * o.size;
  std::printf("failure map %s, backend %s, %dx%d cells (u = 2^-53)\n", o.predicate.c_str(), o.backend.c_str(),
              o.size, o.size);
  std::printf("  signs: %lld positive, %lld negative, %lld zero\n", static_cast<long long>(m.positive),
              static_cast<long long>(m.negative), static_cast<long long>(m.zero));
  std::printf("  disagreements with exact: %lld of %lld cells (%.2f%%)\n",
              static_cast<long long>(m.disagreements), cells, 100.0 * m.disagreements / cells);
  std::printf("  wrote %s and %s\n", o.output.c_str(), csv.c_str());
  if (!o.record.empty()) {
    io::write_atomically(o.record, [&](std::ostream& os) { os << xp::failure_map_record(m).dump() << '\n'; });
    std::printf("  wrote the record %s\n", o.record.c_str());
  }
  // An exact backend that disagrees with `exact` is a failed check; `floating` is expected to.
  bool exact_backend = false;
  pr::dispatch_backend(o.backend, [&]<class B>() { exact_backend = B::is_exact; });
  return exact_backend && m.disagreements > 0 ? 1 : 0;
}

}  // namespace

void add_predicates_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("predicates", "Predicate backends: benchmark and failure maps");
  cmd->require_subcommand(1);

  struct BenchArgs {
    xp::PredicateTableOptions table;
    std::string json;
  };
  auto bench_opts = std::make_shared<BenchArgs>();
  auto* bench = cmd->add_subcommand(
      "bench", "ns per call of every backend (" + pr::backend_names_joined() +
                   ") x predicate on three input families (uniform random in [-1,1], near-degenerate: "
                   "on a line/circle/plane/sphere then moved by up to 4 ulps, degenerate: exactly "
                   "collinear/cocircular/coplanar/cospherical integer points), with the ratio to floating");
  bench->add_option("--json", bench_opts->json, "Also write the table (and predicate statistics) as JSON");
  bench
      ->add_option("--calls", bench_opts->table.calls,
                   "Calls per cell (inputs: a cached batch of 4096, visited in a random order of 65536)")
      ->capture_default_str()
      ->check(CLI::Range(std::uint64_t{1}, std::uint64_t{1} << 40));
  bench
      ->add_option("--max-seconds", bench_opts->table.max_seconds,
                   "Stop a cell early after this long (slow exact backend)")
      ->capture_default_str()
      ->check(CLI::PositiveNumber);
  bench->add_option("--seed", bench_opts->table.seed, "Seed of the input families")->capture_default_str();
  bench
      ->add_option("--rounds", bench_opts->table.rounds,
                   "Interleaved timing rounds per cell; the fastest counts (shared machines)")
      ->capture_default_str()
      ->check(CLI::Range(1, 1000));
  bench->callback([bench_opts, &exit_code] { exit_code = run_bench(bench_opts->table, bench_opts->json); });

  auto map_opts = std::make_shared<MapOptions>();
  auto* map = cmd->add_subcommand(
      "failure-map",
      "Kettner, Mehlhorn, Pion, Schirra, Yap (2008) classroom example: sign of orient2d(p, q, r), "
      "p = (0.5 + i*u, 0.5 + j*u) on a size x size grid of adjacent doubles (u = 2^-53), "
      "q = (12,12), r = (24,24). orient3d analogue: sign of orient3d(p, q, r, s), "
      "p = (0.5 + i*u, 0.5 + j*u, 0.5), q = (12,12,12), r = (24,24,24), s = (3,5,7), whose plane "
      "x - 2y + z = 0 crosses the grid along i = 2j. Writes the image (.pgm binary P5, or .png; "
      "negative black, zero grey, positive white; j = 0 at the bottom), a CSV i,j,sign,exact_sign "
      "beside it (same name, .csv), with --record a one-line JSON record for scripts/papers "
      "(papers/README.md), and prints the cells that disagree with the exact backend. "
      "Exit code 1 if an exact backend disagrees.");
  map->add_option("--predicate", map_opts->predicate, "orient2d or orient3d")->capture_default_str();
  map->add_option("--backend", map_opts->backend, pr::backend_names_joined())->required();
  map->add_option("--size", map_opts->size, "Grid side length (cells), 1..8192")->capture_default_str();
  map->add_option("-o,--output", map_opts->output, "Image file, .pgm or .png")->required();
  map->add_option("--record", map_opts->record,
                  "Also write the map as a one-line JSON record with provenance (a JSON Lines file "
                  "scripts/papers reads)");
  map->callback([map_opts, &exit_code] { exit_code = run_failure_map(*map_opts); });
}

}  // namespace molar::apps
