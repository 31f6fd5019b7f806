// molar-mesh3-phantom end to end with coarse criteria: the labelled .vtu it writes has the three
// tissues, only positively oriented tetrahedra, and per-material volumes within 10 % of the
// phantom's solids (estimated here on a jittered 0.15 mm grid from the fields themselves); the JSON
// report agrees with the mesh; two runs of the same options give the same mesh.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>

#include "molar/experiments/mesh3_reference.hpp"
#include "molar/io/mesh.hpp"
#include "molar/tooth/phantom.hpp"
#include "molar/tooth/quality.hpp"
#include "molar/triangulation/random.hpp"
#include "shell.hpp"
#include "temp_dir.hpp"

namespace {

using molar::test_support::quote;
using molar::test_support::run_shell;
namespace tooth = molar::tooth;

/// Volumes (mm³) of pulp, dentine (outside the pulp) and enamel (outside both) by one random point
/// per cell of a grid of step h over the phantom's box: the labelling rule of the reference, written
/// out from the fields.
std::map<int, double> phantom_volumes(const tooth::MolarPhantom& ph, double h) {
  const auto box = molar::experiments::phantom_box(ph);
  molar::triangulation::SplitMix64 rng(11);
  std::map<int, double> v;
  int n[3];
  for (int k = 0; k < 3; ++k) n[k] = static_cast<int>(std::ceil((box.hi[k] - box.lo[k]) / h));
  for (int i = 0; i < n[0]; ++i)
    for (int j = 0; j < n[1]; ++j)
      for (int k = 0; k < n[2]; ++k) {
        const double x = box.lo[0] + (i + rng.uniform()) * h, y = box.lo[1] + (j + rng.uniform()) * h,
                     z = box.lo[2] + (k + rng.uniform()) * h;
        const int label = ph.pulp(x, y, z) < 0      ? 3
                          : ph.dentine(x, y, z) < 0 ? 2
                          : ph.enamel(x, y, z) < 0  ? 1
                                                    : 0;
        v[label] += h * h * h;
      }
  return v;
}

TEST(Mesh3Phantom, HelpNamesTheCriteria) {
  const auto r = run_shell(std::string(MOLAR_MESH3_PHANTOM) + " --help");
  EXPECT_EQ(r.status, 0) << r.out;
  for (const char* option : {"--facet-angle", "--facet-size", "--facet-distance", "--cell-radius-edge-ratio",
                             "--cell-size", "--relative-error-bound", "--json"})
    EXPECT_NE(r.out.find(option), std::string::npos) << option;
  EXPECT_NE(run_shell(std::string(MOLAR_MESH3_PHANTOM) + " --cell-size -1").status, 0);
}

TEST(Mesh3Phantom, CoarseMeshHasThreeTissuesPositiveTetsAndTheRightVolumes) {
  molar::test_support::TempDir dir;
  const auto r = run_shell(std::string(MOLAR_MESH3_PHANTOM) +
                           " --facet-size 1.2 --facet-distance 0.05 --cell-size 1.5 -o " +
                           quote(dir / "phantom.vtu") + " --json " + quote(dir / "phantom.json"));
  ASSERT_EQ(r.status, 0) << r.out;

  tooth::MaterialMesh mesh;
  mesh.mesh = molar::io::read_mesh(dir / "phantom.vtu");
  ASSERT_EQ(mesh.mesh.labels.size(), mesh.tet_count());
  const tooth::QualityReport q = tooth::quality(mesh);
  ASSERT_EQ(q.materials.size(), 3u) << tooth::quality_table(q);
  EXPECT_EQ(q.materials[0].code, 1);
  EXPECT_EQ(q.materials[1].code, 2);
  EXPECT_EQ(q.materials[2].code, 3);
  EXPECT_EQ(q.total.inverted, 0u);
  EXPECT_GT(q.total.min_scaled_jacobian, 0.0);

  const tooth::MolarPhantom phantom;
  const auto truth = phantom_volumes(phantom, 0.15);
  for (const auto& m : q.materials) {
    const double expected = truth.at(m.code);
    std::cout << m.name << ": mesh " << m.volume << " mm³, phantom " << expected << " mm³\n";
    EXPECT_NEAR(m.volume, expected, 0.10 * expected) << m.name << "\n" << tooth::quality_table(q);
  }

  std::ifstream in(dir / "phantom.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_EQ(j["tetrahedra"].get<std::size_t>(), mesh.tet_count());
  EXPECT_EQ(j["reoriented"].get<std::size_t>(), 0u);
  EXPECT_GT(j["seconds"].get<double>(), 0.0);
  const auto back = tooth::quality_report_from_json(j["quality"]);
  EXPECT_EQ(back.total.tets, q.total.tets);
  EXPECT_NEAR(j["volumes"]["pulp"].get<double>(), q.materials[2].volume, 1e-9 * q.materials[2].volume);
}

TEST(Mesh3Phantom, RepeatableWithoutTimeLimits) {
  // CGAL's default perturbation and exudation time limit (the refinement's wall time) made runs
  // differ; with none, two runs give the same mesh.
  molar::experiments::Mesh3Options o;
  o.facet_size = 1.2;  // the criteria above (coarser ones make perturbation slower, not faster)
  o.facet_distance = 0.05;
  o.cell_size = 1.5;
  const tooth::MolarPhantom phantom;
  const auto a = molar::experiments::mesh3_phantom(phantom, o);
  const auto b = molar::experiments::mesh3_phantom(phantom, o);
  EXPECT_EQ(a.reoriented, 0u);
  EXPECT_EQ(a.mesh.mesh.points.xyz, b.mesh.mesh.points.xyz);
  EXPECT_EQ(a.mesh.mesh.tets, b.mesh.mesh.tets);
  EXPECT_EQ(a.mesh.mesh.labels, b.mesh.mesh.labels);
  EXPECT_EQ(a.mesh.interface, b.mesh.interface);
  o.cell_size = -1;
  EXPECT_THROW(molar::experiments::mesh3_phantom(phantom, o), std::invalid_argument);
}

}  // namespace
