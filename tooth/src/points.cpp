// Contours to a labelled point cloud (points.hpp).
#include "molar/tooth/points.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "molar/io/io.hpp"

namespace molar::tooth {

triangulation::PointSet PointCloud::point_set() const {
  triangulation::PointSet out;
  out.reserve(points.size());
  for (const auto& p : points) out.push_back(p.xyz[0], p.xyz[1], p.xyz[2]);
  return out;
}

std::array<std::size_t, 4> PointCloud::counts() const {
  std::array<std::size_t, 4> n{0, 0, 0, 0};
  for (const auto& p : points) ++n[static_cast<std::size_t>(p.boundary)];
  return n;
}

namespace {

/// True when the closed polygon does not cross or touch itself (validate_slices's own rule, run on
/// the contour alone).
bool is_simple_contour(const std::vector<Point2>& pts) {
  SliceSet one;
  one.slices.push_back({0.0, {{Boundary::enamel, pts}}});
  try {
    validate_slices(one, "");
  } catch (const io::InputError&) {
    return false;
  }
  return true;
}

/// The fit that keeps every edge of the polygon.
ContourFit polyline_fit(const std::vector<Point2>& polygon) {
  ContourFit fit;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    ContourPiece p;
    p.kind = ContourPiece::Kind::segment;
    p.a = polygon[i];
    p.b = polygon[(i + 1) % polygon.size()];
    fit.pieces.push_back(p);
  }
  fit.kept_segments = polygon.size();
  return fit;
}

}  // namespace

PointCloud contours_to_points(const SliceSet& set, const PointCloudOptions& options,
                              const std::string& file) {
  using io::InputError;
  PointCloud cloud;
  // Estimated size first, so that a huge contour is refused before anything is allocated.
  const auto min_points = static_cast<double>(std::max<std::size_t>(options.min_points, 3));
  double estimate = 0.0;
  for (const auto& slice : set.slices)
    for (const auto& contour : slice.contours) {
      const double length = perimeter(contour.points);
      estimate += options.raw ? static_cast<double>(contour.points.size())
                              : std::max(length / options.point_spacing, min_points) + 1.0;
    }
  if (!(estimate <= static_cast<double>(options.max_points))) {
    std::ostringstream os;
    os << "the contours would give about " << std::setprecision(3) << estimate
       << " points, more than the limit of " << options.max_points
       << " (--max-points raises it, a larger --point-spacing lowers the count)";
    throw InputError(file, 0, os.str());
  }
  SliceSet resampled = set;  // the output contours, validated like the input
  for (std::size_t s = 0; s < set.slices.size(); ++s) {
    const Slice& slice = set.slices[s];
    for (std::size_t c = 0; c < slice.contours.size(); ++c) {
      const Contour& contour = slice.contours[c];
      std::vector<Point2> pts;
      if (options.raw) {
        pts = contour.points;
      } else {
        ContourFit fit;
        try {
          fit = fit_contour(contour.points, options.fit);
          const double length = fit.length();
          const double spacing = std::min(options.point_spacing, length / min_points);
          pts = resample_contour(fit, spacing);
          // A fit within the tolerance can still fold over where the contour is thinner than twice
          // the tolerance (a blade edge, a narrow isthmus): then this contour keeps its digitised
          // edges (the input passed validation, so they are simple). Crossings between contours and
          // nesting are judged on the whole slice below and stay errors.
          if (!is_simple_contour(pts)) {
            fit = polyline_fit(contour.points);
            pts = resample_contour(fit, spacing);
            ++cloud.folded_contours;
          }
        } catch (const std::exception& e) {
          throw InputError(file, 0,
                           contour_location(set, s, c) + ": cannot fit the contour (" + e.what() + ")");
        }
        if (fit.deviation > cloud.max_deviation) {
          cloud.max_deviation = fit.deviation;
          cloud.worst_slice = s;
          cloud.worst_contour = c;
        }
        cloud.corners += fit.corners;
        cloud.kept_segments += fit.kept_segments;
        cloud.polyline_contours += fit.kept_segments > 0;
        const double a0 = std::abs(signed_area(contour.points));
        cloud.max_area_change =
            std::max(cloud.max_area_change, std::abs(std::abs(signed_area(pts)) - a0) / a0);
      }
      for (const auto& p : pts) {
        const std::array<double, 3> xyz = options.world ? set.frame.to_world(p[0], p[1], slice.height)
                                                        : std::array<double, 3>{p[0], p[1], slice.height};
        if (!std::isfinite(xyz[0]) || !std::isfinite(xyz[1]) || !std::isfinite(xyz[2]))
          throw InputError(file, 0,
                           contour_location(set, s, c) +
                               (options.world ? ": a point overflows in world coordinates (frame origin + "
                                                "x·u + y·v + height·axis is not finite)"
                                              : ": a resampled point is not finite"));
        cloud.points.push_back(
            {xyz, static_cast<std::uint32_t>(s), contour.boundary, static_cast<std::uint32_t>(c)});
      }
      resampled.slices[s].contours[c].points = std::move(pts);
    }
  }
  if (cloud.points.empty() && !options.allow_empty)
    throw InputError(file, 0,
                     "no points: the slice file holds no contour (an empty cloud is written only when "
                     "asked for, --allow-empty)");
  if (!options.raw && options.validate) {
    try {
      validate_slices(resampled, file);
    } catch (const InputError& e) {
      // e.what() is "FILE: slice …, contour …: reason"; keep the part after the file name.
      std::string what = e.what();
      const std::string prefix = file + ": ";
      if (what.rfind(prefix, 0) == 0) what.erase(0, prefix.size());
      throw InputError(file, 0,
                       "after B-spline resampling, " + what +
                           " (a smaller --tolerance or --knot-spacing follows the digitised contours "
                           "closer; --no-validate-fit writes the cloud anyway)");
    }
  }
  return cloud;
}

void write_labelled_xyz(const std::filesystem::path& file, const PointCloud& cloud,
                        const std::string& source) {
  io::write_atomically(file, [&](std::ostream& os) {
    os << "# molar labelled points, version 1" << (source.empty() ? "" : ", from " + source) << "\n";
    os << "# columns: x y z slice boundary contour (boundary 1 = enamel, 2 = dentine, 3 = pulp)\n";
    os << std::setprecision(17);
    for (const auto& p : cloud.points)
      os << p.xyz[0] << ' ' << p.xyz[1] << ' ' << p.xyz[2] << ' ' << p.slice << ' '
         << static_cast<int>(p.boundary) << ' ' << p.contour << '\n';
  });
}

PointCloud read_labelled_xyz(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw io::InputError(file.string(), 0, "cannot open");
  PointCloud cloud;
  std::string line;
  std::size_t number = 0;
  while (std::getline(in, line)) {
    ++number;
    const auto first = line.find_first_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    std::istringstream is(line);
    LabelledPoint p{};
    int boundary = 0;
    if (!(is >> p.xyz[0] >> p.xyz[1] >> p.xyz[2] >> p.slice >> boundary >> p.contour))
      throw io::InputError(file.string(), number, "expected: x y z slice boundary contour");
    if (!std::isfinite(p.xyz[0]) || !std::isfinite(p.xyz[1]) || !std::isfinite(p.xyz[2]))
      throw io::InputError(file.string(), number, "non-finite coordinate");
    if (boundary < 1 || boundary > 3)
      throw io::InputError(file.string(), number, "boundary must be 1 (enamel), 2 (dentine) or 3 (pulp)");
    p.boundary = static_cast<Boundary>(boundary);
    cloud.points.push_back(p);
  }
  return cloud;
}

}  // namespace molar::tooth
