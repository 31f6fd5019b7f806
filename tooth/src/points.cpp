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

PointCloud contours_to_points(const SliceSet& set, const PointCloudOptions& options) {
  PointCloud cloud;
  for (std::size_t s = 0; s < set.slices.size(); ++s) {
    const Slice& slice = set.slices[s];
    for (std::size_t c = 0; c < slice.contours.size(); ++c) {
      const Contour& contour = slice.contours[c];
      std::vector<Point2> pts;
      if (options.raw) {
        pts = contour.points;
      } else {
        const BSplineFit fit = fit_closed_bspline(contour.points, options.fit);
        if (fit.max_deviation > cloud.max_deviation) {
          cloud.max_deviation = fit.max_deviation;
          cloud.worst_slice = s;
          cloud.worst_contour = c;
        }
        const double length = fit.curve.length();
        const double spacing =
            std::min(options.point_spacing,
                     length / static_cast<double>(std::max<std::size_t>(options.min_points, 3)));
        pts = resample_by_arc_length(fit.curve, spacing);
        const double a0 = std::abs(signed_area(contour.points));
        cloud.max_area_change =
            std::max(cloud.max_area_change, std::abs(std::abs(signed_area(pts)) - a0) / a0);
      }
      for (const auto& p : pts) {
        const std::array<double, 3> xyz = options.world ? set.frame.to_world(p[0], p[1], slice.height)
                                                        : std::array<double, 3>{p[0], p[1], slice.height};
        cloud.points.push_back(
            {xyz, static_cast<std::uint32_t>(s), contour.boundary, static_cast<std::uint32_t>(c)});
      }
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
      throw io::InputError(file.string(), number,
                                      "boundary must be 1 (enamel), 2 (dentine) or 3 (pulp)");
    p.boundary = static_cast<Boundary>(boundary);
    cloud.points.push_back(p);
  }
  return cloud;
}

}  // namespace molar::tooth
