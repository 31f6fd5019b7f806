#pragma once
/// \file bounding_box.hpp
/// The one axis-aligned bounding box: spatial sort, the paper's 8-vertex box, the cures' perturbation
/// sizes and the generators all measure points with it.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <limits>
#include <span>

namespace molar::triangulation {

struct BoundingBox {
  double lo[3] = {std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity(),
                  std::numeric_limits<double>::infinity()};
  double hi[3] = {-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                  -std::numeric_limits<double>::infinity()};

  bool empty() const noexcept { return !(lo[0] <= hi[0]); }
  void add(const double* p) noexcept {
    for (int k = 0; k < 3; ++k) {
      lo[k] = std::min(lo[k], p[k]);
      hi[k] = std::max(hi[k], p[k]);
    }
  }
  /// Adds points [first, last) of a flat xyz array.
  void add(std::span<const double> xyz, std::size_t first, std::size_t last) noexcept {
    for (std::size_t i = first; i < last; ++i) add(xyz.data() + 3 * i);
  }
  double side(int k) const noexcept { return empty() ? 0.0 : hi[k] - lo[k]; }
  double largest_side() const noexcept { return std::max({side(0), side(1), side(2)}); }
  double centre(int k) const noexcept { return 0.5 * lo[k] + 0.5 * hi[k]; }

  static BoundingBox of(std::span<const double> xyz) noexcept {
    BoundingBox b;
    b.add(xyz, 0, xyz.size() / 3);
    return b;
  }
};

}  // namespace molar::triangulation
