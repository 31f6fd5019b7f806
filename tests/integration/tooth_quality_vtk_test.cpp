// The Verdict namesakes of tooth/quality.hpp checked cell by cell against VTK's vtkMeshQuality
// (Debian's python3-vtk9, which calls Verdict): a few hundred varied tetrahedra (random, near-
// slivers, needles, caps, wedges; all positively oriented) go through io::write_mesh as .vtu, a
// /usr/bin/python3 script measures every cell with RadiusRatio, AspectRatio, EdgeRatio,
// ScaledJacobian, Volume and MinAngle, and each value must agree to 1e-9 relative.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "molar/io/mesh.hpp"
#include "molar/tooth/quality.hpp"
#include "molar/triangulation/random.hpp"
#include "shell.hpp"
#include "temp_dir.hpp"

namespace {

using molar::test_support::quote;
using molar::test_support::run_shell;
using molar::tooth::Vec3;
namespace tooth = molar::tooth;

/// Prints, per cell, the six VTK measures (one line of six numbers, 17 significant digits).
const char* const vtk_script = R"(import sys
import vtk
reader = vtk.vtkXMLUnstructuredGridReader()
reader.SetFileName(sys.argv[1])
reader.Update()
grid = reader.GetOutput()
columns = []
for name in ["Volume", "RadiusRatio", "AspectRatio", "EdgeRatio", "ScaledJacobian", "MinAngle"]:
    q = vtk.vtkMeshQuality()
    q.SetInputData(grid)
    getattr(q, "SetTetQualityMeasureTo" + name)()
    q.Update()
    a = q.GetOutput().GetCellData().GetArray("Quality")
    columns.append([a.GetValue(i) for i in range(a.GetNumberOfTuples())])
print(grid.GetNumberOfCells())
for row in zip(*columns):
    print(" ".join(repr(v) for v in row))
)";

const char* const measure_names[6] = {"Volume",    "RadiusRatio",    "AspectRatio",
                                      "EdgeRatio", "ScaledJacobian", "MinAngle"};

std::array<double, 6> ours(const std::array<Vec3, 4>& p) {
  const auto q = tooth::tet_quality(p[0], p[1], p[2], p[3]);
  return {q.volume,     q.radius_ratio,    q.aspect_ratio,
          q.edge_ratio, q.scaled_jacobian, tooth::verdict_min_angle(p[0], p[1], p[2], p[3])};
}

double det(const std::array<Vec3, 4>& p) {
  Vec3 a, b, c;
  for (int i = 0; i < 3; ++i) a[i] = p[1][i] - p[0][i], b[i] = p[2][i] - p[0][i], c[i] = p[3][i] - p[0][i];
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) +
         a[2] * (b[0] * c[1] - b[1] * c[0]);
}

/// A random rotation (Gram–Schmidt of normal vectors), scale in [0.1, 10] and offset in the tooth's
/// range (±10 mm), applied to a shape, then oriented positively.
std::array<Vec3, 4> place(std::array<Vec3, 4> p, molar::triangulation::SplitMix64& rng) {
  Vec3 u{rng.normal(), rng.normal(), rng.normal()}, v{rng.normal(), rng.normal(), rng.normal()};
  auto normalise = [](Vec3& x) {
    const double n = std::sqrt(x[0] * x[0] + x[1] * x[1] + x[2] * x[2]);
    for (double& c : x) c /= n;
  };
  normalise(u);
  const double uv = u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
  for (int i = 0; i < 3; ++i) v[i] -= uv * u[i];
  normalise(v);
  const Vec3 w{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
  const double scale = std::pow(10.0, 2 * rng.uniform() - 1);
  const Vec3 offset{10 * rng.symmetric(), 10 * rng.symmetric(), 10 * rng.symmetric()};
  for (auto& x : p) {
    const Vec3 y = x;
    for (int i = 0; i < 3; ++i) x[i] = offset[i] + scale * (y[0] * u[i] + y[1] * v[i] + y[2] * w[i]);
  }
  if (det(p) < 0) std::swap(p[0], p[1]);
  return p;
}

std::vector<std::array<Vec3, 4>> varied_tets() {
  molar::triangulation::SplitMix64 rng(2024);
  std::vector<std::array<Vec3, 4>> tets;
  while (tets.size() < 300) {  // random corners in a cube
    std::array<Vec3, 4> p;
    for (auto& x : p) x = {rng.symmetric(), rng.symmetric(), rng.symmetric()};
    if (std::fabs(det(p)) < 1e-4) continue;
    tets.push_back(place(p, rng));
  }
  for (double h : {1e-1, 3e-2, 1e-2, 3e-3, 1e-3}) {
    for (int k = 0; k < 8; ++k) {
      const double j = 0.2 * rng.symmetric();  // a jittered square: not every sliver symmetric
      tets.push_back(place({{{0, 0, 0}, {1, j, h}, {1 + j, 1, 0}, {j, 1, h * (1 + j)}}}, rng));   // sliver
      tets.push_back(place({{{0, 0, 0}, {h, 0, 0}, {j * h, h, 0}, {0.1 * j, 0, 1}}}, rng));       // needle
      tets.push_back(place({{{0, 0, 0}, {1, 0, 0}, {0.5, 0.866, 0}, {0.5 + j, 0.29, h}}}, rng));  // cap
      tets.push_back(place({{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0.5, j, h}}}, rng));               // wedge
    }
  }
  return tets;
}

