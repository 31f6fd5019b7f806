// `molar slices from-stl`: closed surfaces (one per material) cut into a slice file.
#include <array>
#include <iostream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "cli_support.hpp"
#include "commands.hpp"
#include "molar/tooth/slices.hpp"
#include "molar/tooth/surface_slicer.hpp"
#include "surface_slicing.hpp"

namespace molar::apps {
namespace {

struct FromStlArgs {
  std::vector<std::string> surfaces;
  SurfaceSlicingArgs slicing;
  std::string output;
};

}  // namespace

void add_slices_from_stl(CLI::App& cmd, int& exit_code) {
  auto a = std::make_shared<FromStlArgs>();
  auto* sub = cmd.add_subcommand(
      "from-stl", "Cut closed triangle surfaces (STL, OFF, PLY), one per material, into a slice file");
  sub->add_option("surfaces", a->surfaces, "closed surface files (.stl ASCII or binary, .off, .ply)")
      ->required()
      ->check(CLI::ExistingFile);
  add_surface_slicing_options(sub, a->slicing);
  sub->add_option("-o,--output", a->output, "slice file to write (.json)")->required();
  sub->callback([a, &exit_code] {
    require_output_not_input(slicing_inputs(a->surfaces, a->slicing), a->output);
    const auto result = slice_surface_files(a->surfaces, a->slicing, "from-stl").result;
    tooth::write_slices(a->output, result.slices);
    std::cout << result.report.to_text();
    summarise_slices(result.slices, a->output);
    exit_code = 0;
  });
}

}  // namespace molar::apps
