#pragma once
/// \file slice_fields.hpp
/// The material fields of a slice stack: per slice, the signed distance to three nested regions —
/// the tooth (outer surface), the dentine (inside the dentine–enamel junction and the root surface)
/// and the pulp — and between slices their linear interpolation, Raya and Udupa's shape-based
/// interpolation (IEEE TMI 9(1):32–42, 1990). Branching roots and canals that appear or vanish get a
/// deterministic answer without any contour correspondence: they come out of the interpolated field.
///
/// Rules (tooth/README.md, "Labels between slices"):
/// - the tooth region of a slice is the enamel region where the slice has enamel contours, else the
///   dentine region (below the crown the outer surface is root dentine), so where a slice has no
///   enamel the junction's field equals the outer one and enamel thins to zero;
/// - regions of one boundary by the even–odd rule (a contour inside another of the same boundary
///   is a hole), as the slice format defines them;
/// - a region a slice does not have (the pulp above the chamber's roof) has the field +Δ there, Δ the
///   thickness of the slab being interpolated: the region then closes inside the slab like a cap,
///   higher where it is deeper in the other slice;
/// - the interpolated fields are made monotone (pulp ≥ dentine ≥ tooth, as signed distances to
///   nested regions are), so the material is the innermost region with a negative field.
#include <array>
#include <cstddef>
#include <memory>
#include <vector>

#include "molar/tooth/material_mesh.hpp"
#include "molar/tooth/slices.hpp"

namespace molar::tooth {

/// The three nested regions of a slice, outermost first.
enum class Region : int { tooth = 0, dentine = 1, pulp = 2 };
inline constexpr int region_count = 3;

/// The material of the innermost region whose field is negative (outside when none is).
Material material_of_fields(const std::array<double, 3>& phi) noexcept;

class SliceFields {
 public:
  /// `contours[s]` holds slice s's closed contours (the polygons the mesh reproduces: resampled
  /// points, closing edge implied), `heights[s]` its height; heights strictly increase.
  SliceFields(const std::vector<std::vector<Contour>>& contours, std::vector<double> heights);
  SliceFields(SliceFields&&) noexcept;
  SliceFields& operator=(SliceFields&&) noexcept;
  ~SliceFields();

  std::size_t slice_count() const noexcept { return heights_.size(); }
  const std::vector<double>& heights() const noexcept { return heights_; }
  /// Whether slice s has region r at all.
  bool has_region(std::size_t s, Region r) const noexcept;

  /// Signed distance (negative inside) from (x, y) in slice s to region r's boundary; +inf when
  /// the slice lacks the region.
  double distance(std::size_t s, Region r, double x, double y) const;
  /// The three fields in slice s (unclamped).
  std::array<double, 3> slice_fields(std::size_t s, double x, double y) const;
  /// The material of (x, y) in slice s (the nested point-in-polygon answer).
  Material slice_material(std::size_t s, double x, double y) const;

  /// The slab [heights[k], heights[k+1]] that contains height h (clamped to the stack's ends).
  std::size_t slab_of(double h) const noexcept;
  /// The interpolated, monotone fields at (x, y, h) (see the file comment).
  std::array<double, 3> fields(double x, double y, double h) const;
  Material material(double x, double y, double h) const { return material_of_fields(fields(x, y, h)); }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::vector<double> heights_;
};

}  // namespace molar::tooth
