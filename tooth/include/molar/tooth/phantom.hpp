#pragma once
/// \file phantom.hpp
/// A parametric lower (mandibular) first molar as three implicit solids — the outer crown surface
/// (enamel), the dentine, the pulp — standing in for the published method's resin-embedded molar cut
/// into 12 slices 1 mm apart. Dimensions and construction are documented in tooth/README.md.
///
/// Tooth frame (millimetres): x mesiodistal (+x mesial), y buccolingual (+y buccal), z along the long
/// axis (+z occlusal) with z = 0 on the cemento-enamel junction (CEJ), taken as a plane.
/// Every field is negative inside its solid and roughly a signed distance near its surface.
#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "molar/tooth/slices.hpp"

namespace molar::tooth {

/// One cusp of the occlusal surface: its tip position and height.
struct Cusp {
  double x, y, tip;
};

/// The phantom's dimensions. Defaults: crown 11.1 × 10.5 mm (Lee et al. 2016), crown height 7.5 mm,
/// cervix 9.0 × 9.0 mm and height of contour in the cervical/middle third (Wheeler's Dental Anatomy,
/// Nelson 2015, mandibular first molar), roots 13.0 (mesial) and 12.5 mm (distal), root trunk 3.2 mm,
/// enamel 2.3 mm over the cusps thinning to 0 at the CEJ, pulp chamber 1.6 mm high with its roof
/// 0.5 mm above the CEJ, four pulp horns, two mesial canals and one ribbon-shaped distal canal.
struct PhantomParameters {
  // Crown outline: a stadium (a rectangle capped by two half-ellipses whose centres are
  // ±cap_offset apart) with half-widths varying with height.
  double crown_md = 11.1;       ///< maximum mesiodistal crown width
  double crown_bl = 10.5;       ///< maximum buccolingual crown width
  double cervix_md = 9.0;       ///< mesiodistal width at the CEJ
  double cervix_bl = 9.0;       ///< buccolingual width at the CEJ
  double occlusal_md = 10.0;    ///< mesiodistal width at the cusp-tip level
  double occlusal_bl = 9.2;     ///< buccolingual width at the cusp-tip level
  double crown_height = 7.5;    ///< CEJ to the highest cusp tip
  double contour_height = 3.0;  ///< height of the crown's greatest convexity
  double cap_offset = 2.45;     ///< half-distance of the outline's cap centres (= root centres)
  // Occlusal surface: max of a shallow bowl and one paraboloid per cusp.
  std::vector<Cusp> cusps{
      {3.0, -2.6, 7.5}, {-1.6, -2.7, 7.3}, {3.0, 2.6, 7.1}, {-0.3, 3.0, 7.0}, {-3.6, 1.5, 6.7}};
  double cusp_curvature = 0.42;   ///< paraboloid coefficient: height drop (mm) per mm² from the tip
  double fossa_height = 5.3;      ///< bowl bottom (central fossa)
  double fossa_curvature = 0.01;  ///< bowl rise per mm² from the axis
  // Enamel.
  double enamel_cusp = 2.3;     ///< vertical enamel thickness over each cusp tip
  double enamel_fossa = 1.4;    ///< vertical enamel thickness in the fossa
  double enamel_lateral = 1.3;  ///< lateral enamel thickness on the crown's sides
  double enamel_taper = 2.5;    ///< height above the CEJ over which lateral enamel grows from 0
  // Roots.
  double mesial_root = 13.0;     ///< mesial root length (CEJ to apex)
  double distal_root = 12.5;     ///< distal root length
  double root_trunk = 3.2;       ///< CEJ to the furcation
  double root_splay = 0.5;       ///< outward drift of each root centre from CEJ to apex
  double root_taper_md = 0.55;   ///< relative loss of mesiodistal root width at the apex
  double mesial_taper_bl = 0.6;  ///< relative loss of buccolingual mesial root width at the apex
  double distal_taper_bl = 0.7;  ///< relative loss of buccolingual distal root width at the apex
  // Pulp.
  double chamber_md = 5.2;      ///< chamber width mesiodistal
  double chamber_bl = 3.8;      ///< chamber width buccolingual
  double chamber_roof = 0.5;    ///< roof height (near the cervical line)
  double chamber_floor = -1.1;  ///< floor height (roof − floor = 1.6 mm)
  std::vector<Cusp> horns{{1.5, -0.9, 2.2}, {1.5, 0.9, 2.2}, {-1.4, -0.9, 2.0}, {-1.4, 0.9, 2.0}};
  double horn_radius = 0.6;          ///< horn radius at the chamber's mid-height
  double canal_radius = 0.4;         ///< mesial canal radius at the top (tapers by 60 % to the apex)
  double mesial_canal_offset = 1.3;  ///< buccolingual offset of the two mesial canals
  std::array<double, 2> distal_canal{0.45, 1.1};  ///< distal ribbon canal half-widths (md, bl)
  double canal_top = -0.6;                        ///< canal tops, inside the chamber
  double canal_short = 0.9;                       ///< canals end this far short of the apex
};

/// The phantom's three fields.
class MolarPhantom {
 public:
  explicit MolarPhantom(PhantomParameters p = {});

  /// The outer crown surface (enamel's outer boundary); positive everywhere below the CEJ (z ≤ 0),
  /// since there the outer surface is root dentine.
  double enamel(double x, double y, double z) const;
  /// Dentine's outer boundary: dentine–enamel junction on the crown, root surface below the CEJ.
  double dentine(double x, double y, double z) const;
  /// Pulp chamber, horns and canals.
  double pulp(double x, double y, double z) const;
  /// The field of one boundary.
  double field(Boundary b, double x, double y, double z) const;

  const PhantomParameters& parameters() const noexcept { return p_; }

  /// Heights of the occlusal surface and of the dentine's top at (x, y).
  double occlusal_height(double x, double y) const;
  double dentine_top(double x, double y) const;

 private:
  PhantomParameters p_;
};

/// Heights of `count` cuts `spacing` apart from `start` upward. The default start, −4.5 mm (4.5 mm
/// below the CEJ), makes the paper's 12 cuts of 1 mm run from the roots through the pulp chamber to
/// the cusps (−4.5 … 6.5 mm).
std::vector<double> phantom_heights(int count = 12, double spacing = 1.0,
                                    std::optional<double> start = std::nullopt);

/// Options of zero-set tracing.
struct TraceOptions {
  double grid_step = 0.05;  ///< marching-squares cell size (mm)
  double min_area = 0.01;   ///< loops of smaller area (tangential touches) are dropped (mm²)
};

/// The zero set of a 2D field over the box [x0, x1] × [y0, y1] as closed loops, interior (field < 0)
/// on the left: outer boundaries counter-clockwise, holes clockwise. Marching squares with linear
/// interpolation on cell edges and the cell-centre average deciding saddle cells; the box's border
/// is treated as outside so every loop closes. (No installed library traces 2D isolines.)
std::vector<std::vector<Point2>> trace_zero_set(const std::function<double(double, double)>& field, double x0,
                                                double y0, double x1, double y1,
                                                const TraceOptions& options = {});

/// Cuts the phantom at the given heights into a validated slice set (frame = tooth frame). Pulp
/// contours are traced on a grid 0.4 times as fine as `options.grid_step`.
SliceSet phantom_slices(const MolarPhantom& phantom, const std::vector<double>& heights,
                        const TraceOptions& options = {});

}  // namespace molar::tooth
