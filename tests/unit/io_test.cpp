/// Readers and writers: round trips for every format, every malformed case with its line number,
/// atomic writes and the canonical .tets form. Over 600 lines because the round trips and the
/// malformed cases share the input builders defined here (tricky decimals, binary PLY of both
/// endians, truncated buffers); splitting would move them to a header used by these tests alone.
#include "molar/io/io.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <bit>
#include <charconv>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include "temp_dir.hpp"

namespace mt = molar::io;
namespace fs = std::filesystem;

namespace {

/// A fresh directory per test, removed afterwards.
class TempDir {
 public:
  TempDir() {
    path_ = molar::test_support::test_scratch_path("molar_io_");
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }
  fs::path operator/(const std::string& name) const { return path_ / name; }
  const fs::path& path() const { return path_; }
  std::vector<std::string> entries() const {
    std::vector<std::string> out;
    for (const auto& e : fs::directory_iterator(path_)) out.push_back(e.path().filename().string());
    std::sort(out.begin(), out.end());
    return out;
  }

 private:
  fs::path path_;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& text) {
  std::ofstream out(p, std::ios::binary);
  out << text;
}

/// Coordinates chosen to break any printing that loses bits: thirds, tiny and huge magnitudes,
/// a subnormal, negative zero, and random doubles over the whole exponent range.
mt::PointSet tricky_points(std::size_t random_count, unsigned seed) {
  mt::PointSet p;
  p.push_back(0.1, 1.0 / 3.0, -2.0 / 3.0);
  p.push_back(1e-300, -1e300, 4.9406564584124654e-324);
  p.push_back(-0.0, 0.0, 123456789.123456789);
  p.push_back(std::nextafter(1.0, 2.0), std::nextafter(1.0, 0.0), -std::numeric_limits<double>::max());
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_int_distribution<int> exponent(-60, 60);
  for (std::size_t i = 0; i < random_count; ++i)
    p.push_back(std::ldexp(unit(rng), exponent(rng)), unit(rng), std::ldexp(unit(rng), exponent(rng)));
  return p;
}

::testing::AssertionResult bit_equal(const mt::PointSet& a, const mt::PointSet& b) {
  if (a.xyz.size() != b.xyz.size())
    return ::testing::AssertionFailure() << "sizes differ: " << a.xyz.size() << " vs " << b.xyz.size();
  for (std::size_t i = 0; i < a.xyz.size(); ++i)
    if (std::bit_cast<std::uint64_t>(a.xyz[i]) != std::bit_cast<std::uint64_t>(b.xyz[i]))
      return ::testing::AssertionFailure()
             << "coordinate " << i << " differs: " << a.xyz[i] << " vs " << b.xyz[i];
  return ::testing::AssertionSuccess();
}

/// The unit cube split into 5 tetrahedra (one central, four corners); corner i = (i&1, i>>1&1, i>>2&1),
/// scaled and shifted by values that are not short decimals.
mt::MeshData cube_mesh(bool with_labels, bool with_steiner) {
  mt::MeshData m;
  for (int i = 0; i < 8; ++i)
    m.points.push_back(0.1 + (i & 1) / 3.0, -0.7 + ((i >> 1) & 1) * 1.1, 1e-3 + ((i >> 2) & 1) * 2.0 / 7.0);
  m.tets = {{1, 2, 4, 7}, {0, 1, 2, 4}, {3, 1, 2, 7}, {5, 1, 4, 7}, {6, 2, 4, 7}};
  if (with_labels) m.labels = {7, 7, 9, -3, 7};
  if (with_steiner) m.points.steiner = {0, 0, 1, 0, 0, 0, 0, 1};
  return m;
}

/// Tetrahedra with labels, order-free: sorted tet → label (the msh writer groups by label).
std::map<mt::Tet, int> labelled_set(const mt::MeshData& m) {
  std::map<mt::Tet, int> out;
  for (std::size_t c = 0; c < m.tets.size(); ++c) {
    mt::Tet t = m.tets[c];
    std::sort(t.begin(), t.end());
    out[t] = m.labels.empty() ? 0 : m.labels[c];
  }
  return out;
}

/// Runs `f`, expecting an InputError whose line is `line` and whose message contains `fragment`.
template <class F>
::testing::AssertionResult input_error(F&& f, std::size_t line, const std::string& fragment) {
  try {
    f();
  } catch (const mt::InputError& e) {
    std::string msg = e.what();
    if (e.line() != line)
      return ::testing::AssertionFailure() << "line " << e.line() << ", expected " << line << ": " << msg;
    if (msg.find(fragment) == std::string::npos)
      return ::testing::AssertionFailure() << "message lacks '" << fragment << "': " << msg;
    std::string prefix = e.file() + (line ? ":" + std::to_string(line) + ": " : ": ");
    if (msg.rfind(prefix, 0) != 0)
      return ::testing::AssertionFailure() << "message lacks prefix '" << prefix << "': " << msg;
    return ::testing::AssertionSuccess();
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "other exception: " << e.what();
  }
  return ::testing::AssertionFailure() << "no exception";
}

mt::PointSet points(const std::string& fmt, const std::string& text) {
  return mt::read_points_from_buffer("in." + fmt, text, fmt);
}
mt::MeshData mesh(const std::string& fmt, const std::string& text) {
  return mt::read_mesh_from_buffer("in." + fmt, text, fmt);
}

std::string shortest(double v) {
  char buf[64];
  auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}

}  // namespace

