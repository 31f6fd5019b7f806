/// Writers with teeth and readers of files other tools write.
///
/// Writers: every writer's output of a positively oriented mesh is read back by molar and by the
/// real reader of the format (meshio through Debian's /usr/bin/python3, TetGen, Gmsh), asserting
/// the exact vertex order of every tetrahedron (not sorted) and that each one is positively
/// oriented (det[b-a, c-a, d-a] > 0, the convention of VTK, Gmsh, TetGen and molar). The earlier
/// round trips sorted the tetrahedra, so a writer that swapped two vertices of every tetrahedron
/// passed them all.
///
/// Readers: .vtu files in every encoding VTK defines (inline binary, appended raw and base64, each
/// with and without vtkZLibDataCompressor, UInt32 and UInt64 headers, both byte orders), written by
/// meshio and by an encoder in Python independent of molar's decoder; MSH 2.2 written by meshio.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "molar/io/io.hpp"
#include "shell.hpp"
#include "temp_dir.hpp"

namespace io = molar::io;
namespace fs = std::filesystem;

namespace {

using molar::test_support::CommandResult;
using molar::test_support::quote;
CommandResult run(const std::string& command) { return molar::test_support::run_shell(command); }

bool have_meshio() { return run("/usr/bin/python3 -c 'import meshio'").status == 0; }

using Dir = molar::test_support::TempDir;

/// A box [0,3]x[0,2]x[0,1] shifted by halves (exact doubles, so determinants computed in double
/// are exact), in 5 tetrahedra, each positively oriented and listed in a non-canonical vertex order.
io::MeshData oriented_box() {
  io::MeshData m;
  for (int i = 0; i < 8; ++i)
    m.points.push_back(0.5 + 3 * (i & 1), -1.5 + 2 * ((i >> 1) & 1), 0.25 + ((i >> 2) & 1));
  m.tets = {{2, 4, 1, 7}, {1, 0, 4, 2}, {2, 3, 7, 1}, {4, 7, 5, 1}, {2, 6, 4, 7}};
  m.labels = {3, 1, 1, 2, 1};
  m.points.labels = {0, 0, 1, 1, 0, 0, 1, 1};
  m.points.steiner = {0, 0, 0, 0, 0, 0, 0, 1};
  return m;
}

double volume6(const io::PointSet& p, const io::Tet& t) {
  const double* a = p[t[0]];
  double u[3], v[3], w[3];
  for (int k = 0; k < 3; ++k) {
    u[k] = p[t[1]][k] - a[k];
    v[k] = p[t[2]][k] - a[k];
    w[k] = p[t[3]][k] - a[k];
  }
  return u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) +
         u[2] * (v[0] * w[1] - v[1] * w[0]);
}

TEST(OrientedBox, IsPositivelyOriented) {
  // The fixture itself: if it were not, the tests below would prove nothing.
  const io::MeshData m = oriented_box();
  for (const io::Tet& t : m.tets) EXPECT_GT(volume6(m.points, t), 0);
}

/// meshio's view of a file: tetrahedra in file order with their signed volumes (computed by numpy),
/// one "T a b c d vol" line each, and every point "P x y z" with repr precision.
const char* meshio_tets_script = R"(import sys, meshio, numpy as np
m = meshio.read(sys.argv[1])
for p in m.points: print("P", repr(float(p[0])), repr(float(p[1])), repr(float(p[2])))
for block in m.cells:
    if block.type != "tetra": continue
    for t in block.data:
        a, b, c, d = (m.points[i] for i in t)
        print("T", *[int(i) for i in t], repr(float(np.linalg.det(np.array([b - a, c - a, d - a])))))
for k, v in m.point_data.items():
    if np.asarray(v).ndim == 1: print("D", k, *[int(x) for x in v])
)";

struct MeshioTets {
  std::vector<double> xyz;
  std::vector<io::Tet> tets;
  std::vector<double> volumes;
  std::map<std::string, std::vector<int>> point_data;
};

MeshioTets meshio_tets(const fs::path& script, const fs::path& file, std::string& log) {
  CommandResult r = run("/usr/bin/python3 " + quote(script) + " " + quote(file));
  log = r.out;
  MeshioTets v;
  std::istringstream in(r.out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream ls(line);
    std::string kind;
    ls >> kind;
    if (kind == "P") {
      for (int k = 0; k < 3; ++k) {
        std::string s;
        ls >> s;
        v.xyz.push_back(std::stod(s));
      }
    } else if (kind == "T") {
      io::Tet t{};
      for (auto& i : t) ls >> i;
      double vol = 0;
      ls >> vol;
      v.tets.push_back(t);
      v.volumes.push_back(vol);
    } else if (kind == "D") {
      std::string key;
      ls >> key;
      int x;
      while (ls >> x) v.point_data[key].push_back(x);
    }
  }
  return v;
}

