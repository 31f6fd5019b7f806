// `molar slices`: the published method's input — parallel slices of a molar with the boundary
// contours of enamel, dentine and pulp (tooth/README.md describes the slice format and the cloud).
//
//   molar slices phantom  [--slices 12] [--spacing 1.0] [--start -4.5] -o SLICES.json
//   molar slices from-stl SURFACE... [--material enamel|dentine|pulp]... [--spacing 1.0]
//                         [--axis X,Y,Z | --axes teeth_axes.json --tooth 19] -o SLICES.json
//   molar slices points   SLICES.json [--point-spacing 0.25] [--raw] -o POINTS.xyz
//   molar slices check    SLICES.json
//
// Exit codes: 0 success, 2 bad input or usage (an InputError names the file and the slice/contour).
#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "commands.hpp"
#include "molar/tooth/phantom.hpp"
#include "molar/tooth/points.hpp"
#include "molar/tooth/slices.hpp"
#include "molar/tooth/surface_slicer.hpp"

namespace molar::apps {

/// One line per slice: its height and contours per boundary.
void summarise_slices(const tooth::SliceSet& set, const std::string& output) {
  std::size_t lo = SIZE_MAX, hi = 0;
  for (const auto& s : set.slices) {
    lo = std::min(lo, s.contours.size());
    hi = std::max(hi, s.contours.size());
  }
  std::cout << "wrote " << output << ": " << set.slices.size() << " slices (heights "
            << set.slices.front().height << " to " << set.slices.back().height << " mm), "
            << set.contour_count() << " contours (" << lo << " to " << hi << " per slice), "
            << set.point_count() << " contour points\n";
}

namespace {

struct PhantomArgs {
  int slices = 12;
  double spacing = 1.0;
  std::optional<double> start;
  double grid = 0.05;
  std::string output;
};

void add_phantom(CLI::App& cmd, int& exit_code) {
  auto a = std::make_shared<PhantomArgs>();
  auto* sub = cmd.add_subcommand("phantom", "Cut the built-in lower first molar phantom into a slice file");
  sub->add_option("--slices", a->slices, "number of cuts")
      ->check(CLI::Range(1, 100000))
      ->capture_default_str();
  sub->add_option("--spacing", a->spacing, "distance between cuts (mm)")
      ->check(finite_positive)
      ->capture_default_str();
  sub->add_option("--start", a->start,
                  "height of the lowest cut above the cemento-enamel junction (mm) [-4.5]")
      ->check(finite_number);
  sub->add_option("--grid", a->grid, "contour tracing grid step (mm)")
      ->check(finite_range(1e-3, 1.0, "in [0.001, 1]"))
      ->capture_default_str();
  sub->add_option("-o,--output", a->output, "slice file to write (.json)")->required();
  sub->callback([a, &exit_code] {
    require_output_not_input({}, a->output);
    tooth::TraceOptions trace;
    trace.grid_step = a->grid;
    const auto heights = tooth::phantom_heights(a->slices, a->spacing, a->start);
    if (stderr_is_terminal()) std::cerr << "cutting the phantom at " << heights.size() << " heights...\n";
    const auto set = tooth::phantom_slices(tooth::MolarPhantom{}, heights, trace);
    tooth::write_slices(a->output, set);
    summarise_slices(set, a->output);
    exit_code = 0;
  });
}

void add_check(CLI::App& cmd, int& exit_code) {
  auto input = std::make_shared<std::string>();
  auto* sub = cmd.add_subcommand(
      "check", "Validate a slice file (closed, simple, nested contours; increasing heights)");
  sub->add_option("slices", *input, "slice file (.json)")->required();
  sub->callback([input, &exit_code] {
    const auto set = tooth::read_slices(*input);
    std::cout << *input << ": valid, " << set.slices.size() << " slices, " << set.contour_count()
              << " contours, " << set.point_count() << " contour points\n";
    exit_code = 0;
  });
}

}  // namespace

void add_slices_command(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand(
      "slices", "Slice contours of a tooth: the phantom, real surfaces, labelled point clouds");
  cmd->require_subcommand(1);
  add_phantom(*cmd, exit_code);
  add_slices_from_stl(*cmd, exit_code);
  add_slices_points(*cmd, exit_code);
  add_check(*cmd, exit_code);
}

}  // namespace molar::apps
