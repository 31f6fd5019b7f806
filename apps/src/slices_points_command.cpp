// `molar slices points`: B-spline contours of a slice file resampled into a labelled point cloud.
#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "cli_support.hpp"
#include "commands.hpp"
#include "molar/tooth/points.hpp"
#include "molar/tooth/slices.hpp"

namespace molar::apps {
namespace {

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

}  // namespace

void add_slices_points(CLI::App& cmd, int& exit_code) {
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

}  // namespace molar::apps
