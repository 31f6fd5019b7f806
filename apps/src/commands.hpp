#pragma once
/// \file commands.hpp
/// Each subcommand lives in its own file and registers itself on the top-level app. A callback
/// stores its exit code in `exit_code`: 0 success, 1 a result that failed its check, 2 bad input or
/// usage. Bad input is thrown as molar::UsageError or io::InputError and mapped to 2 in main.
#include <CLI/CLI.hpp>
#include <stdexcept>
#include <string>

namespace molar::tooth {
struct SliceSet;
}

namespace molar::apps {

/// A usage error found after parsing (inconsistent options, out-of-range values): exit code 2.
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

void add_predicates_command(CLI::App& app, int& exit_code);  // predicates_command.cpp
void add_delaunay_command(CLI::App& app, int& exit_code);    // delaunay_command.cpp
void add_check_command(CLI::App& app, int& exit_code);       // check_command.cpp
void add_slices_command(CLI::App& app, int& exit_code);      // slices_command.cpp
void add_slices_from_stl(CLI::App& slices, int& exit_code);  // slices_from_stl_command.cpp
void add_slices_points(CLI::App& slices, int& exit_code);    // slices_points_command.cpp
void add_bench_command(CLI::App& app, int& exit_code);       // bench_command.cpp
void add_mesh_command(CLI::App& app, int& exit_code);        // mesh_command.cpp
void add_experiment_command(CLI::App& app, int& exit_code);  // experiment_command.cpp

/// One line after writing a slice file: slices, heights, contours (slices_command.cpp).
void summarise_slices(const tooth::SliceSet& set, const std::string& output);

}  // namespace molar::apps