// ---- InputError and canonical form -----------------------------------------------------------

TEST(InputError, MessageNamesFileAndLine) {
  mt::InputError with_line("a.xyz", 12, "bad thing");
  EXPECT_STREQ(with_line.what(), "a.xyz:12: bad thing");
  EXPECT_EQ(with_line.file(), "a.xyz");
  EXPECT_EQ(with_line.line(), 12u);
  mt::InputError without("a.xyz", 0, "bad thing");
  EXPECT_STREQ(without.what(), "a.xyz: bad thing");
}

TEST(CanonicalTets, SortsWithinAndAcrossTetrahedra) {
  std::vector<mt::Tet> tets = {{9, 3, 5, 1}, {2, 8, 0, 4}, {9, 3, 1, 0}, {4, 0, 8, 2}};
  auto c = mt::canonical_tets(tets);
  ASSERT_EQ(c.size(), tets.size());
  for (const auto& t : c) EXPECT_TRUE(std::is_sorted(t.begin(), t.end()));
  EXPECT_TRUE(std::is_sorted(c.begin(), c.end()));
  EXPECT_EQ(c[0], (mt::Tet{0, 1, 3, 9}));
  EXPECT_EQ(c[1], (mt::Tet{0, 2, 4, 8}));
  EXPECT_EQ(c[2], (mt::Tet{0, 2, 4, 8}));
  EXPECT_EQ(c[3], (mt::Tet{1, 3, 5, 9}));
  // Lexicographic, not by sum: {0,2,4,8} sorts after {0,1,3,9}. The text is the same tets, one a line.
  EXPECT_EQ(mt::canonical_tets_text(tets), "0 1 3 9\n0 2 4 8\n0 2 4 8\n1 3 5 9\n");
}

TEST(CanonicalTets, TextIndependentOfOrder) {
  std::mt19937 rng(7);
  std::vector<mt::Tet> tets;
  for (int i = 0; i < 500; ++i) {
    mt::Tet t;
    for (auto& v : t) v = rng() % 100000;
    tets.push_back(t);
  }
  std::string reference = mt::canonical_tets_text(tets);
  for (auto& t : tets) std::shuffle(t.begin(), t.end(), rng);
  std::shuffle(tets.begin(), tets.end(), rng);
  EXPECT_EQ(mt::canonical_tets_text(tets), reference);
  // Each line has four ascending integers and one space between them; lines ascend.
  std::istringstream in(reference);
  std::string line;
  mt::Tet previous{};
  int lines = 0;
  while (std::getline(in, line)) {
    mt::Tet t;
    int consumed = 0;
    ASSERT_EQ(std::sscanf(line.c_str(), "%u %u %u %u%n", &t[0], &t[1], &t[2], &t[3], &consumed), 4);
    EXPECT_EQ(static_cast<std::size_t>(consumed), line.size());
    EXPECT_EQ(line, std::to_string(t[0]) + " " + std::to_string(t[1]) + " " + std::to_string(t[2]) + " " +
                        std::to_string(t[3]));
    EXPECT_TRUE(std::is_sorted(t.begin(), t.end()));
    if (lines++ > 0) {
      EXPECT_LE(previous, t);
    }
    previous = t;
  }
  EXPECT_EQ(lines, 500);
}

// ---- point round trips -----------------------------------------------------------------------

TEST(PointRoundTrip, XyzBitExact) {
  TempDir dir;
  auto p = tricky_points(2000, 1);
  mt::write_points(dir / "p.xyz", p);
  EXPECT_TRUE(bit_equal(mt::read_points(dir / "p.xyz"), p));
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"p.xyz"});  // no temporary left
}

TEST(PointRoundTrip, NodeBitExact) {
  TempDir dir;
  mt::MeshData m;
  m.points = tricky_points(500, 2);
  m.tets = {{0, 1, 2, 3}};
  mt::write_mesh(dir / "m.node", m);
  EXPECT_TRUE(bit_equal(mt::read_points(dir / "m.node"), m.points));
  EXPECT_EQ(dir.entries(), (std::vector<std::string>{"m.ele", "m.node"}));
}

TEST(PointRoundTrip, OffAndAsciiPlyBitExact) {
  auto p = tricky_points(300, 3);
  std::string off = "OFF\n# a comment\n" + std::to_string(p.size()) + " 1 0\n";
  std::string ply =
      "ply\nformat ascii 1.0\ncomment made by hand\nelement vertex " + std::to_string(p.size()) +
      "\nproperty float nx\nproperty double z\nproperty uchar red\nproperty double x\nproperty double y\n"
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  for (std::size_t i = 0; i < p.size(); ++i) {
    off += shortest(p[i][0]) + " " + shortest(p[i][1]) + " " + shortest(p[i][2]) + " 255 0 0\n";
    ply += "0.5 " + shortest(p[i][2]) + " 7 " + shortest(p[i][0]) + " " + shortest(p[i][1]) + "\n";
  }
  off += "3 0 1 2\n";
  ply += "3 0 1 2\n";
  EXPECT_TRUE(bit_equal(points("off", off), p));
  EXPECT_TRUE(bit_equal(points("ply", ply), p));
  // Headerless OFF and COFF are accepted as well.
  EXPECT_EQ(points("off", "4 0 0\n0 0 0\n1 0 0\n0 1 0\n0 0 1\n").size(), 4u);
  EXPECT_EQ(points("off", "COFF 1 0 0\n1 2 3 0 0 0 1\n").xyz, (std::vector<double>{1, 2, 3}));
}

