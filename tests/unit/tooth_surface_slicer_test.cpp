// Slicing closed triangle surfaces (tooth/surface_slicer.hpp): analytic surfaces against their exact
// cross-sections, every reader, and the rejection of open and non-manifold surfaces.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <numbers>
#include <string>

#include "molar/io/io.hpp"
#include "molar/tooth/surface_slicer.hpp"

namespace molar::tooth {
namespace {

namespace fs = std::filesystem;
using Points = std::vector<std::array<double, 3>>;
using Triangles = std::vector<std::array<std::size_t, 3>>;

/// A (u, v) grid surface, periodic in u, with caps at the two poles when `poles` (a sphere), or
/// periodic in v too (a torus). Triangles oriented outward.
void sphere(double r, std::size_t nu, std::size_t nv, Points& pts, Triangles& tris) {
  pts.push_back({0, 0, -r});
  for (std::size_t j = 1; j < nv; ++j) {
    const double phi = std::numbers::pi * (static_cast<double>(j) / static_cast<double>(nv) - 0.5);
    for (std::size_t i = 0; i < nu; ++i) {
      const double th = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(nu);
      pts.push_back({r * std::cos(phi) * std::cos(th), r * std::cos(phi) * std::sin(th), r * std::sin(phi)});
    }
  }
  pts.push_back({0, 0, r});
  auto id = [&](std::size_t j, std::size_t i) { return 1 + (j - 1) * nu + (i % nu); };
  for (std::size_t i = 0; i < nu; ++i) tris.push_back({0, id(1, i + 1), id(1, i)});
  for (std::size_t j = 1; j + 1 < nv; ++j)
    for (std::size_t i = 0; i < nu; ++i) {
      tris.push_back({id(j, i), id(j, i + 1), id(j + 1, i + 1)});
      tris.push_back({id(j, i), id(j + 1, i + 1), id(j + 1, i)});
    }
  const std::size_t top = pts.size() - 1;
  for (std::size_t i = 0; i < nu; ++i) tris.push_back({top, id(nv - 1, i), id(nv - 1, i + 1)});
}

void torus(double big, double small, std::size_t nu, std::size_t nv, Points& pts, Triangles& tris) {
  for (std::size_t j = 0; j < nv; ++j) {
    const double phi = 2 * std::numbers::pi * static_cast<double>(j) / static_cast<double>(nv);
    for (std::size_t i = 0; i < nu; ++i) {
      const double th = 2 * std::numbers::pi * static_cast<double>(i) / static_cast<double>(nu);
      const double rr = big + small * std::cos(phi);
      pts.push_back({rr * std::cos(th), rr * std::sin(th), small * std::sin(phi)});
    }
  }
  auto id = [&](std::size_t j, std::size_t i) { return (j % nv) * nu + (i % nu); };
  for (std::size_t j = 0; j < nv; ++j)
    for (std::size_t i = 0; i < nu; ++i) {
      tris.push_back({id(j, i), id(j, i + 1), id(j + 1, i + 1)});
      tris.push_back({id(j, i), id(j + 1, i + 1), id(j + 1, i)});
    }
}

fs::path temp_path(const std::string& name) {
  return fs::temp_directory_path() / ("molar_tooth_" + std::to_string(::getpid()) + "_" + name);
}

void write_off(const fs::path& f, const Points& p, const Triangles& t) {
  std::ofstream os(f);
  os.precision(17);
  os << "OFF\n" << p.size() << ' ' << t.size() << " 0\n";
  for (const auto& v : p) os << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
  for (const auto& tr : t) os << "3 " << tr[0] << ' ' << tr[1] << ' ' << tr[2] << '\n';
}

void write_ply(const fs::path& f, const Points& p, const Triangles& t) {
  std::ofstream os(f);
  os.precision(17);
  os << "ply\nformat ascii 1.0\nelement vertex " << p.size()
     << "\nproperty double x\nproperty double y\nproperty double z\n"
     << "element face " << t.size() << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : p) os << v[0] << ' ' << v[1] << ' ' << v[2] << '\n';
  for (const auto& tr : t) os << "3 " << tr[0] << ' ' << tr[1] << ' ' << tr[2] << '\n';
}

void write_stl_ascii(const fs::path& f, const Points& p, const Triangles& t) {
  std::ofstream os(f);
  os.precision(9);
  os << "solid test\n";
  for (const auto& tr : t) {
    os << " facet normal 0 0 0\n  outer loop\n";
    for (std::size_t k : tr) os << "   vertex " << p[k][0] << ' ' << p[k][1] << ' ' << p[k][2] << '\n';
    os << "  endloop\n endfacet\n";
  }
  os << "endsolid test\n";
}

void write_stl_binary(const fs::path& f, const Points& p, const Triangles& t) {
  std::ofstream os(f, std::ios::binary);
  char header[80] = {};
  std::memcpy(header, "binary test surface", 19);
  os.write(header, 80);
  const auto n = static_cast<std::uint32_t>(t.size());
  os.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& tr : t) {
    float buf[12] = {};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c)
        buf[3 + 3 * k + c] =
            static_cast<float>(p[tr[static_cast<std::size_t>(k)]][static_cast<std::size_t>(c)]);
    os.write(reinterpret_cast<const char*>(buf), sizeof buf);
    const std::uint16_t attr = 0;
    os.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

const SliceFrame z_frame = frame_from_axis({0, 0, 1}, {0, 0, 0});

TEST(ToothSurfaceSlicer, SphereCutsAreTheExactCircles) {
  Points p;
  Triangles t;
  const double r = 5.0;
  sphere(r, 160, 80, p, t);
  std::vector<Surface> surfaces;
  surfaces.push_back(Surface::from_triangles(p, t, "sphere"));
  EXPECT_EQ(surfaces[0].face_count(), t.size());
  SlicingOptions o;
  o.spacing = 0.7;
  const SliceSet cut = slice_surfaces(surfaces, {Boundary::enamel}, z_frame, o);
  ASSERT_GE(cut.slices.size(), 13u);
  // The inscribed polyhedron's chord error is at most r(1 − cos(π/80)) ≈ 0.004 mm.
  const double tol = r * (1 - std::cos(std::numbers::pi / 80)) + 1e-9;
  for (const auto& slice : cut.slices) {
    ASSERT_EQ(slice.contours.size(), 1u) << slice.height;
    const double exact = std::sqrt(r * r - slice.height * slice.height);
    for (const auto& q : slice.contours[0].points) {
      EXPECT_LE(std::hypot(q[0], q[1]), exact + 1e-9);
      EXPECT_GE(std::hypot(q[0], q[1]), exact - tol * r / exact - 1e-6);
    }
    EXPECT_GT(signed_area(slice.contours[0].points), 0.0);
  }
}

TEST(ToothSurfaceSlicer, DefaultCutsAreCentredWithMargins) {
  SlicingOptions o;
  o.spacing = 1.0;
  const auto h = cut_heights(-5.0, 5.0, o);
  ASSERT_EQ(h.size(), 10u);
  EXPECT_NEAR(h.front(), -4.5, 1e-12);
  EXPECT_NEAR(h.back(), 4.5, 1e-12);
  o.start = -4.9;
  o.count = 3;
  const auto g = cut_heights(-5.0, 5.0, o);
  ASSERT_EQ(g.size(), 3u);
  EXPECT_NEAR(g[2], -2.9, 1e-12);
}

TEST(ToothSurfaceSlicer, TorusCutsAreTwoConcentricCirclesWithAHole) {
  Points p;
  Triangles t;
  const double big = 4.0, small = 1.5;
  torus(big, small, 200, 100, p, t);
  std::vector<Surface> surfaces;
  surfaces.push_back(Surface::from_triangles(p, t, "torus"));
  SlicingOptions o;
  o.spacing = 0.4;
  const SliceSet cut = slice_surfaces(surfaces, {Boundary::dentine}, z_frame, o);
  ASSERT_GE(cut.slices.size(), 6u);
  const double tol = 0.01;
  for (const auto& slice : cut.slices) {
    ASSERT_EQ(slice.contours.size(), 2u) << slice.height;
    const double w = std::sqrt(small * small - slice.height * slice.height);
    double area[2];
    for (std::size_t c = 0; c < 2; ++c) {
      const auto& pts = slice.contours[c].points;
      area[c] = signed_area(pts);
      const double expected = area[c] > 0 ? big + w : big - w;  // outer CCW, hole CW
      for (const auto& q : pts) EXPECT_NEAR(std::hypot(q[0], q[1]), expected, tol) << slice.height;
    }
    EXPECT_LT(area[0] * area[1], 0.0) << "the inner circle is a hole";
  }
}

TEST(ToothSurfaceSlicer, EveryReaderGivesTheSameCuts) {
  Points p;
  Triangles t;
  sphere(3.0, 48, 24, p, t);
  SlicingOptions o;
  o.spacing = 0.9;  // 6.67 spacings over the diameter: 6 cuts, robust to float STL rounding
  std::vector<std::size_t> counts;
  for (const std::string ext : {"off", "ply", "ascii.stl", "binary.stl"}) {
    const fs::path f = temp_path("sphere." + ext);
    if (ext == "off") write_off(f, p, t);
    if (ext == "ply") write_ply(f, p, t);
    if (ext == "ascii.stl") write_stl_ascii(f, p, t);
    if (ext == "binary.stl") write_stl_binary(f, p, t);
    std::vector<Surface> s;
    s.push_back(Surface::load(f));
    EXPECT_EQ(s[0].vertex_count(), p.size()) << ext;
    EXPECT_EQ(s[0].face_count(), t.size()) << ext;
    const SliceSet cut = slice_surfaces(s, {Boundary::enamel}, z_frame, o);
    EXPECT_EQ(cut.slices.size(), 6u) << ext;
    counts.push_back(cut.point_count());
    fs::remove(f);
  }
  for (std::size_t c : counts) EXPECT_EQ(c, counts[0]);
}

void expect_input_error(const std::function<void()>& f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no error; expected \"" << needle << "\"";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

// Cut heights are first + i·spacing (integer i, one fixed origin): with repeated addition a height
// of 5e300 plus a spacing of 1 never changes and the loop spun for ever; a tiny spacing asked for
// 10^20 heights (bad_alloc) and a stray part far away for 10^6. Each is now a SlicingError, thrown
// before anything is allocated.
TEST(ToothSurfaceSlicer, CutHeightsAreIndexTimesSpacingAndBounded) {
  SlicingOptions o;
  o.spacing = 0.1;
  o.start = 0.05;
  const auto h = cut_heights(0.0, 1000.0, o);
  ASSERT_EQ(h.size(), 10000u);  // 0.05, 0.15, …, 999.95: exactly the limit
  for (std::size_t i = 0; i < h.size(); ++i)
    ASSERT_EQ(h[i], 0.05 + static_cast<double>(i) * 0.1) << "height " << i << " is not start + i·spacing";
  auto expect_refused = [](double lo, double hi, const SlicingOptions& opt, const std::string& needle) {
    try {
      const auto g = cut_heights(lo, hi, opt);
      ADD_FAILURE() << "accepted " << g.size() << " cuts over " << lo << " … " << hi;
    } catch (const SlicingError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  o.start.reset();
  o.spacing = 1.0;
  expect_refused(-5e300, 5e300, o, "needs 1e+301 cuts, more than the limit of 10000");
  o.spacing = 1e-20;
  expect_refused(-1.0, 1.0, o, "needs 2e+20 cuts, more than the limit of 10000");
  o.spacing = 1e-7;
  expect_refused(-1.0, 1.0, o, "needs 2e+07 cuts");
  o.spacing = 1.0;
  expect_refused(-5.0, 1e6, o, "needs 1e+06 cuts");
  o.max_slices = 2000000;                                 // raised: the same extent is cut
  EXPECT_EQ(cut_heights(-5.0, 1e6, o).size(), 1000005u);  // −4.5, −3.5, …, 999999.5
  o.max_slices = 10000;
  // A spacing below one ulp of the heights (one ulp of 1e20 is 16384: 1e20 + 10 == 1e20), within
  // the limit (9830 cuts): refused, not an endless loop or a file of equal heights.
  o.spacing = 10.0;
  expect_refused(1e20 - 49152, 1e20 + 49152, o, "below the resolution of doubles");
  o.start = 0.0;
  expect_refused(-1e308, 1e308, o, "not finite");
  // A start far below the extent does not walk up to it one cut at a time.
  o.start = -1e12;
  o.spacing = 0.5;
  const auto far = cut_heights(0.0, 2.0, o);
  ASSERT_EQ(far.size(), 3u);
  EXPECT_EQ(far[0], -1e12 + 2000000000001.0 * 0.5);
}

TEST(ToothSurfaceSlicer, HugeSphereIsRefusedNamingTheFile) {
  Points p;
  Triangles t;
  sphere(5e300, 24, 12, p, t);
  try {
    std::vector<Surface> v;
    v.push_back(Surface::from_triangles(p, t, "huge.off"));
    slice_surfaces(v, {Boundary::enamel}, SliceFrame{});
    ADD_FAILURE() << "a sphere of radius 5e300 was cut at 1 mm";
  } catch (const io::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("huge.off: extent -5e+300 to 5e+300 mm along the axis", 0), 0u)
        << e.what();
  }
}

// Closed surfaces with quad faces (OFF and PLY files often have them) were refused as "not a
// triangle surface"; they are split into triangles and cut like any other.
TEST(ToothSurfaceSlicer, QuadFacedCubeIsSplitAndCut) {
  const fs::path f = temp_path("cube.off");
  {
    std::ofstream os(f);
    os << "OFF\n8 6 0\n0 0 0\n2 0 0\n2 2 0\n0 2 0\n0 0 2\n2 0 2\n2 2 2\n0 2 2\n"
          "4 0 3 2 1\n4 4 5 6 7\n4 0 1 5 4\n4 1 2 6 5\n4 2 3 7 6\n4 3 0 4 7\n";
  }
  std::vector<Surface> v;
  v.push_back(Surface::load(f));
  EXPECT_EQ(v[0].face_count(), 12u);
  SlicingOptions o;
  o.spacing = 0.5;
  const SliceSet set = slice_surfaces(v, {Boundary::enamel}, SliceFrame{}, o);
  ASSERT_EQ(set.slices.size(), 4u);
  for (const auto& sl : set.slices) {
    ASSERT_EQ(sl.contours.size(), 1u);
    EXPECT_NEAR(signed_area(sl.contours[0].points), 4.0, 1e-12) << "height " << sl.height;
  }
  fs::remove(f);
}

// A cut that finds nothing above min_area used to give an empty slice file (and exit 0).
TEST(ToothSurfaceSlicer, NoContourIsAnErrorUnlessAllowed) {
  Points p;
  Triangles t;
  sphere(1.0, 24, 12, p, t);
  std::vector<Surface> v;
  v.push_back(Surface::from_triangles(p, t, "ball.off"));
  SlicingOptions o;
  o.spacing = 0.5;
  o.min_area = 10.0;
  expect_input_error([&] { slice_surfaces(v, {Boundary::enamel}, SliceFrame{}, o); },
                     "ball.off: no contour of area at least 10 mm² in any of the 4 cuts");
  o.allow_empty = true;
  EXPECT_EQ(slice_surfaces(v, {Boundary::enamel}, SliceFrame{}, o).contour_count(), 0u);
}

TEST(ToothSurfaceSlicer, OpenSurfaceIsAnError) {
  Points p;
  Triangles t;
  sphere(3.0, 24, 12, p, t);
  t.erase(t.begin() + 30);
  expect_input_error([&] { Surface::from_triangles(p, t, "holey"); }, "not closed");
  const fs::path f = temp_path("holey.off");
  write_off(f, p, t);
  expect_input_error([&] { Surface::load(f); }, f.string());
  fs::remove(f);
}

TEST(ToothSurfaceSlicer, NonManifoldSurfacesAreErrors) {
  Points p;
  Triangles t;
  sphere(3.0, 24, 12, p, t);
  // A fin: a third face on an existing edge.
  Points fin = p;
  Triangles fin_t = t;
  fin.push_back({0, 0, 10});
  fin_t.push_back({t[40][0], t[40][1], fin.size() - 1});
  expect_input_error([&] { Surface::from_triangles(fin, fin_t, "fin"); }, "non-manifold");
  // Two closed tetrahedra sharing one vertex (a pinched vertex).
  const Points two{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}, {-1, 0, 0}, {0, -1, 0}, {0, 0, -1}};
  const Triangles two_t{{0, 2, 1}, {0, 1, 3}, {0, 3, 2}, {1, 2, 3},
                        {0, 4, 5}, {0, 6, 4}, {0, 5, 6}, {4, 6, 5}};
  expect_input_error([&] { Surface::from_triangles(two, two_t, "pinched"); }, "non-manifold");
}

TEST(ToothSurfaceSlicer, UnreadableFilesAreErrors) {
  const fs::path f = temp_path("garbage.stl");
  {
    std::ofstream os(f);
    os << "solid nothing\n facet normal 0 0 0\n  outer loop\n   vertex 1 2\n";
  }
  expect_input_error([&] { Surface::load(f); }, f.string());
  fs::remove(f);
  expect_input_error([&] { Surface::load(temp_path("missing.off")); }, "cannot open");
  const fs::path g = temp_path("mesh.obj");
  {
    std::ofstream os(g);
    os << "v 0 0 0\n";
  }
  expect_input_error([&] { Surface::load(g); }, "unknown surface format");
  fs::remove(g);
}

// Files found by libFuzzer (tests/fuzz/read_surface_*_fuzz.cpp) that reached undefined behaviour
// inside CGAL's readers; each must now be an InputError naming the file, with the reason. Under
// the asan preset the old code stopped here with a UBSan report.
void expect_load_error(const std::string& name, const std::string& bytes, const std::string& needle) {
  const fs::path f = temp_path(name);
  {
    std::ofstream os(f, std::ios::binary);
    os.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  expect_input_error([&] { Surface::load(f); }, f.string());
  expect_input_error([&] { Surface::load(f); }, needle);
  fs::remove(f);
}

// CGAL's OFF scanner cast a facet's vertex count, here -1 (the vertex count 6 is short of the
// vertex lines, so "-1 0 0" is read as a face), from double to std::size_t.
TEST(ToothSurfaceSlicer, FuzzedOffFilesAreInputErrors) {
  const std::string crash = std::string("OFF\x08") + "6 8 0\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n0 08 0\n1 0 0\n" +
                            "-1 0 0\n0 1 0\n0 -1 0\n0 0\x83" +
                            "1\n 2  4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
  expect_load_error("crash-985c12b.off", crash, "not supported");
  const std::string tri = "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n";
  expect_load_error("negative_face_size.off", tri + "-1 0 1 2\n", "face 0: bad vertex count '-1'");
  expect_load_error("huge_face_size.off", tri + "1e30 0 1 2\n", "face 0: bad vertex count '1e30'");
  expect_load_error("short_face.off", tri + "4 0 1 2\n", "face 0: bad vertex count '4' (3 values follow)");
  expect_load_error("negative_index.off", tri + "3 0 1 -2\n", "face 0: bad vertex index '-2'");
  expect_load_error("huge_index.off", tri + "3 0 1 1e30\n", "face 0: bad vertex index '1e30'");
  expect_load_error("index_out_of_range.off", tri + "3 0 1 3\n", "face 0: bad vertex index '3'");
  expect_load_error("negative_count.off", "OFF\n-3 1 0\n", "bad OFF vertex count '-3'");
  expect_load_error("huge_count.off", "OFF\n3 100000000000 0\n0 0 0\n", "exceed what the file");
  expect_load_error("binary.off", "OFF BINARY\n", "binary OFF is not supported");
  expect_load_error("nan.off", "OFF\n3 1 0\nnan 0 0\n1 0 0\n0 1 0\n3 0 1 2\n", "vertex 0: bad coordinate");
  // One near-degenerate pentagon (a vertex at y = 6.5e17): CGAL's default split of a polygon face,
  // a constrained Delaunay triangulation in the face's projected plane, bound a reference to a null
  // face inside Constrained_triangulation_2::insert_constraint. It is now filled as a hole, and the
  // single face is an open surface.
  const std::string pentagon =
      "OFF\n6 1 4\n1 0 00 00E00 0 1\n0 000646879928141054680 7 0F2 0\n0 \r\r\r\r\r\r5 5\n5 0  -0\n"
      "5 \r\r\r\r\r\r\r\r5 0\n5 0  -0\n5 0 1  5 2 4\n3 1 2 4\n3 1 3 43 \xdf\xce\n";
  expect_load_error("crash-65499c0.off", pentagon, "not closed");
  std::string big = "OFF\n300 1 0\n";
  for (int i = 0; i < 300; ++i) big += std::to_string(i) + " " + std::to_string(i % 2) + " 0\n";
  big += "300";
  for (int i = 0; i < 300; ++i) big += " " + std::to_string(i);
  expect_load_error("big_face.off", big + "\n", "more than 256 vertices");
}

// CGAL's PLY reader called m_elements.back() on an empty vector for a "property" line before any
// "element" line (here the element line is spelt "elemenT").
TEST(ToothSurfaceSlicer, FuzzedPlyFilesAreInputErrors) {
  const std::string crash =
      "ply\nformat ascii 1.0\nelemenT veer6xt \nproperty float x\nproperty float y\nproperty float {\n"
      "element face 4\nproperty list uchar int vertex_indices\nend_header\n1 0 0\n-1 0 0\n0 1 0\n"
      "0 -1 0\n0 0 1\n0 0 -1\n3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
  expect_load_error("crash-b6cbb4e.ply", crash, "unknown PLY header keyword 'elemenT'");
  const std::string head =
      "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n";
  const std::string body = "0 0 0\n1 0 0\n0 1 0\n";
  expect_load_error("property_first.ply", "ply\nformat ascii 1.0\nproperty float x\nend_header\n",
                    "property before any element");
  // A negative list length made CGAL resize a face to 2^64 - 1 indices.
  expect_load_error(
      "negative_list.ply",
      head + "element face 1\nproperty list char int vertex_indices\nend_header\n" + body + "-1 0 1 2\n",
      "list length");
  // CGAL's PLY_element::assign(double&) takes a coordinate to be float or double and dereferences
  // a failed dynamic_cast otherwise (found with y an int32); a halfedge's source and target are
  // read as uint the same way.
  const std::string int_y =
      "ply\nformat ascii 1.0\nelement vertex 6\nproperty float x\nproperty int32 y\nproperty float z\n"
      "element face 7\nproperty list uchar int vertex_indices\nend_header\n1 0 0\n-1 0 0\n0 1 0\n0 -1 0\n"
      "0 0 1\n0 0 -1\n3 0 2 4\n3 2 1 4\n3 1 3 4\n3 3 0 4\n3 2 0 5\n3 1 2 5\n3 3 1 5\n3 0 3 5\n";
  expect_load_error("crash-01d7942.ply", int_y, "vertex property y must be a float or double, found int32");
  // The header is checked line by line up to a line "end_header", as CGAL reads it, not up to the
  // first "end_header" anywhere (found with it inside the first line).
  std::string hidden = int_y;
  hidden.replace(hidden.find("int32 y"), 7, "uchar y").insert(4, "comment PLY_end_header\n");
  expect_load_error("crash-a47e1fa.ply", hidden, "vertex property y must be a float or double, found uchar");
  expect_load_error("list_x.ply",
                    "ply\nformat ascii 1.0\nelement vertices 1\nproperty list uchar float x\n" +
                        head.substr(21) + "end_header\n1 0\n" + body,
                    "vertex property x must be a float or double, found a list of float");
  expect_load_error(
      "halfedge.ply",
      head + "element halfedge 1\nproperty float source\nproperty uint target\nend_header\n" + body + "0 1\n",
      "halfedge property source must be a uint, found float");
  // An element without properties was looped over its whole declared count.
  expect_load_error("empty_element.ply",
                    head + "element junk 4000000000000000\nelement face 1\n" +
                        "property list uchar int vertex_indices\nend_header\n" + body + "3 0 1 2\n",
                    "exceeds the file size");
}

TEST(ToothSurfaceSlicer, TeethAxesFrame) {
  const fs::path f = temp_path("axes.json");
  {
    std::ofstream os(f);
    os << R"({"7": {"c": [1, 2, 3], "x": [1, 2, 5], "y": [4, 2, 3], "z": [1, 7, 3]}})";
  }
  const SliceFrame fr = frame_from_teeth_axes(f, "7");
  EXPECT_EQ(fr.origin, (std::array<double, 3>{1, 2, 3}));
  EXPECT_NEAR(fr.axis[1], 1.0, 1e-15);
  EXPECT_NEAR(fr.u[2], 1.0, 1e-15);
  // Right-handed: v = axis × u = (1, 0, 0).
  EXPECT_NEAR(fr.v[0], 1.0, 1e-15);
  expect_input_error([&] { frame_from_teeth_axes(f, "8"); }, "no tooth");
  fs::remove(f);
}

}  // namespace
}  // namespace molar::tooth
