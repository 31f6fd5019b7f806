#pragma once
/// \file slices.hpp
/// The slice model of the published method's input: a tooth cut into parallel slices, and in each
/// slice the closed boundary contours of enamel, dentine and pulp (the paper digitises them as point
/// sets). The text format is JSON, `"format": "molar-slices", "version": 1`, documented in
/// tooth/README.md. Reading validates (see validate_slices); every violation is an
/// io::InputError naming the file, the slice and the contour (exit code 2 at the CLI).
#include <array>
#include <cstddef>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace molar::tooth {

/// Which boundary a contour traces. `enamel` is the outer tooth surface on the crown, `dentine` the
/// dentine's outer boundary (the dentine–enamel junction on the crown, the root surface below it),
/// `pulp` the pulp chamber and canals. The numeric values are the label column of `.xyz` clouds.
enum class Boundary : int { enamel = 1, dentine = 2, pulp = 3 };

/// "enamel", "dentine", "pulp".
std::string_view boundary_name(Boundary b) noexcept;
/// The inverse of boundary_name; nullopt for an unknown name.
std::optional<Boundary> parse_boundary(std::string_view name) noexcept;

/// A point in a slice plane, in the plane's (u, v) coordinates (millimetres).
using Point2 = std::array<double, 2>;

/// One closed contour: its vertices in order, the closing edge from the last vertex back to the
/// first implied (the file repeats the first vertex at the end; in memory it is not repeated).
struct Contour {
  Boundary boundary = Boundary::enamel;
  std::vector<Point2> points;
};

/// One cut: the plane's height along the slicing axis and the contours found in it.
struct Slice {
  double height = 0.0;
  std::vector<Contour> contours;
};

/// The frame the slices live in: a 2D point (x, y) of the slice at height h is the 3D point
/// origin + x*u + y*v + h*axis (u, v, axis orthonormal and right-handed).
struct SliceFrame {
  std::array<double, 3> origin{0.0, 0.0, 0.0};
  std::array<double, 3> u{1.0, 0.0, 0.0};
  std::array<double, 3> v{0.0, 1.0, 0.0};
  std::array<double, 3> axis{0.0, 0.0, 1.0};

  /// The 3D point of slice coordinates (x, y) at height h.
  std::array<double, 3> to_world(double x, double y, double h) const noexcept;
};

/// A whole slice file. Heights strictly increase.
struct SliceSet {
  std::string units = "mm";
  std::string source;  ///< where the slices came from ("phantom", a surface file name, ...)
  SliceFrame frame;
  std::vector<Slice> slices;

  std::size_t contour_count() const noexcept;
  std::size_t point_count() const noexcept;
};

/// Checks every rule of the format (tooth/README.md): at least one slice; heights finite and strictly
/// increasing; every contour has ≥ 3 distinct vertices, finite coordinates, no repeated consecutive
/// vertex, non-zero area and no self-intersection (CGAL::is_simple_2 with exact predicates); no two
/// contours of a slice cross or touch; nesting follows the materials — every pulp contour lies inside
/// the dentine region and every dentine (and pulp) contour inside the enamel region wherever the
/// slice has contours of both boundaries (regions by the even–odd rule, so a contour of the same
/// boundary inside another is a hole). Throws InputError("FILE", 0, "slice I (height H), contour J
/// (pulp): reason"); `file` names the input in messages.
void validate_slices(const SliceSet& set, const std::string& file);

/// "slice I (height H), contour J (boundary)", as validation messages name a contour.
std::string contour_location(const SliceSet& set, std::size_t slice, std::size_t contour);

/// Reads and validates a slice file. Malformed JSON is an InputError naming the file and line.
SliceSet read_slices(const std::filesystem::path& file);

/// Parses and validates slice-file text; `file` is used in messages only.
SliceSet parse_slices(const std::string& text, const std::string& file);

/// The JSON text of a slice set (full precision: doubles round-trip exactly).
std::string slices_to_json(const SliceSet& set);

/// Writes a slice file atomically (temporary name, then rename).
void write_slices(const std::filesystem::path& file, const SliceSet& set);

/// Signed area of a closed polygon (positive when counter-clockwise).
double signed_area(const std::vector<Point2>& polygon) noexcept;

/// Perimeter of a closed polygon (including the closing edge).
double perimeter(const std::vector<Point2>& polygon) noexcept;

}  // namespace molar::tooth
