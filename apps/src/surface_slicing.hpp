#pragma once
/// \file surface_slicing.hpp
/// The options that cut closed surfaces into slices, shared by `molar slices from-stl` and
/// `molar mesh SURFACE...`: one place declares them, checks them and runs the slicer.
#include <CLI/CLI.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "molar/tooth/surface_slicer.hpp"

namespace molar::apps {

struct SurfaceSlicingArgs {
  std::vector<std::string> materials;
  double spacing = 1.0;
  std::optional<double> start;
  std::optional<std::size_t> count;
  std::vector<double> axis;
  std::string axes_file;
  std::string tooth;
  std::optional<double> cej;
  double min_area = 0.01;
  std::size_t max_slices = 10000;
  bool allow_empty = false;
  std::string convention = "auto";
  double gap_tolerance = 0.2;
  bool strict = false;
};

/// Adds --material, --spacing, --start, --slices, --max-slices, --allow-empty, --axis, --axes,
/// --tooth, --cej, --min-area, --convention, --gap-tolerance and --strict to `sub`.
void add_surface_slicing_options(CLI::App* sub, SurfaceSlicingArgs& a);

/// The files the slicing reads besides the surfaces (the teeth-axes file), for the
/// outputs-never-overwrite-inputs check.
std::vector<std::string> slicing_inputs(const std::vector<std::string>& surfaces,
                                        const SurfaceSlicingArgs& a);

/// The slices cut from surface files, and the surfaces themselves (the true solids of `molar mesh`).
struct SlicedSurfaces {
  tooth::SlicingResult result;
  std::shared_ptr<std::vector<tooth::Surface>> surfaces;
  std::vector<tooth::Boundary> boundaries;
};

/// Checks the options against the surfaces (UsageError naming `command`), loads the surfaces and
/// cuts them (io::InputError for bad surfaces or cuts).
SlicedSurfaces slice_surface_files(const std::vector<std::string>& surfaces, const SurfaceSlicingArgs& a,
                                   const std::string& command);

}  // namespace molar::apps
