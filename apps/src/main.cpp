// The molar command line. Exit codes: 0 success, 1 a result that failed its check, 2 bad input or
// usage (including every parse error CLI11 reports).
#include <cstdio>
#include <exception>
#include <iostream>

#include "commands.hpp"
#include "molar/io/io.hpp"

int main(int argc, char** argv) {
  CLI::App app{"molar: robust 3D Delaunay testbed and multi-material tetrahedral mesher for teeth"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "molar 0.1.0");
  int exit_code = 0;
  molar::apps::add_predicates_command(app, exit_code);
  molar::apps::add_delaunay_command(app, exit_code);
  molar::apps::add_check_command(app, exit_code);
  molar::apps::add_slices_command(app, exit_code);
  molar::apps::add_mesh_command(app, exit_code);
  molar::apps::add_bench_command(app, exit_code);
  molar::apps::add_experiment_command(app, exit_code);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  } catch (const molar::io::InputError& e) {
    std::cerr << "molar: " << e.what() << '\n';
    return 2;
  } catch (const molar::apps::UsageError& e) {
    std::cerr << "molar: " << e.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "molar: error: " << e.what() << '\n';
    return 2;
  }
  return exit_code;
}
