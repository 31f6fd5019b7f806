/// Per-point attributes (labels, Steiner flags) through every reader and writer, and the inputs
/// users have that the readers refused: a count line in .xyz, a UTF-8 byte order mark, decimals
/// below the smallest subnormal, Gmsh MSH 2.2. Each test names the wrong behaviour it catches.
#include <gtest/gtest.h>
#include <unistd.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "molar/io/io.hpp"
#include "temp_dir.hpp"

namespace io = molar::io;
namespace fs = std::filesystem;

namespace {

io::PointSet points(const std::string& fmt, const std::string& text, io::ReadReport* report = nullptr) {
  return io::read_points_from_buffer("in." + fmt, text, fmt, report);
}
io::MeshData mesh(const std::string& fmt, const std::string& text) {
  return io::read_mesh_from_buffer("in." + fmt, text, fmt);
}

/// The message of the InputError `f` throws, "" when it throws none.
template <class F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const io::InputError& e) {
    return e.what();
  }
  return "";
}

using Dir = molar::test_support::TempDir;

TEST(XyzCountLine, FirstLineWithOneIntegerIsTheCount) {
  // CGAL's XYZ files may start with the point count: read as a point line it was "line ends early".
  io::PointSet p = points("xyz", "3\n0 0 0\n1 0 0\n0 1 0\n");
  EXPECT_EQ(p.xyz, (std::vector<double>{0, 0, 0, 1, 0, 0, 0, 1, 0}));
  EXPECT_TRUE(p.labels.empty());
  EXPECT_EQ(points("xyz", "# header\n2\n0 0 0\n1 0 0\n").size(), 2u);
  const std::string m = error_of([] { points("xyz", "4\n0 0 0\n1 0 0\n0 1 0\n"); });
  EXPECT_EQ(m, "in.xyz:1: the first line declares 4 points, the file has 3");
}

TEST(XyzLabels, FourthColumnIsAnIntegerLabel) {
  // read_points dropped the 4th column: labelled points lost their labels.
  io::PointSet p = points("xyz", "0 0 0 7\n1 0 0 -2\n# c\n0 1 0 7\n");
  EXPECT_EQ(p.size(), 3u);
  EXPECT_EQ(p.labels, (std::vector<std::int32_t>{7, -2, 7}));
  // With 5 or more columns nothing after z is a label (normals, the tooth's six columns).
  io::PointSet q = points("xyz", "0 0 0 1 2 3\n1 0 0 4 5 6\n");
  EXPECT_TRUE(q.labels.empty());
  // A 4th column that is not an integer is an error naming the line, as is a line with other columns.
  EXPECT_NE(error_of([] {
              points("xyz", "0 0 0 1\n1 0 0 0.5\n");
            }).find("in.xyz:2: cannot parse '0.5' as an integer"),
            std::string::npos);
  EXPECT_NE(
      error_of([] { points("xyz", "0 0 0 1\n1 0 0\n"); }).find("in.xyz:2: line ends early: expected label"),
      std::string::npos);
  EXPECT_NE(error_of([] {
              points("xyz", "0 0 0 1\n1 0 0 2 3\n");
            }).find("in.xyz:2: point 1 has more than 4 columns"),
            std::string::npos);
  EXPECT_NE(error_of([] { points("xyz", "0 0 0 3000000000\n"); }).find("outside 32-bit range"),
            std::string::npos);
}

