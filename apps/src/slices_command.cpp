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
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "molar/io/paths.hpp"
#include "molar/tooth/phantom.hpp"
#include "molar/tooth/points.hpp"
#include "molar/tooth/slices.hpp"
#include "molar/tooth/surface_slicer.hpp"

namespace molar::apps {
namespace {

struct PhantomArgs {
  int slices = 12;
  double spacing = 1.0;
  std::optional<double> start;
  double grid = 0.05;
  std::string output;
};

struct FromStlArgs {
  std::vector<std::string> surfaces;
  std::vector<std::string> materials;
  double spacing = 1.0;
  std::optional<double> start;
  std::optional<std::size_t> count;
  std::vector<double> axis;
  std::string axes_file;
  std::string tooth;
  std::optional<double> cej;
  double min_area = 0.01;
  std::size_t max_slices = 10000;
  bool allow_empty = false;
  std::string output;
};

struct PointsArgs {
  std::string input;
  double point_spacing = 0.25;
  double knot_spacing = 0.25;
  std::size_t min_points = 32;
  bool raw = false;
  bool world = false;
  double tolerance = 0.05;
  double corner_angle = 60.0;
  bool no_validate_fit = false;
  bool allow_empty = false;
  std::size_t max_points = 20'000'000;
  std::string output;
};

bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

/// CLI11's Range lets NaN through (every comparison with NaN is false): these reject it, and
/// infinity, by name.
CLI::Validator finite_range(double lo, double hi, const std::string& what) {
  return CLI::Validator(
      [lo, hi, what](std::string& input) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(input, v)) return "'" + input + "' is not a number";
        if (!std::isfinite(v)) return "'" + input + "' is not a finite number";
        if (!(v >= lo && v <= hi)) return "'" + input + "' is not " + what;
        return {};
      },
      what);
}
const CLI::Validator finite_positive = finite_range(std::numeric_limits<double>::denorm_min(),
                                                    std::numeric_limits<double>::max(), "a positive number");
const CLI::Validator finite_non_negative =
    finite_range(0.0, std::numeric_limits<double>::max(), "a non-negative number");
const CLI::Validator finite_number =
    finite_range(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), "a finite number");

/// Refuses, before any work, an output that is one of the inputs (by file identity, io/paths.hpp)
/// or whose directory does not exist: writing the output first would destroy the input.
void require_output_not_input(const std::vector<std::string>& inputs, const std::string& output) {
  const std::vector<std::filesystem::path> in(inputs.begin(), inputs.end()), out{output};
  io::require_distinct_files(in, out);
}

/// One line per slice: its height and contours per boundary.
void summarise(const tooth::SliceSet& set, const std::string& output) {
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
    summarise(set, a->output);
    exit_code = 0;
  });
}

void add_from_stl(CLI::App& cmd, int& exit_code) {
  auto a = std::make_shared<FromStlArgs>();
  auto* sub = cmd.add_subcommand(
      "from-stl", "Cut closed triangle surfaces (STL, OFF, PLY), one per material, into a slice file");
  sub->add_option("surfaces", a->surfaces, "closed surface files (.stl ASCII or binary, .off, .ply)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--material", a->materials,
                  "boundary each surface traces, in order: enamel (outer crown surface), dentine, pulp "
                  "[enamel for a single surface]")
      ->check(CLI::IsMember({"enamel", "dentine", "pulp"}));
  sub->add_option("--spacing", a->spacing, "distance between cuts (mm)")
      ->check(finite_positive)
      ->capture_default_str();
  sub->add_option("--start", a->start,
                  "height of the first cut (default: cuts centred on the surfaces' extent)")
      ->check(finite_number);
  sub->add_option("--slices", a->count, "at most this many cuts")->check(CLI::PositiveNumber);
  sub->add_option("--max-slices", a->max_slices,
                  "refuse to cut more planes than this (the count is checked before any work)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--allow-empty", a->allow_empty,
                "write the slice file even when no cut finds a contour above --min-area");
  auto* axis =
      sub->add_option("--axis", a->axis,
                      "slicing direction X,Y,Z (default 0,0,1); origin: the first surface's box centre")
          ->delimiter(',')
          ->expected(3)
          ->check(finite_number);
  auto* axes =
      sub->add_option("--axes", a->axes_file,
                      "teeth axes JSON (Open-Full-Jaw teeth_axes_*.json): cut across the tooth's long axis")
          ->check(CLI::ExistingFile);
  auto* tooth_opt = sub->add_option("--tooth", a->tooth, "tooth id in --axes (e.g. 19)");
  axes->needs(tooth_opt);
  tooth_opt->needs(axes);
  axis->excludes(axes);
  sub->add_option("--cej", a->cej,
                  "height of the cemento-enamel junction: enamel contours below it become dentine "
                  "(whole-tooth surfaces)")
      ->check(finite_number);
  sub->add_option("--min-area", a->min_area, "drop contours smaller than this (mm²)")
      ->check(finite_non_negative)
      ->capture_default_str();
  sub->add_option("-o,--output", a->output, "slice file to write (.json)")->required();
  sub->callback([a, &exit_code] {
    if (!a->materials.empty() && a->materials.size() != a->surfaces.size())
      throw UsageError("from-stl: give one --material per surface (" + std::to_string(a->surfaces.size()) +
                       " surfaces, " + std::to_string(a->materials.size()) + " materials)");
    if (a->materials.empty() && a->surfaces.size() > 1)
      throw UsageError("from-stl: several surfaces need one --material each");
    std::vector<std::string> inputs = a->surfaces;
    if (!a->axes_file.empty()) inputs.push_back(a->axes_file);
    require_output_not_input(inputs, a->output);
    std::vector<tooth::Surface> surfaces;
    std::vector<tooth::Boundary> boundaries;
    for (std::size_t i = 0; i < a->surfaces.size(); ++i) {
      if (stderr_is_terminal()) std::cerr << "reading " << a->surfaces[i] << "...\n";
      surfaces.push_back(tooth::Surface::load(a->surfaces[i]));
      boundaries.push_back(a->materials.empty() ? tooth::Boundary::enamel
                                                : *tooth::parse_boundary(a->materials[i]));
    }
    tooth::SliceFrame frame;
    if (!a->axes_file.empty()) {
      frame = tooth::frame_from_teeth_axes(a->axes_file, a->tooth);
    } else {
      const std::array<double, 3> dir = a->axis.empty()
                                            ? std::array<double, 3>{0, 0, 1}
                                            : std::array<double, 3>{a->axis[0], a->axis[1], a->axis[2]};
      try {
        frame = tooth::frame_from_axis(dir, surfaces.front().centre());
      } catch (const std::invalid_argument& e) {
        throw UsageError(std::string("from-stl: --axis: ") + e.what());
      }
    }
    tooth::SlicingOptions o;
    o.spacing = a->spacing;
    o.start = a->start;
    o.count = a->count;
    o.cej = a->cej;
    o.min_area = a->min_area;
    o.max_slices = a->max_slices;
    o.allow_empty = a->allow_empty;
    const auto set = tooth::slice_surfaces(surfaces, boundaries, frame, o);
    tooth::write_slices(a->output, set);
    summarise(set, a->output);
    exit_code = 0;
  });
}