namespace {

/// Appends `v` as `T` in the given byte order.
template <class T>
void put(std::string& out, T v, bool big_endian) {
  unsigned char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));
  if (big_endian != (std::endian::native == std::endian::big)) std::reverse(b, b + sizeof(T));
  out.append(reinterpret_cast<const char*>(b), sizeof(T));
}

/// A binary PLY: an element before the vertices (with a list), vertices with x as double, y as
/// float, z as int among other properties, then faces (a list).
std::string binary_ply(bool big, const mt::PointSet& p, std::size_t drop_bytes = 0) {
  std::string s = std::string("ply\nformat ") + (big ? "binary_big_endian" : "binary_little_endian") +
                  " 1.0\nelement camera 2\nproperty list uchar float params\nproperty short id\n"
                  "element vertex " +
                  std::to_string(p.size()) +
                  "\nproperty uchar alpha\nproperty double x\nproperty ushort junk\nproperty float y\n"
                  "property int z\nelement face 2\nproperty list uint uint vertex_indices\nend_header\n";
  for (int c = 0; c < 2; ++c) {
    put<std::uint8_t>(s, static_cast<std::uint8_t>(c + 2), big);
    for (int k = 0; k < c + 2; ++k) put<float>(s, 1.5f * static_cast<float>(k), big);
    put<std::int16_t>(s, static_cast<std::int16_t>(-c), big);
  }
  for (std::size_t i = 0; i < p.size(); ++i) {
    put<std::uint8_t>(s, 200, big);
    put<double>(s, p[i][0], big);
    put<std::uint16_t>(s, 65535, big);
    put<float>(s, static_cast<float>(p[i][1]), big);
    put<std::int32_t>(s, static_cast<std::int32_t>(p[i][2]), big);
  }
  for (int f = 0; f < 2; ++f) {
    put<std::uint32_t>(s, 3, big);
    for (std::uint32_t k = 0; k < 3; ++k) put<std::uint32_t>(s, k, big);
  }
  s.resize(s.size() - drop_bytes);
  return s;
}

}  // namespace

TEST(PointRoundTrip, BinaryPlyBothEndiansBitExact) {
  // y must be a float and z an int to round-trip through those types.
  mt::PointSet p;
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> unit(-1000, 1000);
  for (int i = 0; i < 100; ++i) p.push_back(unit(rng), static_cast<float>(unit(rng)), std::round(unit(rng)));
  p.push_back(-0.0, -1.0f, -2147483648.0);
  for (bool big : {false, true}) {
    SCOPED_TRACE(big ? "big endian" : "little endian");
    EXPECT_TRUE(bit_equal(points("ply", binary_ply(big, p)), p));
    // Shorter than declared: cut into the faces, then into the vertices.
    EXPECT_TRUE(input_error([&] { points("ply", binary_ply(big, p, 5)); }, 12,
                            "binary data ends early in element 'face'"));
    // Each vertex is 19 bytes, each face 16: dropping both faces and 57 bytes leaves 98 whole vertices.
    EXPECT_TRUE(input_error([&] { points("ply", binary_ply(big, p, 2 * 16 + 19 * 3)); }, 6,
                            "binary data ends early in element 'vertex' item 98 of 101"));
  }
}

// ---- mesh round trips ------------------------------------------------------------------------