class WriterTeeth : public ::testing::TestWithParam<std::string> {};

TEST_P(WriterTeeth, MolarReadsBackTheExactOrientedTetrahedra) {
  const std::string ext = GetParam();
  Dir dir;
  const io::MeshData m = oriented_box();
  io::write_mesh(dir / ("box" + ext), m);
  const io::MeshData r = io::read_mesh(dir / ("box" + ext));
  ASSERT_EQ(r.tets.size(), m.tets.size());
  for (std::size_t c = 0; c < r.tets.size(); ++c)
    EXPECT_GT(volume6(r.points, r.tets[c]), 0) << "tetrahedron " << c;
  if (ext == ".msh") {
    // The writer groups tetrahedra by label (one entity per label), keeping file order in each.
    std::vector<io::Tet> expected;
    for (int label : {1, 2, 3})
      for (std::size_t c = 0; c < m.tets.size(); ++c)
        if (m.labels[c] == label) expected.push_back(m.tets[c]);
    EXPECT_EQ(r.tets, expected);
  } else {
    EXPECT_EQ(r.tets, m.tets);
  }
}

class MeshioWriterTeeth : public ::testing::TestWithParam<std::string> {};

TEST_P(MeshioWriterTeeth, MeshioReadsTheExactOrientedTetrahedra) {
  const std::string ext = GetParam();
  MOLAR_NEED_TOOL(have_meshio(), "python3-meshio not installed");
  Dir dir;
  const io::MeshData m = oriented_box();
  io::write_mesh(dir / ("box" + ext), m);
  std::ofstream(dir / "read.py") << meshio_tets_script;
  std::string log;
  MeshioTets v = meshio_tets(dir / "read.py", dir / ("box" + ext), log);
  SCOPED_TRACE("meshio said:\n" + log);
  EXPECT_EQ(v.xyz, m.points.xyz);
  ASSERT_EQ(v.tets.size(), m.tets.size());
  for (std::size_t c = 0; c < v.tets.size(); ++c) EXPECT_GT(v.volumes[c], 0) << "tetrahedron " << c;
  std::vector<io::Tet> expected = m.tets;
  if (ext == ".msh") {
    expected.clear();
    for (int label : {1, 2, 3})
      for (std::size_t c = 0; c < m.tets.size(); ++c)
        if (m.labels[c] == label) expected.push_back(m.tets[c]);
  }
  EXPECT_EQ(v.tets, expected);
  if (ext == ".vtu" || ext == ".msh") {
    std::vector<int> steiner(m.points.steiner.begin(), m.points.steiner.end());
    std::vector<int> labels(m.points.labels.begin(), m.points.labels.end());
    EXPECT_EQ(v.point_data["steiner"], steiner);
    EXPECT_EQ(v.point_data["label"], labels);
  }
}

class GmshWriterTeeth : public ::testing::TestWithParam<std::string> {};

TEST_P(GmshWriterTeeth, GmshFindsNoInvertedElement) {
  const std::string ext = GetParam();
  MOLAR_NEED_TOOL(fs::exists("/usr/bin/gmsh"), "gmsh not installed (Debian: apt-get install gmsh)");
  Dir dir;
  io::write_mesh(dir / ("box" + ext), oriented_box());
  // Gmsh's own quality plugin computes each element's Jacobian determinant; "minJ = min, avg, max".
  std::ofstream(dir / "q.geo")
      << "Plugin(AnalyseMeshQuality).JacobianDeterminant = 1;\n"
         "Plugin(AnalyseMeshQuality).CreateView = 0;\nPlugin(AnalyseMeshQuality).Run;\n";
  CommandResult r = run("/usr/bin/gmsh " + quote(dir / ("box" + ext)) + " " + quote(dir / "q.geo") +
                        " -parse_and_exit -nt 1");
  SCOPED_TRACE("gmsh said:\n" + r.out);
  ASSERT_EQ(r.status, 0);
  // Every tetrahedron was checked: the per-volume counts "checking the Jacobian of N elements" add up.
  std::size_t checked = 0;
  for (auto at = r.out.find("checking the Jacobian of "); at != std::string::npos;
       at = r.out.find("checking the Jacobian of ", at + 1))
    checked += std::stoul(r.out.substr(at + 25));
  EXPECT_EQ(checked, 5u);
  const auto at = r.out.find("minJ      =");
  ASSERT_NE(at, std::string::npos);
  std::istringstream ls(r.out.substr(at + 11));
  double min_j = 0;
  ls >> min_j;
  EXPECT_GT(min_j, 0) << "Gmsh found an inverted element";
  EXPECT_EQ(r.out.find("inverted"), std::string::npos);
}

