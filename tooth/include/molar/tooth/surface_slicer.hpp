#pragma once
/// \file surface_slicer.hpp
/// Slicing real tooth surfaces: closed triangle surfaces (ASCII or binary STL, OFF, PLY — read by
/// CGAL::IO::read_polygon_soup) are cut by parallel planes with CGAL's Polygon_mesh_slicer on a
/// CGAL::Surface_mesh, one surface per material, into the slice model (slices.hpp).
#include <array>
#include <cstddef>
#include <filesystem>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "molar/tooth/slices.hpp"
#include "molar/tooth/tissue_convention.hpp"

namespace molar::tooth {

/// A closed, manifold, consistently oriented triangle surface. Loading rejects anything else with an
/// InputError naming the file: unreadable, empty, non-manifold (an edge with more than two faces or
/// a vertex joining separate fans), not closed (border edges).
class Surface {
 public:
  static Surface load(const std::filesystem::path& file);
  /// From vertex coordinates and triangles (0-based); `name` is used in messages.
  static Surface from_triangles(const std::vector<std::array<double, 3>>& points,
                                const std::vector<std::array<std::size_t, 3>>& triangles,
                                const std::string& name);

  Surface(Surface&&) noexcept;
  Surface& operator=(Surface&&) noexcept;
  ~Surface();

  std::size_t vertex_count() const;
  std::size_t face_count() const;
  const std::string& name() const noexcept;

  /// Centre of the axis-aligned bounding box of the vertices.
  std::array<double, 3> centre() const;
  /// [min, max] of the heights (p − frame.origin)·frame.axis over the vertices.
  std::array<double, 2> height_range(const SliceFrame& frame) const;
  /// The closed contours of the cut at `height`, in the frame's (u, v) coordinates. An open polyline
  /// is an InputError. Consecutive duplicate vertices are merged; loops with fewer than 3 vertices or
  /// an area below `min_area` (a plane grazing a cusp tip) are dropped.
  std::vector<std::vector<Point2>> cut(const SliceFrame& frame, double height, double min_area = 0.01) const;
  /// Signed distance (world coordinates) to the surface: negative inside the solid it bounds. The
  /// sign is CGAL's Side_of_triangle_mesh (ray parity, exact predicates), the magnitude the distance
  /// to the closest point of an AABB tree of the faces; both trees are built on the first call.
  double signed_distance(const std::array<double, 3>& p) const;

 private:
  struct Impl;
  explicit Surface(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

/// One input surface and the boundary it traces.
struct SurfaceInput {
  std::filesystem::path file;
  Boundary boundary = Boundary::enamel;
};

/// A right-handed frame with the given (not necessarily unit) slicing direction and origin; u is the
/// coordinate axis least aligned with the direction, made orthogonal to it.
SliceFrame frame_from_axis(const std::array<double, 3>& direction, const std::array<double, 3>& origin);

/// The frame of one tooth from a teeth-axes JSON file (Open-Full-Jaw's teeth_axes_*.json: per tooth
/// "c" the centre and "x", "y", "z" points along the local axes): origin c, slicing axis z − c (the
/// long axis, pointing to the crown), u along x − c. InputError for a missing tooth or bad entry.
SliceFrame frame_from_teeth_axes(const std::filesystem::path& file, const std::string& tooth);

struct SlicingOptions {
  double spacing = 1.0;              ///< distance between cuts (mm)
  std::optional<double> start;       ///< first height; default: cuts centred on the surfaces' extent
  std::optional<std::size_t> count;  ///< at most this many cuts
  /// Refuse to cut more than this many planes (a surface far larger than a tooth, a tiny spacing, a
  /// stray shell far from the rest): the number is computed before any allocation.
  std::size_t max_slices = 10000;
  double min_area = 0.01;  ///< see Surface::cut (mm²; the phantom uses the same)
  /// Contours of an `enamel` surface below this height are retagged `dentine`: a whole-tooth surface
  /// is enamel on the crown and root dentine below the cemento-enamel junction.
  std::optional<double> cej;
  /// Without it, cuts that find no contour at all (every loop under `min_area`) are an InputError.
  bool allow_empty = false;
  /// How the surfaces describe the tooth (tissue_convention.hpp). `automatic`: tissue when any slice
  /// votes tissue (judge_slice), else nested. Nested cuts are validated as they are; tissue cuts are
  /// converted slice by slice (reconcile_slice) and then validated.
  Convention convention = Convention::automatic;
  /// Today's behaviour: no detection and no conversion; anything not already nested and valid is an
  /// InputError. (With `convention == tissue` an std::invalid_argument.)
  bool strict = false;
  double gap_tolerance = 0.2;  ///< see TissueOptions::gap_tolerance (mm)
  double margin = 0.02;        ///< see TissueOptions::margin (mm)
};

/// Why cut_heights refused: more cuts than `max_slices`, a non-finite extent, or a spacing below the
/// resolution of doubles at the heights. slice_surfaces turns it into an InputError naming the files.
class SlicingError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// Heights of parallel cuts over [lo, hi]: `first + i·spacing` for integers i (never accumulated),
/// from `start` or, by default, centred so that both ends keep a margin of at least spacing / 2;
/// strictly inside (lo, hi), strictly increasing. Throws SlicingError (see above).
std::vector<double> cut_heights(double lo, double hi, const SlicingOptions& options);

/// A validated slice set and what was done to make it one.
struct SlicingResult {
  SliceSet slices;
  SlicingReport report;
};

/// Cuts every surface at common heights (over the union of their extents) into a validated slice set,
/// converting tissue-convention cuts into nested ones (see SlicingOptions::convention). Contours are
/// oriented counter-clockwise when outer and clockwise when holes (even–odd depth). Nested input comes
/// out exactly as cut.
SlicingResult slice_surfaces_with_report(const std::vector<Surface>& surfaces,
                                         const std::vector<Boundary>& boundaries, const SliceFrame& frame,
                                         const SlicingOptions& options = {});

/// slice_surfaces_with_report without the report.
SliceSet slice_surfaces(const std::vector<Surface>& surfaces, const std::vector<Boundary>& boundaries,
                        const SliceFrame& frame, const SlicingOptions& options = {});

}  // namespace molar::tooth