class MeshRoundTrip : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshRoundTrip, PointsTetsLabelsSteiner) {
  const std::string ext = GetParam();
  for (bool labels : {false, true}) {
    for (bool steiner : {false, true}) {
      SCOPED_TRACE(ext + (labels ? " labels" : "") + (steiner ? " steiner" : ""));
      TempDir dir;
      mt::MeshData m = cube_mesh(labels, steiner);
      m.points.xyz[0] = 0.1 + 1e-17;  // still 0.1: exercises shortest printing
      m.points.xyz[4] = std::nextafter(-0.7, 0.0);
      mt::write_mesh(dir / ("m" + ext), m);
      mt::MeshData r = mt::read_mesh(dir / ("m" + ext));
      EXPECT_TRUE(bit_equal(r.points, m.points));
      EXPECT_EQ(mt::canonical_tets(r.tets), mt::canonical_tets(m.tets));
      EXPECT_EQ(r.labels.empty(), !labels);
      EXPECT_EQ(labelled_set(r), labelled_set(m));
      if (ext == ".msh")
        EXPECT_EQ(r.tets.size(), m.tets.size());
      else
        EXPECT_EQ(r.tets, m.tets);  // these formats keep the order
      // Every format but Medit's stores Steiner flags.
      if (ext != ".mesh")
        EXPECT_EQ(r.points.steiner, m.points.steiner);
      else
        EXPECT_TRUE(r.points.steiner.empty());
      for (const auto& name : dir.entries()) EXPECT_EQ(name.find(".tmp."), std::string::npos) << name;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Formats, MeshRoundTrip, ::testing::Values(".vtu", ".node", ".ele", ".msh", ".mesh"),
                         [](const auto& info) { return info.param.substr(1); });

TEST(MeshRoundTrip, TetsFileIsCanonical) {
  TempDir dir;
  mt::MeshData m = cube_mesh(false, false);
  mt::write_mesh(dir / "m.tets", m);
  std::string text = slurp(dir / "m.tets");
  EXPECT_EQ(text, mt::canonical_tets_text(m.tets));
  // The cube's five tetrahedra, sorted by hand.
  EXPECT_EQ(text, "0 1 2 4\n1 2 3 7\n1 2 4 7\n1 4 5 7\n2 4 6 7\n");
  EXPECT_EQ(mt::read_tets(dir / "m.tets", 8), mt::canonical_tets(m.tets));
  EXPECT_TRUE(input_error([&] { mt::read_tets(dir / "m.tets", 7); }, 2, "vertex index 7 out of range"));
}

TEST(MeshRoundTrip, VtuHas17DigitFloat64Points) {
  TempDir dir;
  mt::write_mesh(dir / "m.vtu", cube_mesh(true, true));
  std::string text = slurp(dir / "m.vtu");
  EXPECT_NE(text.find("type=\"Float64\""), std::string::npos);
  EXPECT_NE(text.find("Name=\"label\""), std::string::npos);
  EXPECT_NE(text.find("type=\"UInt8\" Name=\"steiner\""), std::string::npos);
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.17g", 0.1 + 1 / 3.0);
  EXPECT_NE(text.find(buf), std::string::npos) << buf;
}

TEST(MeshRoundTrip, GmshNodeTagsAndOtherElementsTolerated) {
  // Sparse node tags, a triangle block to skip, a $PhysicalNames section, parametric flag off.
  std::string msh =
      "$MeshFormat\n4.1 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 5 \"tooth\"\n$EndPhysicalNames\n"
      "$Entities\n0 0 1 1\n1 0 0 0 1 1 1 0 0\n2 0 0 0 1 1 1 1 5 0\n$EndEntities\n"
      "$Nodes\n2 4 10 1000\n3 2 0 3\n10\n20\n30\n0 0 0\n1 0 0\n0 1 0\n2 1 0 1\n1000\n0 0 1\n$EndNodes\n"
      "$Elements\n2 2 1 2\n2 1 2 1\n1 10 20 30\n3 2 4 1\n2 1000 30 20 10\n$EndElements\n";
  mt::MeshData m = mesh("msh", msh);
  ASSERT_EQ(m.points.size(), 4u);
  EXPECT_EQ(m.points[3][2], 1.0);
  ASSERT_EQ(m.tets.size(), 1u);
  EXPECT_EQ(m.tets[0], (mt::Tet{3, 2, 1, 0}));
  EXPECT_EQ(m.labels, std::vector<int>{5});
}

TEST(MeshRoundTrip, MeditSkipsOtherSections) {
  std::string text =
      "MeshVersionFormatted 1\n# comment\nDimension\n3\nVertices\n4\n0 0 0 1\n1 0 0 1\n0 1 0 0\n0 0 1 0\n"
      "Triangles\n1\n1 2 3 0\nCorners\n2 1 2\nTetrahedra\n1\n1 2 3 4 0\nEnd\n";
  mt::MeshData m = mesh("mesh", text);
  EXPECT_EQ(m.points.size(), 4u);
  EXPECT_EQ(m.tets, (std::vector<mt::Tet>{{0, 1, 2, 3}}));
  EXPECT_TRUE(m.labels.empty());  // all references 0
}

TEST(MeshRoundTrip, TetgenOneBasedAndTenNode) {
  std::string node = "# one-based\n4 3 1 1\n1 0 0 0 9 1\n2 1 0 0 9 1\n3 0 1 0 9 1\n4 0 0 1 9 1\n";
  std::string ele = "1 10 1\n1 4 3 2 1 1 1 1 1 1 1 2.0\n";
  mt::MeshData m = mt::read_tetgen_from_buffers("a.node", node, "a.ele", ele);
  EXPECT_EQ(m.points.xyz, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}));
  EXPECT_EQ(m.tets, (std::vector<mt::Tet>{{3, 2, 1, 0}}));
  EXPECT_EQ(m.labels, std::vector<int>{2});
}

// ---- atomic writes ---------------------------------------------------------------------------

TEST(AtomicWrite, ThrowingBodyLeavesNothing) {
  TempDir dir;
  EXPECT_THROW(mt::write_atomically(dir / "x.tets",
                                    [](std::ostream& os) {
                                      os << "partial\n";
                                      throw std::runtime_error("boom");
                                    }),
               std::runtime_error);
  EXPECT_TRUE(dir.entries().empty());
  // An existing file is untouched by a failed rewrite.
  spit(dir / "x.tets", "old\n");
  EXPECT_THROW(mt::write_atomically(dir / "x.tets", [](std::ostream&) { throw std::runtime_error("boom"); }),
               std::runtime_error);
  EXPECT_EQ(slurp(dir / "x.tets"), "old\n");
  EXPECT_EQ(dir.entries(), std::vector<std::string>{"x.tets"});
}

