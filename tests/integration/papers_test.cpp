// papers/: the figure scripts run end to end against the built molar and write real PNG images.
// Catches a script that crashes, skips a figure, or writes something that is not a picture.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>
#include <vector>

#include "png.hpp"
#include "shell.hpp"
#include "temp_dir.hpp"

namespace {

namespace fs = std::filesystem;
using molar::test_support::png_size;
using molar::test_support::quote;
using molar::test_support::run_shell;

TEST(Papers, SliceFiguresAreDrawnFromMolarsOutputs) {
  const molar::test_support::TempDir dir;
  const std::string data = std::string(MOLAR_SHARED_DATA_DIR) + "/open-full-jaw";
  const bool have_tooth = fs::exists(data + "/tooth_19.stl");
  if (!have_tooth && std::getenv("CI")) FAIL() << data << " is missing in CI";
  const auto r = run_shell(
      "/usr/bin/python3 " + quote(std::string(MOLAR_TEST_DATA_DIR) + "/../papers/figures_slices.py") +
      " --molar " + quote(MOLAR_BINARY) + " --out " + quote(dir.path()) + " --data " + quote(data));
  ASSERT_EQ(r.status, 0) << r.out;
  // The phantom's cloud as molar printed it: about 3140 points at 0.25 mm over 12 cuts.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(r.out, m, std::regex(R"(phantom\.xyz: (\d+) points)"))) << r.out;
  EXPECT_GT(std::stoul(m[1].str()), 3000u) << r.out;
  std::vector<std::string> names = {"slices_phantom.png", "cloud_phantom.png"};
  if (have_tooth) names.insert(names.end(), {"slices_tooth19.png", "cloud_tooth19.png"});
  for (const auto& n : names) {
    const auto [w, h] = png_size(dir / n);
    EXPECT_GT(w, 300u) << n;
    EXPECT_GT(h, 300u) << n;
    EXPECT_GT(fs::file_size(dir / n), 20000u) << n << ": too small to hold the drawing";
  }
}

}  // namespace