INSTANTIATE_TEST_SUITE_P(Formats, WriterTeeth, ::testing::Values(".vtu", ".node", ".msh", ".mesh"),
                         [](const auto& info) { return info.param.substr(1); });
// TetGen's pair is checked by TetGen itself below; Gmsh reads .msh and .mesh only.
INSTANTIATE_TEST_SUITE_P(Formats, MeshioWriterTeeth, ::testing::Values(".vtu", ".msh", ".mesh"),
                         [](const auto& info) { return info.param.substr(1); });
INSTANTIATE_TEST_SUITE_P(Formats, GmshWriterTeeth, ::testing::Values(".msh", ".mesh"),
                         [](const auto& info) { return info.param.substr(1); });

/// The tetrahedra of a TetGen .ele, parsed on their own (whitespace separated, '#' lines skipped).
std::vector<io::Tet> ele_rows(const fs::path& file) {
  std::ifstream in(file);
  std::string line;
  std::vector<io::Tet> rows;
  std::size_t count = 0, per = 0, attributes = 0;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    if (!header) {
      ls >> count >> per >> attributes;
      header = true;
      continue;
    }
    std::size_t index = 0;
    io::Tet t{};
    if (ls >> index >> t[0] >> t[1] >> t[2] >> t[3]) rows.push_back(t);
  }
  EXPECT_EQ(rows.size(), count) << file;
  return rows;
}

TEST(WriterTeeth, TetgenKeepsEveryTetrahedronAsWritten) {
  // TetGen re-orients inverted tetrahedra when it reconstructs a mesh (-r): its output equals our
  // .ele row for row exactly when every tetrahedron we wrote was positively oriented.
  MOLAR_NEED_TOOL(fs::exists("/usr/bin/tetgen"), "tetgen not installed");
  Dir dir;
  const io::MeshData m = oriented_box();
  io::write_mesh(dir / "box.node", m);
  const std::vector<io::Tet> ours = ele_rows(dir / "box.ele");
  EXPECT_EQ(ours, m.tets);
  CommandResult r = run("/usr/bin/tetgen -rFQ " + quote(dir / "box"));
  ASSERT_EQ(r.status, 0) << r.out;
  const std::vector<io::Tet> theirs = ele_rows(dir / "box.1.ele");
  ASSERT_EQ(theirs.size(), ours.size());
  for (std::size_t c = 0; c < ours.size(); ++c)
    EXPECT_EQ(theirs[c], ours[c]) << "TetGen changed tetrahedron " << c << ": it was not positively oriented";
}

TEST(WriterTeeth, XyzReadByNumpyInOrder) {
  MOLAR_NEED_TOOL(have_meshio(), "python3-numpy not installed");
  Dir dir;
  const io::MeshData m = oriented_box();
  io::write_points(dir / "p.xyz", m.points);
  CommandResult r =
      run("/usr/bin/python3 -c \"import numpy as np, sys; a = np.loadtxt(sys.argv[1]); "
          "[print(repr(float(x))) for x in a[:, :3].ravel()]; [print(int(x)) for x in a[:, 3]]\" " +
          quote(dir / "p.xyz"));
  ASSERT_EQ(r.status, 0) << r.out;
  std::istringstream in(r.out);
  for (double x : m.points.xyz) {
    std::string s;
    in >> s;
    EXPECT_EQ(std::stod(s), x);
  }
  for (int label : m.points.labels) {
    int l = -1;
    in >> l;
    EXPECT_EQ(l, label);
  }
}

TEST(WriterTeeth, TetsIsTheCanonicalForm) {
  // .tets keeps no orientation by design (DESIGN.md): ascending indices, sorted lines.
  Dir dir;
  io::write_mesh(dir / "box.tets", oriented_box());
  std::ifstream in(dir / "box.tets");
  std::stringstream s;
  s << in.rdbuf();
  EXPECT_EQ(s.str(), "0 1 2 4\n1 2 3 7\n1 2 4 7\n1 4 5 7\n2 4 6 7\n");
}