TEST(AtomicWrite, CompanionFilesAllOrNothing) {
  TempDir dir;
  EXPECT_THROW(
      mt::write_files_atomically({{dir / "a.node", [](std::ostream& os) { os << "1\n"; }},
                                  {dir / "a.ele", [](std::ostream&) { throw std::runtime_error("boom"); }}}),
      std::runtime_error);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(AtomicWrite, UnwritableTargetIsAnInputError) {
  TempDir dir;
  EXPECT_TRUE(input_error([&] { mt::write_mesh(dir / "missing" / "m.vtu", cube_mesh(false, false)); }, 0,
                          "cannot open for writing"));
  EXPECT_TRUE(
      input_error([&] { mt::write_mesh(dir / "m.stl", cube_mesh(false, false)); }, 0, "unknown mesh format"));
  EXPECT_TRUE(dir.entries().empty());
}

TEST(AtomicWrite, InconsistentMeshRejectedBeforeWriting) {
  TempDir dir;
  mt::MeshData m = cube_mesh(false, false);
  m.tets.push_back({0, 1, 2, 8});
  EXPECT_THROW(mt::write_mesh(dir / "m.vtu", m), std::invalid_argument);
  EXPECT_TRUE(dir.entries().empty());
}

TEST(Extensions, MeshExtensions) {
  for (const char* e : {"a.tets", "a.vtu", "a.node", "a.ele", "a.msh", "a.mesh", "a.VTU"})
    EXPECT_TRUE(mt::is_mesh_extension(e)) << e;
  for (const char* e : {"a.xyz", "a.ply", "a", "a.off"}) EXPECT_FALSE(mt::is_mesh_extension(e)) << e;
}

// ---- malformed input: every case names the file and the right line ----------------------------

TEST(Malformed, EmptyFiles) {
  for (const char* f : {"xyz", "node", "off", "ply"})
    EXPECT_TRUE(input_error([&] { points(f, ""); }, 1, "empty file")) << f;
  for (const char* f : {"vtu", "msh", "mesh"})
    EXPECT_TRUE(input_error([&] { mesh(f, ""); }, 1, "empty file")) << f;
  EXPECT_TRUE(input_error([&] { mt::read_tets_from_buffer("t.tets", ""); }, 1, "empty file"));
  EXPECT_TRUE(input_error([&] { mt::read_tetgen_from_buffers("a.node", "1 3 0 0\n0 0 0 0\n", "a.ele", ""); },
                          1, "empty file"));
  EXPECT_TRUE(input_error([&] { points("xyz", "# only a comment\n\n"); }, 2, "no points"));
  TempDir dir;
  EXPECT_TRUE(input_error([&] { mt::read_points(dir / "absent.xyz"); }, 0, "cannot open"));
}

TEST(Malformed, Xyz) {
  EXPECT_TRUE(input_error([&] { points("xyz", "0 0 0\n1 2 x\n"); }, 2, "cannot parse 'x'"));
  EXPECT_TRUE(
      input_error([&] { points("xyz", "0 0 0\n\n# c\n1 2\n3 4 5\n"); }, 4, "line ends early: expected z"));
  EXPECT_TRUE(input_error([&] { points("xyz", "0 0 0\n1 2"); }, 2, "unexpected end of file: expected z"));
  EXPECT_TRUE(input_error([&] { points("xyz", "0 0 0\n1 nan 2\n"); }, 2, "non-finite coordinate"));
  EXPECT_TRUE(input_error([&] { points("xyz", "0 0 0\n\n1 2 -inf\n"); }, 3, "non-finite coordinate"));
  EXPECT_TRUE(input_error([&] { points("xyz", "1e999 0 0\n"); }, 1, "cannot parse"));
  EXPECT_TRUE(input_error([&] { points("xyz", "1.0.0 0 0\n"); }, 1, "cannot parse"));
  // Extra columns, comments after values and CRLF are fine.
  EXPECT_EQ(points("xyz", "1 2 3 4 5\r\n+4 5e0 -6 # c\r\n").xyz, (std::vector<double>{1, 2, 3, 4, 5, -6}));
}

TEST(Malformed, Node) {
  EXPECT_TRUE(input_error([&] { points("node", "3 3 0 0\n0 0 0 0\n1 1 0 0\n"); }, 3,
                          "unexpected end of file: expected index of point 2 of 3"));
  EXPECT_TRUE(input_error([&] { points("node", "2 2 0 0\n0 0 0\n1 1 0\n"); }, 1, "dimension 2"));
  EXPECT_TRUE(input_error([&] { points("node", "2 3 0 0\n0 0 0 0\n2 1 0 0\n"); }, 3, "out of sequence"));
  EXPECT_TRUE(input_error([&] { points("node", "2 3 0 0\n5 0 0 0\n"); }, 2, "must be 0 or 1"));
  EXPECT_TRUE(input_error([&] { points("node", "2 3 0 0\n0 0 0 0\n1 1 inf 0\n"); }, 3, "non-finite"));
  EXPECT_TRUE(input_error([&] { points("node", "0 3 0 0\n"); }, 1, "no points"));
  EXPECT_TRUE(input_error([&] { points("node", "-2 3 0 0\n"); }, 1, "negative"));
  EXPECT_TRUE(input_error([&] { points("node", "two 3 0 0\n"); }, 1, "cannot parse 'two'"));
  // A huge count in the header must fail cleanly, not allocate.
  EXPECT_TRUE(
      input_error([&] { points("node", "4000000000 3 0 0\n0 0 0 0\n"); }, 2, "unexpected end of file"));
}

TEST(Malformed, Ele) {
  const std::string node = "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n";
  auto ele = [&](const std::string& text) { mt::read_tetgen_from_buffers("a.node", node, "a.ele", text); };
  EXPECT_TRUE(input_error([&] { ele("2 4 0\n0 0 1 2 3\n"); }, 2,
                          "unexpected end of file: expected index of tetrahedron 1 of 2"));
  EXPECT_TRUE(input_error([&] { ele("1 4 0\n0 0 1 2 4\n"); }, 2, "vertex index 4 out of range"));
  EXPECT_TRUE(input_error([&] { ele("1 4 0\n0 0 1 2\n"); }, 2, "line ends early"));
  EXPECT_TRUE(input_error([&] { ele("1 5 0\n0 0 1 2 3 3\n"); }, 1, "must be 4 or 10"));
  EXPECT_TRUE(input_error([&] { ele("1 4 1\n0 0 1 2 3 1.5\n"); }, 2, "not an integer"));
}

TEST(Malformed, TetgenCompanionMissing) {
  TempDir dir;
  spit(dir / "a.node", "4 3 0 0\n0 0 0 0\n1 1 0 0\n2 0 1 0\n3 0 0 1\n");
  EXPECT_TRUE(input_error([&] { mt::read_mesh(dir / "a.node"); }, 0, "cannot open"));
  spit(dir / "a.ele", "1 4 0\n0 0 1 2 3\n");
  EXPECT_EQ(mt::read_mesh(dir / "a.node").tets, (std::vector<mt::Tet>{{0, 1, 2, 3}}));
  EXPECT_EQ(mt::read_mesh(dir / "a.ele").points.size(), 4u);
  EXPECT_TRUE(input_error([&] { mt::read_mesh(dir / "a.tets"); }, 0, "holds no points"));
}

TEST(Malformed, Off) {
  EXPECT_TRUE(input_error([&] { points("off", "PLY\n"); }, 1, "not an OFF file"));
  EXPECT_TRUE(input_error([&] { points("off", "OFF\n3 0 0\n0 0 0\n1 1 1\n"); }, 4, "unexpected end of file"));
  // A missing edge count shifts the numbers: the first vertex line comes up short.
  EXPECT_TRUE(input_error([&] { points("off", "OFF\n2 0\n0 0 0\n1 1 1\n"); }, 3, "line ends early"));
  EXPECT_TRUE(input_error([&] { points("off", "OFF\n1 0 0\n0 nan 0\n"); }, 3, "non-finite"));
  EXPECT_TRUE(input_error([&] { points("off", "4OFF\n1 0 0\n0 0 0 1\n"); }, 1, "not supported"));
}

TEST(Malformed, Ply) {
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty float x\nproperty float y\nproperty float z\n";
  EXPECT_TRUE(input_error([&] { points("ply", "plx\n"); }, 1, "not a PLY file"));
  EXPECT_TRUE(input_error([&] { points("ply", head); }, 6, "without end_header"));
  EXPECT_TRUE(
      input_error([&] { points("ply", head + "end_header\n0 0 0\n1 1\n"); }, 9, "unexpected end of file"));
  EXPECT_TRUE(
      input_error([&] { points("ply", head + "end_header\n0 0 0\n1 q 1\n"); }, 9, "cannot parse 'q'"));
  EXPECT_TRUE(input_error([&] { points("ply", head + "end_header\n0 0 0\n1 nan 1\n"); }, 9, "non-finite"));
  EXPECT_TRUE(input_error(
      [&] {
        points(
            "ply",
            "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\nend_header\n1 2\n");
      },
      3, "no property z"));
  EXPECT_TRUE(
      input_error([&] { points("ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flot x\n"); }, 4,
                  "unknown property type"));
  EXPECT_TRUE(
      input_error([&] { points("ply", "ply\nformat binary_middle_endian 1.0\n"); }, 2, "unknown PLY format"));
  EXPECT_TRUE(input_error(
      [&] {
        points("ply",
               "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int v\nend_header\n3 1 2 3\n");
      },
      5, "no vertex element"));
  // Faces in ASCII are checked too: a list shorter than its length.
  EXPECT_TRUE(input_error(
      [&] {
        points("ply", head + "element face 1\nproperty list uchar int v\nend_header\n0 0 0\n1 1 1\n3 0 1\n");
      },
      12, "unexpected end of file"));
  // An element without properties but with a huge count holds no data: read at once, not looped over.
  EXPECT_EQ(
      points("ply",
             "ply\nformat ascii 1.0\nelement empty 4000000000000000000\nelement vertex 1\nproperty double x\n"
             "property double y\nproperty double z\nend_header\n1 2 3\n")
          .xyz,
      (std::vector<double>{1, 2, 3}));
  // Binary: an element count far beyond the file size fails without allocating.
  EXPECT_TRUE(input_error(
      [&] {
        points("ply",
               "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty double x\n"
               "property double y\nproperty double z\nend_header\n12345678");
      },
      3, "binary data ends early"));
}

TEST(Malformed, Vtu) {
  TempDir dir;
  mt::write_mesh(dir / "m.vtu", cube_mesh(true, true));
  const std::string good = slurp(dir / "m.vtu");
  // Line of the n-th occurrence of `needle`, counted independently of the reader.
  auto line_of = [&](const std::string& text, const std::string& needle) {
    auto pos = text.find(needle);
    return static_cast<std::size_t>(
        std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n') + 1);
  };
  // Replaces the first `from` and returns the text with the line of the replacement.
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string t = good;
    auto pos = t.find(from);
    EXPECT_NE(pos, std::string::npos) << from;
    t.replace(pos, from.size(), to);
    auto line = static_cast<std::size_t>(
        std::count(t.begin(), t.begin() + static_cast<std::ptrdiff_t>(pos), '\n') + 1);
    return std::make_pair(t, line);
  };
  auto [bad_type, type_line] = replaced("10\n10\n", "10\n12\n");
  EXPECT_TRUE(input_error([&] { mesh("vtu", bad_type); }, type_line + 1, "VTK cell type 12"));
  auto [bad_index, index_line] = replaced("1 2 4 7\n", "1 2 4 8\n");
  EXPECT_TRUE(input_error([&] { mesh("vtu", bad_index); }, index_line, "vertex index 8 out of range"));
  auto [bad_point, point_line] = replaced("0.10000000000000001", "0.1e");
  EXPECT_TRUE(input_error([&] { mesh("vtu", bad_point); }, point_line, "cannot parse '0.1e'"));
  auto [nan_point, nan_line] = replaced("0.10000000000000001", "nan");
  EXPECT_TRUE(input_error([&] { mesh("vtu", nan_point); }, nan_line, "non-finite"));
  {
    mt::write_mesh(dir / "plain.vtu", cube_mesh(false, false));
    std::string fewer = slurp(dir / "plain.vtu");
    fewer.replace(fewer.find("NumberOfPoints=\"8\""), 18, "NumberOfPoints=\"9\"");
    EXPECT_TRUE(input_error([&] { mesh("vtu", fewer); },
                            line_of(fewer, "\n        </DataArray>\n      </Points>") + 1,
                            "ends after 24 values, expected 27"));
  }
  // format="binary" is read since binary .vtu is supported: ASCII text there is bad base64, named at
  // the line of its first non-base64 character (the line after the tag).
  auto [binary, binary_line] =
      replaced("NumberOfComponents=\"3\" format=\"ascii\"", "NumberOfComponents=\"3\" format=\"binary\"");
  EXPECT_TRUE(input_error([&] { mesh("vtu", binary); }, binary_line + 1, "'.' is not a base64 character"));
  auto [lz4, lz4_line] =
      replaced("header_type=\"UInt64\"", "header_type=\"UInt64\" compressor=\"vtkLZ4DataCompressor\"");
  EXPECT_TRUE(input_error([&] { mesh("vtu", lz4); }, lz4_line, "only vtkZLibDataCompressor"));
  std::string truncated = good.substr(0, good.find("</DataArray>\n      </Cells>") - 3);
  EXPECT_TRUE(input_error([&] { mesh("vtu", truncated); }, line_of(truncated, "Name=\"types\""),
                          "without </DataArray>"));
  auto line_of_last = [](const std::string& text, const std::string& needle) {
    auto pos = text.rfind(needle);
    return static_cast<std::size_t>(
        std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n') + 1);
  };
  auto [twice, twice_line] = replaced("      <Cells>\n",
                                      "      <Cells>\n        <DataArray type=\"UInt8\" Name=\"types\" "
                                      "format=\"ascii\">\n10 10 10 10 10\n        </DataArray>\n");
  EXPECT_TRUE(input_error([&] { mesh("vtu", twice); }, line_of_last(twice, "Name=\"types\""),
                          "'types' appears twice"));
  EXPECT_TRUE(input_error([&] { mesh("vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\">\n"); }, 2,
                          "PolyData"));
  EXPECT_TRUE(input_error([&] { mesh("vtu", "hello\n"); }, 1, "not a VTK XML file"));
}

TEST(Malformed, Msh) {
  TempDir dir;
  mt::write_mesh(dir / "m.msh", cube_mesh(false, false));
  const std::string good = slurp(dir / "m.msh");
  auto line_of = [&](const std::string& text, const std::string& needle) {
    auto pos = text.find(needle);
    return static_cast<std::size_t>(
        std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(pos), '\n') + 1);
  };
  // MSH 2.2 is read since molar check supports it; other versions are refused by name.
  EXPECT_TRUE(
      input_error([&] { mesh("msh", "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n"); }, 3, "no $Nodes section"));
  EXPECT_TRUE(input_error([&] { mesh("msh", "$MeshFormat\n3.0 0 8\n$EndMeshFormat\n"); }, 2,
                          "version '3.0' is not supported (2.2 and 4.1"));
  EXPECT_TRUE(input_error([&] { mesh("msh", "$MeshFormat\n4.1 1 8\n$EndMeshFormat\n"); }, 2, "binary MSH"));
  EXPECT_TRUE(input_error([&] { mesh("msh", "$Nodes\n"); }, 1, "expected $MeshFormat first"));
  std::string unknown = good;
  unknown.replace(unknown.find("\n5 7 3 5 8\n"), 11, "\n5 7 3 5 99\n");
  EXPECT_TRUE(
      input_error([&] { mesh("msh", unknown); }, line_of(unknown, "5 7 3 5 99"), "unknown node tag 99"));
  std::string cut = good.substr(0, good.find("$EndElements") - 6);
  EXPECT_TRUE(input_error([&] { mesh("msh", cut); },
                          static_cast<std::size_t>(std::count(cut.begin(), cut.end(), '\n') + 1),
                          "unexpected end of file"));
  std::string count = good;
  count.replace(count.find("$Nodes\n1 8 1 8"), 14, "$Nodes\n1 9 1 9");
  EXPECT_TRUE(input_error([&] { mesh("msh", count); }, line_of(count, "$EndNodes") - 1, "declares 9 nodes"));
  std::string nan = good;
  nan.replace(nan.find("\n0.1 -0.7 0.001\n"), 16, "\n0.1 -nan 0.001\n");
  EXPECT_TRUE(input_error([&] { mesh("msh", nan); }, line_of(nan, "0.1 -nan"), "non-finite"));
}

TEST(Malformed, Medit) {
  const std::string head =
      "MeshVersionFormatted 2\nDimension 3\nVertices\n4\n0 0 0 0\n1 0 0 0\n0 1 0 0\n0 0 1 0\n";
  EXPECT_TRUE(input_error([&] { mesh("mesh", head + "Tetrahedra\n1\n1 2 3 5 0\nEnd\n"); }, 11,
                          "vertex index 5 out of range"));
  EXPECT_TRUE(input_error([&] { mesh("mesh", head + "Tetrahedra\n1\n0 1 2 3 0\nEnd\n"); }, 11,
                          "vertex index 0 out of range"));
  EXPECT_TRUE(
      input_error([&] { mesh("mesh", head + "Tetrahedra\n2\n1 2 3 4 0\n"); }, 11, "unexpected end of file"));
  EXPECT_TRUE(input_error([&] { mesh("mesh", "MeshVersionFormatted 2\nDimension 2\n"); }, 2, "dimension 2"));
  EXPECT_TRUE(
      input_error([&] { mesh("mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n0 inf 0 0\n"); }, 5,
                  "non-finite"));
  EXPECT_TRUE(
      input_error([&] { mesh("mesh", head + "Bananas\n1\n"); }, 9, "unknown Medit keyword 'Bananas'"));
  EXPECT_TRUE(input_error([&] { mesh("mesh", "Vertices\n"); }, 1, "not a Medit file"));
}

TEST(Malformed, Tets) {
  EXPECT_TRUE(
      input_error([&] { mt::read_tets_from_buffer("t.tets", "0 1 2 3\n0 1 2\n"); }, 2, "line ends early"));
  EXPECT_TRUE(
      input_error([&] { mt::read_tets_from_buffer("t.tets", "0 1 2 3\n0 1 2 3 4\n"); }, 2, "more than 4"));
  EXPECT_TRUE(
      input_error([&] { mt::read_tets_from_buffer("t.tets", "0 1 2 3\n\n0 1 -2 3\n"); }, 3, "out of range"));
  EXPECT_TRUE(
      input_error([&] { mt::read_tets_from_buffer("t.tets", "0 1 2 3\n0 1 2 x\n"); }, 2, "cannot parse 'x'"));
  EXPECT_TRUE(input_error([&] { mt::read_tets_from_buffer("t.tets", "0 1 2 3\n0 1 2 4\n", 4); }, 2,
                          "out of range (4 points)"));
  EXPECT_EQ(mt::read_tets_from_buffer("t.tets", "3 1 2 0\n", 4), (std::vector<mt::Tet>{{3, 1, 2, 0}}));
}

TEST(Malformed, GarbageNeverCrashes) {
  // Random bytes and random truncations of valid files: every reader either succeeds or throws an
  // InputError (a cheap stand-in for the fuzzer).
  TempDir dir;
  mt::MeshData m = cube_mesh(true, true);
  std::map<std::string, std::string> valid;
  for (const char* e : {".vtu", ".msh", ".mesh", ".node"}) {
    mt::write_mesh(dir / (std::string("m") + e), m);
    valid[e] = slurp(dir / (std::string("m") + e));
  }
  valid[".ply"] = binary_ply(false, m.points);
  valid[".xyz"] = "1 2 3\n4 5 6\n";
  valid[".off"] = "OFF\n1 0 0\n1 2 3\n";
  std::mt19937 rng(11);
  int errors = 0;
  for (const auto& [ext, text] : valid) {
    for (int trial = 0; trial < 300; ++trial) {
      std::string t = text;
      if (trial % 3 == 0)
        t.resize(rng() % (t.size() + 1));
      else
        for (int k = 0; k < 1 + trial % 5; ++k) t[rng() % t.size()] = static_cast<char>(rng() % 256);
      try {
        if (ext == ".vtu" || ext == ".msh" || ext == ".mesh")
          mesh(ext.substr(1), t);
        else
          points(ext.substr(1), t);
      } catch (const mt::InputError&) {
        ++errors;
      }
    }
  }
  EXPECT_GT(errors, 0);
}
