#pragma once
/// \file cli_support.hpp
/// Pieces every subcommand's options use: validators that refuse NaN and infinity by name (CLI11's
/// Range lets NaN through, every comparison with NaN being false), the terminal test for progress
/// output, and the output-overwrites-input check (io/paths.hpp) for commands with one output.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cmath>
#include <filesystem>
#include <limits>
#include <string>
#include <vector>

#include "molar/io/paths.hpp"

namespace molar::apps {

inline bool stderr_is_terminal() { return ::isatty(STDERR_FILENO) == 1; }

inline CLI::Validator finite_range(double lo, double hi, const std::string& what) {
  return CLI::Validator(
      [lo, hi, what](std::string& input) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(input, v)) return "'" + input + "' is not a number";
        if (!std::isfinite(v)) return "'" + input + "' is not a finite number";
        if (!(v >= lo && v <= hi)) return "'" + input + "' is not " + what;
        return {};
      },
      what);
}
inline const CLI::Validator finite_positive = finite_range(
    std::numeric_limits<double>::denorm_min(), std::numeric_limits<double>::max(), "a positive number");
inline const CLI::Validator finite_non_negative =
    finite_range(0.0, std::numeric_limits<double>::max(), "a non-negative number");
inline const CLI::Validator finite_number =
    finite_range(-std::numeric_limits<double>::max(), std::numeric_limits<double>::max(), "a finite number");

/// Refuses, before any work, an output that is one of the inputs (by file identity, io/paths.hpp)
/// or whose directory does not exist: writing the output first would destroy the input.
inline void require_output_not_input(const std::vector<std::string>& inputs, const std::string& output) {
  const std::vector<std::filesystem::path> in(inputs.begin(), inputs.end()), out{output};
  io::require_distinct_files(in, out);
}

}  // namespace molar::apps
