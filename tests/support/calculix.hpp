#pragma once
/// \file calculix.hpp
/// Running CalculiX (`ccx`) on an `.inp` job from a test and reading its `.dat` file.
///
///     MOLAR_NEED_CCX();                       // skips the test when ccx is not installed
///     CalculixRun r = run_calculix(dir / "job.inp");
///     ASSERT_TRUE(r.ok()) << r.log;           // exit status 0 and no "*ERROR" in the output
///     std::array<double, 3> rf = r.total_force.at("FIXED");
///     double worst = r.max_von_mises("ENAMEL");
///
/// What is read from `JOB.dat` (CalculiX 2.20 layout: a title line naming the quantity and the set,
/// a blank line, then one line per node or integration point):
/// - "total force (fx,fy,fz) for set S": `total_force[S]` (from `*NODE PRINT, TOTALS=YES` RF);
/// - "displacements (vx,vy,vz) for set S": `displacements[S]`, node id → (ux, uy, uz);
/// - "stresses (elem, integ.pnt.,sxx,syy,szz,sxy,sxz,syz) for set S": `stresses[S]`, one sample
///   per element and integration point (C3D4: 1 point, C3D10: 4).
/// Set names are as CalculiX prints them (upper case). With several steps or increments the last
/// block of each kind wins.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "shell.hpp"

namespace molar::test_support {

/// True when `ccx` is on the PATH.
inline bool have_ccx() { return run_shell("command -v ccx").status == 0; }

/// Skips the calling test (GTEST_SKIP) when CalculiX is missing; a failure instead where the tools
/// are meant to be installed (MOLAR_REQUIRE_TOOLS=1).
#define MOLAR_NEED_CCX()                             \
  MOLAR_NEED_TOOL(::molar::test_support::have_ccx(), \
                  "ccx (CalculiX) not installed (Debian: apt-get install calculix-ccx)")

/// One stress sample: element id, integration point, components (xx, yy, zz, xy, xz, yz) in MPa.
struct StressSample {
  long element = 0;
  int point = 0;
  std::array<double, 6> s{};

  double von_mises() const {
    const double d1 = s[0] - s[1], d2 = s[1] - s[2], d3 = s[2] - s[0];
    return std::sqrt(0.5 * (d1 * d1 + d2 * d2 + d3 * d3) + 3 * (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]));
  }
};

struct CalculixRun {
  int status = -1;    ///< ccx's exit status (0 = success)
  std::string log;    ///< ccx's stdout and stderr
  std::string error;  ///< the first "*ERROR" line of the log, empty when there is none
  std::map<std::string, std::array<double, 3>> total_force;
  std::map<std::string, std::map<long, std::array<double, 3>>> displacements;
  std::map<std::string, std::vector<StressSample>> stresses;

  bool ok() const { return status == 0 && error.empty(); }
  /// The largest von Mises stress of the set's samples (0 when it has none).
  double max_von_mises(const std::string& set) const {
    double m = 0;
    if (auto it = stresses.find(set); it != stresses.end())
      for (const StressSample& x : it->second) m = std::max(m, x.von_mises());
    return m;
  }
};

/// Parses a CalculiX `.dat` file's text (see the file comment) into `run`.
inline void parse_calculix_dat(const std::string& text, CalculixRun& run) {
  std::istringstream in(text);
  std::string line;
  enum class Block { none, total, displacements, stresses } block = Block::none;
  std::string set;
  auto set_of = [](const std::string& title) {
    const auto at = title.find(" for set ");
    if (at == std::string::npos) return std::string();
    std::istringstream w(title.substr(at + 9));
    std::string name;
    w >> name;
    return name;
  };
  while (std::getline(in, line)) {
    if (line.find("total force (fx,fy,fz)") != std::string::npos) {
      block = Block::total;
      set = set_of(line);
    } else if (line.find("displacements (vx,vy,vz)") != std::string::npos) {
      block = Block::displacements;
      set = set_of(line);
      run.displacements[set].clear();
    } else if (line.find("stresses (elem, integ.pnt.") != std::string::npos) {
      block = Block::stresses;
      set = set_of(line);
      run.stresses[set].clear();
    } else if (line.find(" for set ") != std::string::npos) {
      block = Block::none;  // a quantity this reader does not keep (e.g. the per-node forces)
    } else if (line.find_first_not_of(" \t\r") != std::string::npos) {
      std::istringstream w(line);
      if (block == Block::total) {
        std::array<double, 3> f{};
        if (w >> f[0] >> f[1] >> f[2]) run.total_force[set] = f;
      } else if (block == Block::displacements) {
        long node = 0;
        std::array<double, 3> u{};
        if (w >> node >> u[0] >> u[1] >> u[2]) run.displacements[set][node] = u;
      } else if (block == Block::stresses) {
        StressSample x;
        if (w >> x.element >> x.point >> x.s[0] >> x.s[1] >> x.s[2] >> x.s[3] >> x.s[4] >> x.s[5])
          run.stresses[set].push_back(x);
      }
    }
  }
}

/// Runs `ccx -i JOB` in the job's directory (one thread: the machines are shared) and reads
/// `JOB.dat`. Never throws for a failed solve: look at ok(), error and log.
inline CalculixRun run_calculix(const std::filesystem::path& inp) {
  CalculixRun run;
  const CommandResult r =
      run_shell("cd " + quote(inp.parent_path()) + " && OMP_NUM_THREADS=1 ccx -i " + quote(inp.stem()));
  run.status = r.status;
  run.log = r.out;
  if (const auto at = r.out.find("*ERROR"); at != std::string::npos)
    run.error = r.out.substr(at, r.out.find('\n', at) - at);
  std::ifstream dat(inp.parent_path() / (inp.stem().string() + ".dat"));
  std::stringstream text;
  text << dat.rdbuf();
  parse_calculix_dat(text.str(), run);
  return run;
}

}  // namespace molar::test_support
