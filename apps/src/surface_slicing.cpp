// The options that cut closed surfaces into slices (surface_slicing.hpp).
#include "surface_slicing.hpp"

#include <iostream>

#include "cli_support.hpp"
#include "commands.hpp"
#include "molar/tooth/slices.hpp"
#include "molar/tooth/tissue_convention.hpp"

namespace molar::apps {

void add_surface_slicing_options(CLI::App* sub, SurfaceSlicingArgs& a) {
  sub->add_option("--material", a.materials,
                  "boundary each surface traces, in order: enamel (outer crown surface), dentine, pulp "
                  "[enamel for a single surface]")
      ->check(CLI::IsMember({"enamel", "dentine", "pulp"}));
  sub->add_option("--spacing", a.spacing, "distance between cuts (mm)")
      ->check(finite_positive)
      ->capture_default_str();
  sub->add_option("--start", a.start,
                  "height of the first cut (default: cuts centred on the surfaces' extent)")
      ->check(finite_number);
  sub->add_option("--slices", a.count, "at most this many cuts")->check(CLI::PositiveNumber);
  sub->add_option("--max-slices", a.max_slices,
                  "refuse to cut more planes than this (the count is checked before any work)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  sub->add_flag("--allow-empty", a.allow_empty,
                "write the slice file even when no cut finds a contour above --min-area");
  auto* axis =
      sub->add_option("--axis", a.axis,
                      "slicing direction X,Y,Z (default 0,0,1); origin: the first surface's box centre")
          ->delimiter(',')
          ->expected(3)
          ->check(finite_number);
  auto* axes =
      sub->add_option("--axes", a.axes_file,
                      "teeth axes JSON (Open-Full-Jaw teeth_axes_*.json): cut across the tooth's long axis")
          ->check(CLI::ExistingFile);
  auto* tooth_opt = sub->add_option("--tooth", a.tooth, "tooth id in --axes (e.g. 19)");
  axes->needs(tooth_opt);
  tooth_opt->needs(axes);
  axis->excludes(axes);
  sub->add_option("--cej", a.cej,
                  "height of the cemento-enamel junction: enamel contours below it become dentine "
                  "(whole-tooth surfaces)")
      ->check(finite_number);
  sub->add_option("--min-area", a.min_area, "drop contours smaller than this (mm²)")
      ->check(finite_non_negative)
      ->capture_default_str();
  sub->add_option("--convention", a.convention,
                  "how the surfaces describe the tooth: nested (enamel = outer surface, dentine = its "
                  "outer boundary, pulp), tissue (each surface bounds its own tissue: enamel cap, "
                  "dentine with the pulp's tunnel, pulp; converted to nested), auto (detected per slice)")
      ->check(CLI::IsMember({"nested", "tissue", "auto"}))
      ->capture_default_str();
  sub->add_option("--gap-tolerance", a.gap_tolerance,
                  "tissue convention: close gaps between surfaces narrower than this (mm; 0: none)")
      ->check(finite_non_negative)
      ->capture_default_str();
  sub->add_flag("--strict", a.strict,
                "no detection or conversion: refuse surfaces whose cuts are not already nested and valid");
}

std::vector<std::string> slicing_inputs(const std::vector<std::string>& surfaces,
                                        const SurfaceSlicingArgs& a) {
  std::vector<std::string> inputs = surfaces;
  if (!a.axes_file.empty()) inputs.push_back(a.axes_file);
  return inputs;
}

SlicedSurfaces slice_surface_files(const std::vector<std::string>& files, const SurfaceSlicingArgs& a,
                                   const std::string& command) {
  if (!a.materials.empty() && a.materials.size() != files.size())
    throw UsageError(command + ": give one --material per surface (" + std::to_string(files.size()) +
                     " surfaces, " + std::to_string(a.materials.size()) + " materials)");
  if (a.materials.empty() && files.size() > 1)
    throw UsageError(command + ": several surfaces need one --material each");
  if (a.strict && a.convention == "tissue")
    throw UsageError(command + ": --strict takes the surfaces as nested; it excludes --convention tissue");
  std::vector<tooth::Surface> surfaces;
  std::vector<tooth::Boundary> boundaries;
  for (std::size_t i = 0; i < files.size(); ++i) {
    if (stderr_is_terminal()) std::cerr << "reading " << files[i] << "...\n";
    surfaces.push_back(tooth::Surface::load(files[i]));
    boundaries.push_back(a.materials.empty() ? tooth::Boundary::enamel
                                             : *tooth::parse_boundary(a.materials[i]));
  }
  tooth::SliceFrame frame;
  if (!a.axes_file.empty()) {
    frame = tooth::frame_from_teeth_axes(a.axes_file, a.tooth);
  } else {
    const std::array<double, 3> dir = a.axis.empty() ? std::array<double, 3>{0, 0, 1}
                                                     : std::array<double, 3>{a.axis[0], a.axis[1], a.axis[2]};
    try {
      frame = tooth::frame_from_axis(dir, surfaces.front().centre());
    } catch (const std::invalid_argument& e) {
      throw UsageError(command + ": --axis: " + e.what());
    }
  }
  tooth::SlicingOptions o;
  o.spacing = a.spacing;
  o.start = a.start;
  o.count = a.count;
  o.cej = a.cej;
  o.min_area = a.min_area;
  o.max_slices = a.max_slices;
  o.allow_empty = a.allow_empty;
  o.convention = *tooth::parse_convention(a.convention);
  o.gap_tolerance = a.gap_tolerance;
  o.strict = a.strict;
  SlicedSurfaces out;
  out.result = tooth::slice_surfaces_with_report(surfaces, boundaries, frame, o);
  out.surfaces = std::make_shared<std::vector<tooth::Surface>>(std::move(surfaces));
  out.boundaries = std::move(boundaries);
  return out;
}

}  // namespace molar::apps