TEST(ByteOrderMark, SkippedAtTheStartOfEveryTextFormat) {
  // A BOM made the first token unparsable ("cannot parse '\xEF...'") in every reader.
  const std::string bom = "\xEF\xBB\xBF";
  EXPECT_EQ(points("xyz", bom + "1 2 3\n").xyz, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(points("off", bom + "OFF\n1 0 0\n1 2 3\n").xyz, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(points("node", bom + "1 3 0 0\n0 1 2 3\n").xyz, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(
      points("ply", bom + "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                          "property float z\nend_header\n1 2 3\n")
          .xyz,
      (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(mesh("mesh", bom + "MeshVersionFormatted 2\nDimension 3\nVertices\n0\nEnd\n").points.size(), 0u);
  // Only at the start: elsewhere it is still a bad token, on its line.
  EXPECT_NE(error_of([&] { points("xyz", "1 2 3\n" + bom + "4 5 6\n"); }).find("in.xyz:2: cannot parse"),
            std::string::npos);
}

TEST(Underflow, BelowTheSmallestSubnormalReadsAsZeroAndIsCounted) {
  // 1e-330 was "cannot parse" (std::from_chars reports out of range), although iostream and CGAL
  // read it as 0: now 0 of the same sign, counted, and the first one named.
  io::ReadReport report;
  io::PointSet p =
      points("xyz", "1 2 3\n1e-330 -1e-330 4.9e-324\n0.0000000000000000000001e-320 1e-310 0\n", &report);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(std::bit_cast<std::uint64_t>(p.xyz[3]), std::bit_cast<std::uint64_t>(0.0));
  EXPECT_EQ(std::bit_cast<std::uint64_t>(p.xyz[4]), std::bit_cast<std::uint64_t>(-0.0));
  EXPECT_EQ(p.xyz[5], std::numeric_limits<double>::denorm_min());  // subnormals are kept exactly
  EXPECT_EQ(p.xyz[6], 0.0);
  EXPECT_EQ(p.xyz[7], 1e-310);
  EXPECT_EQ(report.underflows, 3u);
  EXPECT_EQ(report.first_underflow, "in.xyz:2: '1e-330'");
  ASSERT_EQ(report.warnings().size(), 1u);
  EXPECT_NE(report.warnings()[0].find("3 numbers below the smallest subnormal double read as 0"),
            std::string::npos);
  // Without a report the reading is the same.
  EXPECT_EQ(points("xyz", "1e-330 0 0\n").xyz[0], 0.0);
  // The same in mesh formats (a Medit vertex here).
  io::ReadReport mesh_report;
  io::read_mesh_from_buffer("m.mesh", "MeshVersionFormatted 2\nDimension 3\nVertices\n1\n1e-400 0 0 0\nEnd\n",
                            "mesh", &mesh_report);
  EXPECT_EQ(mesh_report.underflows, 1u);
  // Above the largest double stays an error that says so.
  EXPECT_NE(error_of([] { points("xyz", "1e309 0 0\n"); }).find("beyond the largest double"),
            std::string::npos);
  EXPECT_NE(error_of([] { points("xyz", "-923456789e300 0 0\n"); }).find("beyond the largest double"),
            std::string::npos);
  EXPECT_TRUE(report.warnings().size() == 1 && io::ReadReport{}.warnings().empty());
}

TEST(NodeAttributes, MolarCommentNamesThem) {
  // TetGen attributes were skipped: labels and Steiner flags written to .node were lost.
  io::PointSet p =
      points("node", "2 3 2 0\n# molar point attributes: label steiner\n0 0 0 0 5 0\n1 1 0 0 -1 1\n");
  EXPECT_EQ(p.labels, (std::vector<std::int32_t>{5, -1}));
  EXPECT_EQ(p.steiner, (std::vector<std::uint8_t>{0, 1}));
  io::PointSet s = points("node", "2 3 1 0\n# molar point attributes: steiner\n0 0 0 0 1\n1 1 0 0 0\n");
  EXPECT_TRUE(s.labels.empty());
  EXPECT_EQ(s.steiner, (std::vector<std::uint8_t>{1, 0}));
  EXPECT_NE(error_of([] {
              points("node", "1 3 1 0\n# molar point attributes: label\n0 0 0 0 2.5\n");
            }).find("in.node:3: label 2.500000 of point 0 is not a 32-bit integer"),
            std::string::npos);
  EXPECT_NE(error_of([] {
              points("node", "1 3 1 0\n# molar point attributes: label steiner\n0 0 0 0 2\n");
            }).find("names 2 attributes, the header declares 1"),
            std::string::npos);
}

TEST(NodeAttributes, OtherTetgenFiles) {
  // Without the comment: an integer first attribute is the label, a real one is ignored, and the
  // boundary marker is the label when no attribute is.
  EXPECT_EQ(points("node", "2 3 1 0\n0 0 0 0 3\n1 1 0 0 4\n").labels, (std::vector<std::int32_t>{3, 4}));
  EXPECT_TRUE(points("node", "2 3 1 0\n0 0 0 0 3\n1 1 0 0 0.25\n").labels.empty());
  EXPECT_EQ(points("node", "2 3 1 1\n0 0 0 0 0.5 1\n1 1 0 0 0.25 0\n").labels,
            (std::vector<std::int32_t>{1, 0}));
  EXPECT_EQ(points("node", "2 3 0 1\n1 0 0 0 -7\n2 1 0 0 2\n").labels, (std::vector<std::int32_t>{-7, 2}));
  EXPECT_NE(
      error_of([] { points("node", "1 3 0 2\n0 0 0 0\n"); }).find("boundary marker flag must be 0 or 1"),
      std::string::npos);
}

TEST(PlyAttributes, LabelAndSteinerVertexProperties) {
  // PLY vertex properties other than x, y, z were skipped.
  const std::string header =
      "ply\nformat ascii 1.0\nelement vertex 2\nproperty double x\nproperty double y\nproperty double z\n"
      "property int label\nproperty uchar steiner\nend_header\n";
  io::PointSet p = points("ply", header + "0 0 0 4 0\n1 0 0 -9 1\n");
  EXPECT_EQ(p.labels, (std::vector<std::int32_t>{4, -9}));
  EXPECT_EQ(p.steiner, (std::vector<std::uint8_t>{0, 1}));
  EXPECT_NE(error_of([&] {
              points("ply", header + "0 0 0 4 0\n1 0 0 -9 2\n");
            }).find("in.ply:11: vertex 1: steiner flag 2"),
            std::string::npos);
  // Binary little endian: x y z as float, label as int, steiner as uchar.
  std::string bin =
      "ply\nformat binary_little_endian 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
      "property float z\nproperty int label\nproperty uchar steiner\nend_header\n";
  const float xyz[3] = {1, 2, 3};
  const std::int32_t label = 77;
  bin.append(reinterpret_cast<const char*>(xyz), sizeof xyz);
  bin.append(reinterpret_cast<const char*>(&label), sizeof label);
  bin.push_back('\1');
  io::PointSet b = points("ply", bin);
  EXPECT_EQ(b.xyz, (std::vector<double>{1, 2, 3}));
  EXPECT_EQ(b.labels, (std::vector<std::int32_t>{77}));
  EXPECT_EQ(b.steiner, (std::vector<std::uint8_t>{1}));
}

/// A labelled, Steiner-flagged mesh of the unit cube.
io::MeshData flagged_cube() {
  io::MeshData m;
  for (int i = 0; i < 8; ++i) m.points.push_back(i & 1, (i >> 1) & 1, (i >> 2) & 1);
  m.tets = {{1, 2, 4, 7}, {0, 1, 2, 4}, {3, 2, 1, 7}, {5, 1, 4, 7}, {6, 4, 2, 7}};
  m.points.labels = {1, 2, 3, 1, 2, 3, -4, 100000};
  m.points.steiner = {0, 0, 0, 0, 0, 0, 1, 1};
  return m;
}

TEST(PointAttributesRoundTrip, EveryFormatThatCanCarryThem) {
  // Writers dropped point labels everywhere and Steiner flags outside .vtu.
  Dir dir;
  const io::MeshData m = flagged_cube();
  for (const char* ext : {".vtu", ".node", ".msh", ".mesh"}) {
    SCOPED_TRACE(ext);
    io::write_mesh(dir / (std::string("c") + ext), m);
    io::MeshData r = io::read_mesh(dir / (std::string("c") + ext));
    EXPECT_EQ(r.points.labels, m.points.labels);
    if (std::string(ext) == ".mesh") {
      EXPECT_TRUE(r.points.steiner.empty());  // Medit has one reference per vertex: the label
    } else {
      EXPECT_EQ(r.points.steiner, m.points.steiner);
    }
    // Only labels, only flags: each comes back alone.
    io::MeshData only_flags = m;
    only_flags.points.labels.clear();
    io::write_mesh(dir / (std::string("f") + ext), only_flags);
    io::MeshData f = io::read_mesh(dir / (std::string("f") + ext));
    EXPECT_TRUE(f.points.labels.empty());
    if (std::string(ext) != ".mesh") {
      EXPECT_EQ(f.points.steiner, m.points.steiner);
    }
  }
  // .xyz carries labels as its 4th column; the point reader of .node reads both.
  io::write_points(dir / "p.xyz", m.points);
  EXPECT_EQ(io::read_points(dir / "p.xyz").labels, m.points.labels);
  EXPECT_EQ(io::read_points(dir / "c.node").steiner, m.points.steiner);
  // A field of the wrong length is a programming error, not a file.
  io::PointSet bad = m.points;
  bad.labels.pop_back();
  EXPECT_THROW(io::write_points(dir / "bad.xyz", bad), std::invalid_argument);
}

TEST(Msh22, ReadsNodesTetrahedraPhysicalTagsAndNodeData) {
  // MSH 2.2 was refused ("only 4.1") although Gmsh and meshio still write it by default in places.
  const std::string text =
      "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$PhysicalNames\n1\n3 5 \"enamel\"\n$EndPhysicalNames\n"
      "$Nodes\n5\n10 0 0 0\n20 1 0 0\n30 0 1 0\n40 0 0 1\n50 1 1 1\n$EndNodes\n"
      "$Elements\n3\n1 2 2 0 1 10 20 30\n2 4 2 5 1 10 20 30 40\n3 4 2 6 1 20 50 30 40\n$EndElements\n"
      "$NodeData\n1\n\"label\"\n1\n0.0\n3\n0\n1\n5\n10 1\n20 2\n30 3\n40 4\n50 5\n$EndNodeData\n";
  io::MeshData m = mesh("msh", text);
  EXPECT_EQ(m.points.size(), 5u);
  EXPECT_EQ(m.tets, (std::vector<io::Tet>{{0, 1, 2, 3}, {1, 4, 2, 3}}));  // the triangle is skipped
  EXPECT_EQ(m.labels, (std::vector<int>{5, 6}));
  EXPECT_EQ(m.points.labels, (std::vector<std::int32_t>{1, 2, 3, 4, 5}));
  // Physical tags all 0 (meshio's default): no labels.
  EXPECT_TRUE(mesh("msh",
                   "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n4\n1 0 0 0\n2 1 0 0\n3 0 1 0\n4 0 0 1\n"
                   "$EndNodes\n$Elements\n1\n1 4 2 0 0 1 2 3 4\n$EndElements\n")
                  .labels.empty());
  EXPECT_NE(error_of([] {
              mesh("msh",
                   "$MeshFormat\n2.2 0 8\n$EndMeshFormat\n$Nodes\n1\n1 0 0 0\n$EndNodes\n$Elements\n1\n"
                   "1 4 2 0 0 1 2 3 9\n$EndElements\n");
            }).find("in.msh:10: element refers to unknown node tag 2"),
            std::string::npos);
}

}  // namespace
