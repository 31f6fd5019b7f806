/// require_distinct_files: an output that is an input or another output, by identity (same path
/// spelt differently, hard link, symbolic link, TetGen companion), or whose directory is missing,
/// is refused before any work. Each case names the overwrite it would have let through.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "molar/io/paths.hpp"

namespace fs = std::filesystem;
using molar::io::OutputConflictError;
using molar::io::require_distinct_files;

namespace {

class Paths : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("molar_paths_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    old_ = fs::current_path();
    fs::current_path(dir_);
  }
  void TearDown() override {
    fs::current_path(old_);
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  static void touch(const fs::path& p) { std::ofstream(p) << "x\n"; }

  /// The message of the OutputConflictError, or "" when the call passed.
  static std::string conflict(std::vector<fs::path> in, std::vector<fs::path> out) {
    try {
      require_distinct_files(in, out);
    } catch (const OutputConflictError& e) {
      return e.what();
    }
    return "";
  }

  fs::path dir_, old_;
};

TEST_F(Paths, DistinctFilesPass) {
  touch("in.xyz");
  EXPECT_EQ(conflict({"in.xyz"}, {"out.tets", "stats.json"}), "");
  EXPECT_EQ(conflict({"in.xyz"}, {"", "out.vtu"}), "");  // an option not given
  EXPECT_EQ(conflict({"in.xyz"}, {}), "");
}

TEST_F(Paths, SameSpellingAndDotSlash) {
  // `check c.vtu --json c.vtu` would have replaced the mesh by its report.
  touch("c.vtu");
  const std::string m = conflict({"c.vtu"}, {"c.vtu"});
  EXPECT_NE(m.find("output 'c.vtu' would overwrite input 'c.vtu'"), std::string::npos) << m;
  EXPECT_NE(conflict({"c.vtu"}, {"./c.vtu"}), "");
  EXPECT_NE(conflict({"./c.vtu"}, {dir_ / "sub" / ".." / "c.vtu"}), "") << "sub/ does not exist";
  EXPECT_NE(conflict({"c.vtu"}, {dir_ / "c.vtu"}), "");
}

TEST_F(Paths, TwoOutputsThatAreOneFile) {
  // `-o same.tets --stats same.tets`: the mesh would be lost under the stats, neither file exists.
  touch("in.xyz");
  const std::string m = conflict({"in.xyz"}, {"same.tets", "./same.tets"});
  EXPECT_NE(m.find("is the same file as output 'same.tets'"), std::string::npos) << m;
  EXPECT_NE(conflict({"in.xyz"}, {"same.tets", "same.tets"}), "");
}

TEST_F(Paths, HardLink) {
  touch("a.node");
  fs::create_hard_link("a.node", "b.node");
  EXPECT_NE(conflict({"a.node"}, {"b.node"}), "");
}

TEST_F(Paths, SymbolicLinks) {
  touch("real.xyz");
  fs::create_symlink("real.xyz", "link.xyz");
  EXPECT_NE(conflict({"real.xyz"}, {"link.xyz"}), "");
  EXPECT_NE(conflict({"link.xyz"}, {"real.xyz"}), "");
  // A directory reached through a link.
  fs::create_directory("d");
  touch("d/p.xyz");
  fs::create_directory_symlink("d", "dl");
  EXPECT_NE(conflict({"d/p.xyz"}, {"dl/p.xyz"}), "");
  // Two outputs, one a dangling link to the other: writing one replaces the other's target.
  fs::create_symlink("target.tets", "dangling.tets");
  EXPECT_NE(conflict({"real.xyz"}, {"target.tets", "dangling.tets"}), "");
}

TEST_F(Paths, TetgenCompanions) {
  // Writing out.node writes out.ele too, reading in.node as a mesh reads in.ele.
  touch("m.node");
  touch("m.ele");
  const std::string m = conflict({"m.node"}, {"m.ele"});
  EXPECT_NE(m.find("companion"), std::string::npos) << m;
  EXPECT_NE(conflict({"m.ele"}, {"m.node"}), "");
  EXPECT_NE(conflict({"in.xyz"}, {"o.node", "o.ele"}), "");
  EXPECT_EQ(conflict({"m.node"}, {"n.ele"}), "");
}

TEST_F(Paths, OutputDirectoryMustExist) {
  touch("in.xyz");
  const std::string m = conflict({"in.xyz"}, {"missing/out.tets"});
  EXPECT_NE(m.find("output directory 'missing' does not exist"), std::string::npos) << m;
  fs::create_directory("isdir");
  EXPECT_NE(conflict({"in.xyz"}, {"isdir"}).find("is a directory"), std::string::npos);
}

TEST_F(Paths, IsAnInputError) {
  // Exit code 2 at the command line comes from catching InputError.
  touch("c.vtu");
  EXPECT_THROW(require_distinct_files(std::vector<fs::path>{"c.vtu"}, std::vector<fs::path>{"c.vtu"}),
               molar::io::InputError);
}

}  // namespace
