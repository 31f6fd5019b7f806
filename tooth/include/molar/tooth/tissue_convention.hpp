#pragma once
/// \file tissue_convention.hpp
/// Two ways a set of per-material surfaces can describe a tooth, and the conversion between them
/// (tooth/README.md, "Surface conventions").
///
/// - **nested** (the slice model's own): `enamel` is the outer tooth surface, `dentine` the
///   dentine's outer boundary, `pulp` the pulp; each region contains the next.
/// - **tissue** (what segmentation software exports): each surface bounds its own tissue's volume —
///   an enamel cap (outer surface minus the dentine), a dentine body with the pulp's tunnel, the
///   pulp — and neighbouring surfaces overlap or leave gaps of tenths of a millimetre.
///
/// A tissue-convention slice is turned into a nested one with exact polygon booleans (CGAL's
/// Polygon_set_2 over Epeck) and a report of the area each step moved between materials.
#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "molar/tooth/material_mesh.hpp"
#include "molar/tooth/slices.hpp"

namespace molar::tooth {

/// How the input surfaces describe the tooth; `automatic` ("auto") decides by detect_convention.
enum class Convention { nested, tissue, automatic };

/// "nested", "tissue", "auto".
std::string_view convention_name(Convention c) noexcept;
/// The inverse of convention_name; nullopt for an unknown name.
std::optional<Convention> parse_convention(std::string_view name) noexcept;

/// Knobs of the conversion (all lengths in mm).
struct TissueOptions {
  /// Gaps narrower than this between surfaces are closed: the union of the tissues (and that of
  /// dentine and pulp) is replaced by its morphological closing by a regular 12-gon whose inscribed
  /// circle has diameter `gap_tolerance` (0: no closing).
  double gap_tolerance = 0.2;
  /// Nested validation forbids contours that touch: the dentine contour is kept at least this far
  /// (up to the 12-gon's cos 15° ≈ 0.97) inside the outer contour where enamel is present, and the
  /// pulp this far inside the dentine contour. Pulp that reaches the outside (a canal's apical
  /// foramen) or comes closer is clipped, and reported.
  double margin = 0.02;
  /// Output polygons (and holes) smaller than this are dropped (slivers left by clipping).
  double min_area = 0.01;
};

/// What converting one slice did. Output material of a point: by the nested contours (pulp inside
/// the pulp contours, dentine inside the dentine contours but not the pulp's, enamel in the rest of
/// the outer region, outside beyond it). Where input regions overlap, the precedence pulp, then
/// dentine, then enamel decides.
struct SliceReconciliation {
  std::size_t slice = 0;
  double height = 0.0;
  /// What detect_convention's rule says of this slice alone: nullopt when the slice holds fewer than
  /// two materials (no evidence either way).
  std::optional<Convention> vote;
  /// Area covered by two or more input regions, resolved by the precedence (mm²).
  double overlap_area = 0.0;
  /// moved[from][to] (indices: the Material codes of material_mesh.hpp, 0 = outside), from ≠ to: area of the
  /// `from` surface's region (each surface's own, overlaps counted for every surface claiming them) that
  /// ended up `to`, so an enamel–dentine overlap is enamel → dentine. moved[outside][·]: gaps closed;
  /// moved[pulp][·] at an opening: the canal clipped; moved[·][outside] is always zero.
  std::array<std::array<double, 4>, 4> moved{};
  /// Pulp regions (connected components) that reach within `margin` of the tooth's outside.
  std::size_t canal_openings = 0;
  /// Area of those components clipped from the pulp (part of moved[pulp][·]).
  double opening_area = 0.0;

  double gap_area() const noexcept;    ///< Σ moved[outside][·]
  double moved_area() const noexcept;  ///< Σ of moved off the diagonal
};

/// What slice_surfaces did about conventions.
struct SlicingReport {
  Convention requested = Convention::automatic;
  Convention used = Convention::nested;  ///< the convention the slices were read in
  bool strict = false;
  std::size_t nested_votes = 0, tissue_votes = 0;  ///< slices voting for each convention
  /// One entry per slice (the converted slices' measures; zero for nested input).
  std::vector<SliceReconciliation> slices;

  double moved_area() const noexcept;
  double overlap_area() const noexcept;
  double gap_area() const noexcept;
  std::size_t canal_openings() const noexcept;
  /// Human-readable summary: the convention and why, totals, and one line per slice where
  /// something moved (every slice when `all`).
  std::string to_text(bool all = false) const;
};

/// The vote of one slice (contours tagged by the surface they came from; regions by the even–odd
/// rule). For each pair (outer, inner) of (enamel, dentine), (dentine, pulp), (enamel, pulp) with
/// both regions non-empty, the pair says nested when at least half of the inner region's area lies in
/// the outer region, tissue otherwise (disjoint, or overlapping near the border). The slice votes
/// nested when every pair says nested, tissue when any says tissue, nullopt without a pair.
/// Contours must be simple (InputError naming `file`, slice and contour otherwise).
std::optional<Convention> judge_slice(const SliceSet& set, std::size_t slice, const std::string& file);

/// Converts one tissue-convention slice into nested contours: outer = closing(E ∪ D ∪ P),
/// junction = closing(D ∪ P) ∩ outer (∩ outer eroded by the margin where enamel is present, else the
/// junction is the outer contour and is tagged dentine), pulp = P ∩ junction eroded by the margin.
/// Contours come out counter-clockwise when outer, clockwise when holes.
Slice reconcile_slice(const SliceSet& set, std::size_t slice, const TissueOptions& options,
                      SliceReconciliation& report, const std::string& file);

/// Area of the even–odd region of a slice's contours of one boundary, exact booleans (mm²).
double region_area(const Slice& slice, Boundary boundary);

}  // namespace molar::tooth
