#pragma once
/// \file solids.hpp
/// The true solids of an input that has them — the phantom's implicit tissues, or closed surfaces —
/// as the three nested fields the tooth mesher labels and repairs with between the cuts.
#include <array>
#include <functional>
#include <memory>
#include <vector>

#include "molar/tooth/phantom.hpp"
#include "molar/tooth/slices.hpp"
#include "molar/tooth/surface_slicer.hpp"
#include "molar/tooth/tissue_convention.hpp"

namespace molar::tooth {

/// Three fields at a point of the slice frame (x, y in the cut plane, h the height), negative inside
/// and roughly signed distances near the surfaces: the tooth, the dentine (with the pulp), the pulp —
/// the same nesting as SliceFields. A missing tissue's field is +infinity.
using SolidOracle = std::function<std::array<double, 3>(double x, double y, double h)>;

/// The phantom's tissues (its enamel field is the cap alone, so the tooth is enamel ∪ dentine).
SolidOracle phantom_solids(std::shared_ptr<const MolarPhantom> phantom);

/// Closed surfaces, one boundary each, read in `convention` (nested or tissue; the convention the
/// slicer used, SlicingReport::used), in the slices' frame. Nested: each surface bounds its boundary's
/// region (the enamel surface is the tooth's outer surface). Tissue: each bounds its tissue alone, and
/// the regions are unions (tooth = E ∪ D ∪ P, dentine region = D ∪ P), taken as the minimum of the
/// signed distances — exact in sign, a distance outside, a lower bound of the depth inside. Several
/// surfaces of one boundary are a union too. Overlaps and gaps between tissue surfaces are not
/// reconciled here: the mesher corrects the solids to the (reconciled) slices on every cut.
SolidOracle surface_solids(std::shared_ptr<const std::vector<Surface>> surfaces,
                           const std::vector<Boundary>& boundaries, Convention convention,
                           const SliceFrame& frame);

}  // namespace molar::tooth