// ---- .vtu in every encoding ------------------------------------------------------------------

/// Writes a .vtu of the points (from an .xyz) and tetrahedra (one "a b c d" line each) in the
/// encoding given by argv: format (binary | appended-raw | appended-base64), compression (none |
/// zlib), header type (UInt32 | UInt64), byte order (LittleEndian | BigEndian). Written from the
/// VTK file-format description, independently of molar's reader; small zlib blocks (32 bytes)
/// so that arrays span several blocks.
const char* vtu_encoder = R"(import sys, struct, zlib, base64
xyz, tets, out, fmt, comp, header, order = sys.argv[1:8]
pts = [list(map(float, l.split()[:3])) for l in open(xyz) if l.strip()]
cells = [list(map(int, l.split())) for l in open(tets) if l.strip()]
e = "<" if order == "LittleEndian" else ">"
H = "I" if header == "UInt32" else "Q"
arrays = [("Points", "Points", "Float32" if comp == "zlib" else "Float64", 3,
           struct.pack(e + "%d%s" % (3 * len(pts), "f" if comp == "zlib" else "d"), *[c for p in pts for c in p])),
          ("Cells", "connectivity", "Int32", 1, struct.pack(e + "%di" % (4 * len(cells)), *[v for t in cells for v in t])),
          ("Cells", "offsets", "Int64", 1, struct.pack(e + "%dq" % len(cells), *[4 * (i + 1) for i in range(len(cells))])),
          ("Cells", "types", "UInt8", 1, bytes([10] * len(cells))),
          ("CellData", "label", "Int32", 1, struct.pack(e + "%di" % len(cells), *range(len(cells))))]
def block(data):
    if comp == "zlib":
        bs = 32
        chunks = [data[i:i + bs] for i in range(0, len(data), bs)]
        packed = [zlib.compress(c) for c in chunks]
        head = struct.pack(e + H * (3 + len(packed)), len(chunks), bs, len(chunks[-1]), *[len(p) for p in packed])
        body = b"".join(packed)
    else:
        head, body = struct.pack(e + H, len(data)), data
    return head, body
parts, appended, offset = [], b"", 0
for section, name, typ, comps, data in arrays:
    head, body = block(data)
    attrs = 'type="%s" Name="%s" NumberOfComponents="%d"' % (typ, name, comps)
    if fmt == "binary":
        text = (base64.b64encode(head) + base64.b64encode(body)).decode()
        parts.append((section, '<DataArray %s format="binary">\n%s\n</DataArray>' % (attrs, text)))
    else:
        blob = head + body if fmt == "appended-raw" else base64.b64encode(head) + base64.b64encode(body)
        parts.append((section, '<DataArray %s format="appended" offset="%d"/>' % (attrs, offset)))
        appended += blob
        offset += len(blob)
comp_attr = ' compressor="vtkZLibDataCompressor"' if comp == "zlib" else ""
xml = ['<?xml version="1.0"?>', '<VTKFile type="UnstructuredGrid" version="1.0" byte_order="%s" header_type="%s"%s>'
       % (order, header, comp_attr), "<UnstructuredGrid>", '<Piece NumberOfPoints="%d" NumberOfCells="%d">' % (len(pts), len(cells))]
for section in ["Points", "Cells", "CellData"]:
    xml.append("<%s>" % section)
    xml += [p for s, p in parts if s == section]
    xml.append("</%s>" % section)
xml += ["</Piece>", "</UnstructuredGrid>"]
with open(out, "wb") as f:
    f.write("\n".join(xml).encode() + b"\n")
    if fmt != "binary":
        f.write(('<AppendedData encoding="%s">\n_' % ("raw" if fmt == "appended-raw" else "base64")).encode())
        f.write(appended)
        f.write(b"\n</AppendedData>\n")
    f.write(b"</VTKFile>\n")
)";

