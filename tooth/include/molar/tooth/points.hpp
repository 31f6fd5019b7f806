#pragma once
/// \file points.hpp
/// Contours to points: the labelled point cloud the Delaunay stage consumes. Each contour is fitted
/// with a closed B-spline (bspline.hpp) and resampled at a target arc-length spacing, or kept as
/// digitised (`raw`). Every point carries its slice, its boundary and its contour.
///
/// `.xyz` layout (tooth/README.md): `#` comment lines, then one point a line
/// `x y z slice boundary contour` — coordinates in the slice frame (x, y in the slice plane, z the
/// slice height) unless `world` is set, slice and contour 0-based indices into the slice file,
/// boundary 1 = enamel, 2 = dentine, 3 = pulp. io::read_points reads the first three
/// columns and ignores the rest.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "molar/tooth/bspline.hpp"
#include "molar/tooth/slices.hpp"
#include "molar/triangulation/mesh_data.hpp"

namespace molar::tooth {

struct PointCloudOptions {
  double point_spacing = 0.25;  ///< arc length between resampled points (mm)
  /// At least this many points per contour, so that small contours (canals) keep their area: an
  /// N-gon inscribed in a circle loses a fraction ≈ 2π²/(3N²) of its area, 0.6 % for N = 32.
  std::size_t min_points = 32;
  bool raw = false;    ///< keep the digitised vertices instead of fitting and resampling
  bool world = false;  ///< write source (world) coordinates instead of the slice frame
  BSplineFitOptions fit;
  /// The resampled contours must pass the slice file's own validation (closed, simple, no crossing
  /// or touching, nesting): a fit that breaks it is an InputError naming slice and contour. Off:
  /// the cloud is written anyway (the user takes responsibility).
  bool validate = true;
  /// An empty cloud (the slice file holds no contour) is an InputError unless this is set.
  bool allow_empty = false;
  /// Refuse to produce more points than this (estimated from the contours' lengths before any
  /// resampling): a contour of 1e10 mm at 0.25 mm would otherwise exhaust memory.
  std::size_t max_points = 20'000'000;
};

struct LabelledPoint {
  std::array<double, 3> xyz;
  std::uint32_t slice;
  Boundary boundary;
  std::uint32_t contour;
};

/// The cloud and the fit's report. Deviations are the two-sided curve–polygon distance measured
/// along the whole curve (fit_contour).
struct PointCloud {
  std::vector<LabelledPoint> points;
  double max_deviation = 0.0;   ///< largest curve–polygon distance of any contour (fit_contour)
  std::size_t worst_slice = 0;  ///< where max_deviation occurred
  std::size_t worst_contour = 0;
  double max_area_change = 0.0;       ///< largest |area(resampled) − area(digitised)| / area(digitised)
  std::size_t corners = 0;            ///< digitised vertices kept as corners
  std::size_t kept_segments = 0;      ///< polygon edges kept where no smooth fit met the tolerance
  std::size_t polyline_contours = 0;  ///< contours with at least one kept edge
  std::size_t folded_contours = 0;    ///< contours whose fit folded over itself: digitised edges kept

  /// Only the coordinates, for the Delaunay stage.
  triangulation::PointSet point_set() const;
  /// Points per boundary, indexed by the enum value (0 unused).
  std::array<std::size_t, 4> counts() const;
};

/// The labelled cloud of a slice set. `file` names the slice file in errors (InputError naming the
/// slice and the contour): a fit that fails, a resampled set that breaks validation, coordinates
/// that overflow with `world`, an empty cloud, more than `max_points`.
PointCloud contours_to_points(const SliceSet& set, const PointCloudOptions& options = {},
                              const std::string& file = "slices");

/// Writes the labelled `.xyz` atomically, with a header comment naming the columns and codes.
void write_labelled_xyz(const std::filesystem::path& file, const PointCloud& cloud,
                        const std::string& source = {});

/// Reads a labelled `.xyz` (six columns); InputError with file and line on malformed lines.
PointCloud read_labelled_xyz(const std::filesystem::path& file);

}  // namespace molar::tooth
