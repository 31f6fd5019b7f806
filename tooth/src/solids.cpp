// The true solids as nested fields (solids.hpp).
#include "molar/tooth/solids.hpp"

#include <algorithm>
#include <limits>
#include <stdexcept>

namespace molar::tooth {

SolidOracle phantom_solids(std::shared_ptr<const MolarPhantom> phantom) {
  return [phantom = std::move(phantom)](double x, double y, double h) {
    const double d = phantom->dentine(x, y, h);
    return std::array<double, 3>{std::min(phantom->enamel(x, y, h), d), d, phantom->pulp(x, y, h)};
  };
}

SolidOracle surface_solids(std::shared_ptr<const std::vector<Surface>> surfaces,
                           const std::vector<Boundary>& boundaries, Convention convention,
                           const SliceFrame& frame) {
  if (surfaces->size() != boundaries.size())
    throw std::invalid_argument("surface_solids: one boundary per surface");
  if (convention == Convention::automatic)
    throw std::invalid_argument("surface_solids: the convention must be decided (nested or tissue)");
  const bool tissue = convention == Convention::tissue;
  return [surfaces = std::move(surfaces), boundaries, tissue, frame](double x, double y, double h) {
    constexpr double none = std::numeric_limits<double>::infinity();
    std::array<double, 3> own{none, none, none};  // per boundary: enamel, dentine, pulp
    const auto p = frame.to_world(x, y, h);
    for (std::size_t i = 0; i < surfaces->size(); ++i) {
      double& d = own[static_cast<std::size_t>(boundaries[i]) - 1];
      d = std::min(d, (*surfaces)[i].signed_distance(p));
    }
    if (!tissue) return own;
    return std::array<double, 3>{std::min({own[0], own[1], own[2]}), std::min(own[1], own[2]), own[2]};
  };
}

}  // namespace molar::tooth
