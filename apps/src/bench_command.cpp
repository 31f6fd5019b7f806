// `molar bench delaunay`: molar against CGAL, same points, same run, alternating.
#include <algorithm>
#include <iostream>
#include <memory>
#include <thread>

#include "commands.hpp"
#include "molar/experiments/delaunay_bench.hpp"
#include "molar/experiments/families.hpp"
#include "molar/io/io.hpp"

namespace molar::apps {

void add_bench_command(CLI::App& app, int& exit_code) {
  CLI::App* bench = app.add_subcommand("bench", "Benchmarks that compare molar with CGAL in the same run");
  bench->require_subcommand(1);
  struct Args {
    std::vector<std::string> families{"uniform", "grid", "sphere", "contours"};
    std::size_t points = 1000000;
    int repeat = 3;
    std::string backend = "adaptive", strategy = "symbolic", json;
    std::uint64_t seed = 1;
    unsigned threads = 0;
  };
  auto a = std::make_shared<Args>();
  CLI::App* d = bench->add_subcommand(
      "delaunay",
      "Build time (ordering + insertion) and peak memory of molar and of CGAL's Delaunay_triangulation_3 "
      "(Epick, range insertion; with --threads > 1 its Parallel_tag version with a lock grid, on TBB) on the "
      "same points; every run in its own child process");
  d->add_option("--families", a->families,
                "comma-separated point families (molar delaunay --help lists them)")
      ->delimiter(',')
      ->check(CLI::IsMember(experiments::family_names()))
      ->capture_default_str();
  d->add_option("--points", a->points, "points per family (grid: the nearest cube k^3)")
      ->capture_default_str();
  d->add_option("--repeat", a->repeat, "repetitions per side (median reported)")
      ->check(CLI::Range(1, 100))
      ->capture_default_str();
  d->add_option("--predicates", a->backend, "molar's backend")->capture_default_str();
  d->add_option("--strategy", a->strategy, "molar's strategy")->capture_default_str();
  d->add_option("--seed", a->seed, "seed of the point families")->capture_default_str();
  d->add_option(
       "--threads", a->threads,
       "threads of both sides; 0 = all cores. molar: parallel only with an exact backend and strategy "
       "symbolic (others insert sequentially, and the table says 1); CGAL: Parallel_tag with a lock grid "
       "(TBB) when > 1")
      ->capture_default_str();
  d->add_option("--json", a->json, "write the rows as JSON");
  d->callback([a, &exit_code] {
    std::vector<experiments::BenchRow> rows;
    nlohmann::json j = nlohmann::json::array();
    const int threads =
        static_cast<int>(a->threads ? a->threads : std::max(1u, std::thread::hardware_concurrency()));
    for (const auto& f : a->families) {
      std::cerr << "bench " << f << " (" << a->points << " points, " << a->repeat << "x each, " << threads
                << " threads)...\n";
      rows.push_back(
          experiments::bench_case({f, a->points}, a->repeat, a->backend, a->strategy, a->seed, threads));
      j.push_back(experiments::to_json(rows.back()));
    }
    std::cout << experiments::format_table(rows);
    if (!a->json.empty()) io::write_atomically(a->json, [&](std::ostream& os) { os << j.dump(2) << '\n'; });
    exit_code = 0;
  });
}

}  // namespace molar::apps