TEST(QualityVtk, VerdictNamesakesAgreeCellByCell) {
  MOLAR_NEED_TOOL(run_shell("/usr/bin/python3 -c 'import vtk'").status == 0,
                  "python3-vtk9 is not installed for /usr/bin/python3");
  molar::test_support::TempDir dir;
  const auto tets = varied_tets();
  molar::triangulation::MeshData mesh;
  for (const auto& p : tets) {
    const auto base = static_cast<molar::triangulation::Index>(mesh.points.size());
    for (const auto& x : p) mesh.points.push_back(x[0], x[1], x[2]);
    mesh.tets.push_back({base, base + 1, base + 2, base + 3});
  }
  molar::io::write_mesh(dir / "varied.vtu", mesh);
  std::ofstream(dir / "measure.py") << vtk_script;
  const auto r = run_shell("/usr/bin/python3 " + quote(dir / "measure.py") + " " + quote(dir / "varied.vtu"));
  ASSERT_EQ(r.status, 0) << r.out;

  std::istringstream in(r.out);
  std::size_t cells = 0;
  ASSERT_TRUE(in >> cells) << r.out;
  ASSERT_EQ(cells, tets.size());
  int mismatches = 0;
  for (std::size_t t = 0; t < cells; ++t) {
    // Our measures from the points as read back from the file (bit-exact: 17 digits).
    std::array<Vec3, 4> p;
    for (int i = 0; i < 4; ++i) {
      const double* x = mesh.points[mesh.tets[t][i]];
      p[i] = {x[0], x[1], x[2]};
    }
    const auto mine = ours(p);
    for (int m = 0; m < 6; ++m) {
      double theirs = 0;
      ASSERT_TRUE(in >> theirs) << "cell " << t;
      const double tol = 1e-9 * std::max(std::fabs(theirs), std::fabs(mine[m]));
      if (!(std::fabs(mine[m] - theirs) <= tol) && ++mismatches <= 20)
        ADD_FAILURE() << "cell " << t << " " << measure_names[m] << ": ours " << mine[m] << ", VTK " << theirs
                      << " (relative " << std::fabs(mine[m] - theirs) / std::fabs(theirs) << ")";
    }
    EXPECT_GT(mine[0], 0) << "cell " << t << " is not positively oriented";
  }
  EXPECT_EQ(mismatches, 0);
}

TEST(QualityVtk, VerdictMinAngleIsNotTheMinimumDihedral) {
  // Each of Verdict's six angles is a dihedral angle or its supplement, so for many of the varied
  // tetrahedra its minimum is not the true one.
  int differ = 0;
  for (const auto& p : varied_tets()) {
    const double verdict = tooth::verdict_min_angle(p[0], p[1], p[2], p[3]);
    const double truth = tooth::tet_quality(p[0], p[1], p[2], p[3]).min_dihedral;
    if (std::fabs(verdict - truth) > 1e-6) ++differ;
  }
  EXPECT_GT(differ, 10) << "of " << varied_tets().size();
}

}  // namespace
