// `molar slices from-stl` on surfaces in the tissue convention (tooth/tissue_convention.hpp): the
// conversion and its printed report, --strict and --convention nested refusing them, nested
// surfaces left as they were.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli.hpp"
#include "tissue_tooth.hpp"

namespace {

using molar::test_support::CliRun;
using molar::test_support::slurp;

class SlicesTissueCli : public molar::test_support::CliTest {
 protected:
  /// Writes the tooth's three surfaces and returns the from-stl arguments naming them. The frame's
  /// origin is the enamel's box centre (z = 3), so heights are z − 3: cuts at z = −8.3, −7.8, …, 5.7,
  /// the first below the root, through the canal alone.
  std::string surfaces(const std::vector<molar::test_support::TriangleSurface>& tooth) const {
    const char* names[] = {"enamel.off", "dentine.off", "pulp.off"};
    std::string args;
    for (std::size_t i = 0; i < 3; ++i) {
      molar::test_support::write_off(dir_ / names[i], tooth[i]);
      args += path(names[i]) + " ";
    }
    return args + "--material enamel --material dentine --material pulp --spacing 0.5 --start -11.8 ";
  }
};

TEST_F(SlicesTissueCli, TissueSurfacesAreConvertedAndTheReportPrinted) {
  const std::string in = surfaces(molar::test_support::tissue_tooth());
  const CliRun r = run("slices from-stl " + in + "-o " + path("t.json"));
  ASSERT_EQ(r.code, 0) << r.text();
  EXPECT_NE(r.out.find("convention: tissue (detected: 25 slices vote tissue, 0 nested)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("reconciled 29 slices: moved "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("1 canal opening\n"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("slice 0 (height -11.3), mm²: overlap 0, gap 0, pulp→dentine 0.153; 1 canal opening"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("slice 25 (height 1.2), mm²: overlap 0.7998, gap 0.7998, outside→enamel 0.7998, "
                       "enamel→dentine 0.7998"),
            std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("wrote " + path("t.json") + ": 29 slices"), std::string::npos) << r.out;
  const CliRun check = run("slices check " + path("t.json"));
  EXPECT_EQ(check.code, 0) << check.text();
  // Without gap closing the gaps stay open (holes of the enamel and dentine regions) and none is closed.
  const CliRun open = run("slices from-stl " + in + "--gap-tolerance 0 -o " + path("g.json"));
  ASSERT_EQ(open.code, 0) << open.text();
  EXPECT_NE(open.out.find("gaps closed 0 mm²), 1 canal opening\n"), std::string::npos) << open.out;
}

TEST_F(SlicesTissueCli, StrictAndForcedNestedRefuseTissueSurfaces) {
  const std::string in = surfaces(molar::test_support::tissue_tooth());
  for (const char* opt : {"--strict", "--convention nested", "--strict --convention nested"}) {
    const CliRun r = run("slices from-stl " + in + opt + " -o " + path("t.json"));
    EXPECT_EQ(r.code, 2) << opt << ": " << r.text();
    EXPECT_NE(r.err.find("slice 1 (height -10.8), contour 2 (pulp): crosses or touches contour 0 (dentine)"),
              std::string::npos)
        << opt << ": " << r.err;
    EXPECT_FALSE(std::filesystem::exists(path("t.json"))) << opt;
  }
  const CliRun both = run("slices from-stl " + in + "--strict --convention tissue -o " + path("t.json"));
  EXPECT_EQ(both.code, 2);
  EXPECT_NE(both.err.find("--strict takes the surfaces as nested"), std::string::npos) << both.err;
  EXPECT_EQ(run("slices from-stl " + in + "--convention onion -o " + path("t.json")).code, 2);
  EXPECT_EQ(run("slices from-stl " + in + "--gap-tolerance -1 -o " + path("t.json")).code, 2);
}

TEST_F(SlicesTissueCli, NestedSurfacesAreWrittenAsCut) {
  const std::string in = surfaces(molar::test_support::nested_tooth());
  const CliRun strict = run("slices from-stl " + in + "--strict -o " + path("strict.json"));
  ASSERT_EQ(strict.code, 0) << strict.text();
  EXPECT_NE(strict.out.find("convention: nested (--strict: input taken as it is)\n"), std::string::npos)
      << strict.out;
  const CliRun detected = run("slices from-stl " + in + "-o " + path("auto.json"));
  ASSERT_EQ(detected.code, 0) << detected.text();
  EXPECT_NE(detected.out.find("convention: nested (detected: 0 slices vote tissue, 24 nested)\n"),
            std::string::npos)
      << detected.out;
  EXPECT_EQ(detected.out.find("reconciled"), std::string::npos) << detected.out;
  EXPECT_EQ(slurp(path("auto.json")), slurp(path("strict.json")));
}

}  // namespace