TEST(VtuEncodings, EveryLayoutVtkDefines) {
  // molar read ASCII .vtu only ("only format=ascii"): binary, appended and compressed files, which
  // ParaView and VTK write by default, were refused.
  MOLAR_NEED_TOOL(run("/usr/bin/python3 -c 'import zlib, base64, struct'").status == 0, "no python3");
  Dir dir;
  io::MeshData m = oriented_box();
  // Coordinates exact in Float32 too (the zlib variants write Float32).
  io::write_points(dir / "p.xyz", io::PointSet{m.points.xyz, {}, {}});
  {
    std::ofstream t(dir / "t.txt");
    for (const io::Tet& tet : m.tets) t << tet[0] << ' ' << tet[1] << ' ' << tet[2] << ' ' << tet[3] << '\n';
  }
  std::ofstream(dir / "enc.py") << vtu_encoder;
  int files = 0;
  for (const char* fmt : {"binary", "appended-raw", "appended-base64"})
    for (const char* comp : {"none", "zlib"})
      for (const char* header : {"UInt32", "UInt64"})
        for (const char* order : {"LittleEndian", "BigEndian"}) {
          const std::string name = std::string(fmt) + "_" + comp + "_" + header + "_" + order + ".vtu";
          SCOPED_TRACE(name);
          CommandResult r = run("/usr/bin/python3 " + quote(dir / "enc.py") + " " + quote(dir / "p.xyz") +
                                " " + quote(dir / "t.txt") + " " + quote(dir / name) + " " + fmt + " " +
                                comp + " " + header + " " + order);
          ASSERT_EQ(r.status, 0) << r.out;
          io::MeshData back = io::read_mesh(dir / name);
          EXPECT_EQ(back.points.xyz, m.points.xyz);
          EXPECT_EQ(back.tets, m.tets);
          EXPECT_EQ(back.labels, (std::vector<int>{0, 1, 2, 3, 4}));
          ++files;
        }
  EXPECT_EQ(files, 24);
}

TEST(VtuEncodings, MeshioBinaryAndCompressed) {
  MOLAR_NEED_TOOL(have_meshio(), "python3-meshio not installed");
  Dir dir;
  const io::MeshData m = oriented_box();
  io::write_mesh(dir / "ascii.vtu", m);
  CommandResult r =
      run("cd " + quote(dir.operator/("")) +
          " && /usr/bin/python3 -c \"import meshio; m = meshio.read('ascii.vtu'); "
          "meshio.write('b.vtu', m, binary=True, compression=None); meshio.write('z.vtu', m, binary=True, "
          "compression='zlib'); meshio.write('m22.msh', m, file_format='gmsh22', binary=False)\"");
  ASSERT_EQ(r.status, 0) << r.out;
  for (const char* f : {"b.vtu", "z.vtu"}) {
    SCOPED_TRACE(f);
    io::MeshData back = io::read_mesh(dir / f);
    EXPECT_EQ(back.points.xyz, m.points.xyz);
    EXPECT_EQ(back.tets, m.tets);
    EXPECT_EQ(back.labels, m.labels);
    EXPECT_EQ(back.points.steiner, m.points.steiner);
    EXPECT_EQ(back.points.labels, m.points.labels);
  }
  io::MeshData msh = io::read_mesh(dir / "m22.msh");
  EXPECT_EQ(msh.points.xyz, m.points.xyz);
  EXPECT_EQ(msh.tets, m.tets);
}

TEST(VtuEncodings, CorruptBinaryIsAnErrorWithItsLine) {
  Dir dir;
  std::ofstream(dir / "enc.py") << vtu_encoder;
  io::write_points(dir / "p.xyz", oriented_box().points);
  std::ofstream(dir / "t.txt") << "0 1 2 4\n";
  ASSERT_EQ(run("/usr/bin/python3 " + quote(dir / "enc.py") + " " + quote(dir / "p.xyz") + " " +
                quote(dir / "t.txt") + " " + quote(dir / "z.vtu") + " binary zlib UInt32 LittleEndian")
                .status,
            0);
  std::ifstream in(dir / "z.vtu");
  std::stringstream ss;
  ss << in.rdbuf();
  std::string text = ss.str();
  // Flip a character of the connectivity's compressed stream (after its 32-char header).
  const auto at = text.find("Name=\"connectivity\"");
  const auto data = text.find('\n', at) + 1;
  text[data + 40] = text[data + 40] == 'A' ? 'B' : 'A';
  try {
    io::read_mesh_from_buffer("z.vtu", text, "vtu");
    ADD_FAILURE() << "corrupt zlib data accepted";
  } catch (const io::InputError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("connectivity"), std::string::npos) << m;
    EXPECT_EQ(e.line(), static_cast<std::size_t>(
                            std::count(text.begin(), text.begin() + static_cast<long>(at), '\n') + 1))
        << m;
  }
}

}  // namespace