void add_points(CLI::App& cmd, int& exit_code) {
  auto a = std::make_shared<PointsArgs>();
  auto* sub = cmd.add_subcommand(
      "points", "Fit closed B-splines to the contours, resample them, write a labelled .xyz cloud");
  sub->add_option("slices", a->input, "slice file (.json)")->required()->check(CLI::ExistingFile);
  sub->add_option("--point-spacing", a->point_spacing, "arc length between resampled points (mm)")
      ->check(finite_positive)
      ->capture_default_str();
  sub->add_option("--knot-spacing", a->knot_spacing,
                  "arc length between B-spline knots (mm); refined where the fit misses --tolerance")
      ->check(finite_positive)
      ->capture_default_str();
  sub->add_option("--tolerance", a->tolerance,
                  "largest distance between the fitted curve and the digitised contour, anywhere (mm); "
                  "where no smooth fit meets it the contour's own edges are kept")
      ->check(finite_positive)
      ->capture_default_str();
  sub->add_option("--corner-angle", a->corner_angle,
                  "a vertex where the contour turns by more than this (degrees) is kept as a corner")
      ->check(finite_range(0.0, 180.0, "in [0, 180]"))
      ->capture_default_str();
  sub->add_flag("--no-validate-fit", a->no_validate_fit,
                "write the cloud even when the resampled contours cross, touch or leave their nesting");
  sub->add_flag("--allow-empty", a->allow_empty, "write an empty cloud when the slice file has no contour");
  sub->add_option("--max-points", a->max_points, "refuse to write more points than this")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_option("--min-points", a->min_points, "at least this many points per contour")
      ->check(CLI::Range(3, 1000000))
      ->capture_default_str();
  sub->add_flag("--raw", a->raw, "keep the digitised contour vertices (no B-spline)");
  sub->add_flag("--world", a->world,
                "write the surfaces' own coordinates instead of the slice frame (x, y in-plane, z height)");
  sub->add_option("-o,--output", a->output,
                  "labelled point file to write (.xyz: x y z slice boundary contour)")
      ->required();
  sub->callback([a, &exit_code] {
    require_output_not_input({a->input}, a->output);
    const auto set = tooth::read_slices(a->input);
    tooth::PointCloudOptions o;
    o.point_spacing = a->point_spacing;
    o.fit.knot_spacing = a->knot_spacing;
    o.min_points = a->min_points;
    o.raw = a->raw;
    o.world = a->world;
    o.fit.tolerance = a->tolerance;
    o.fit.corner_angle = a->corner_angle;
    o.validate = !a->no_validate_fit;
    o.allow_empty = a->allow_empty;
    o.max_points = a->max_points;
    const auto cloud = tooth::contours_to_points(set, o, a->input);
    tooth::write_labelled_xyz(a->output, cloud, a->input);
    const auto n = cloud.counts();
    std::cout << "wrote " << a->output << ": " << cloud.points.size() << " points (enamel " << n[1]
              << ", dentine " << n[2] << ", pulp " << n[3] << ") from " << set.slices.size() << " slices, "
              << set.contour_count() << " contours\n";
    if (!a->raw)
      std::cout << "B-spline fit: max deviation " << std::setprecision(3) << cloud.max_deviation
                << " mm along the whole curve (slice " << cloud.worst_slice << ", contour "
                << cloud.worst_contour << "; tolerance " << a->tolerance << " mm), max area change "
                << 100.0 * cloud.max_area_change << " %, " << cloud.corners << " corners kept, "
                << cloud.kept_segments << " digitised edges kept in " << cloud.polyline_contours
                << " contours (" << cloud.folded_contours << " where the fit folded over itself)\n";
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
  add_from_stl(*cmd, exit_code);
  add_points(*cmd, exit_code);
  add_check(*cmd, exit_code);
}

}  // namespace molar::apps
