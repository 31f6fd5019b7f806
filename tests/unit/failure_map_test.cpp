// The suite can tell backends apart: on the classroom failure-map grid of Kettner et al. (2008),
// `floating` gets some signs wrong and the exact backends none. The exact signs are recomputed here
// independently of the map (from the closed form of the construction, checked against GMP).
#include "molar/experiments/failure_map.hpp"

#include <gmpxx.h>
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include "molar/predicates/backends.hpp"

namespace {

using molar::predicates::Predicate;
namespace xp = molar::experiments;

constexpr int size = 256;

// Closed forms of the exact signs: orient2d(p, q, r) with q, r on y = x is sign(p_y − p_x), i.e.
// sign(j − i); orient3d(p, q, r, s) with the plane x − 2y + z = 0 and normal orientation of
// (q − p) × (r − p)·(s − p) is ± sign(i − 2j), the sign fixed by one off-plane point.
int closed_form(Predicate p, int i, int j) {
  if (p == Predicate::orient2d) return (j > i) - (j < i);
  const int v = i - 2 * j;
  return (v > 0) - (v < 0);
}

TEST(FailureMap, ExactSignsMatchTheConstruction) {
  for (auto p : {Predicate::orient2d, Predicate::orient3d}) {
    const auto m = xp::compute_failure_map(p, "exact", size);
    // Orientation of the closed form, fixed on one cell far from the degenerate line.
    const int orient = m.exact_sign[0 * size + (size - 1)] * closed_form(p, size - 1, 0);
    ASSERT_NE(orient, 0);
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i)
        ASSERT_EQ(m.exact_sign[static_cast<std::size_t>(j) * size + i], orient * closed_form(p, i, j))
            << to_string(p) << " cell " << i << "," << j;
    EXPECT_EQ(m.disagreements, 0);
  }
}

TEST(FailureMap, FloatingFailsAdaptiveAndCgalDoNot) {
  for (auto p : {Predicate::orient2d, Predicate::orient3d}) {
    const auto floating = xp::compute_failure_map(p, "floating", size);
    const auto adaptive = xp::compute_failure_map(p, "adaptive", size);
    const auto cgal = xp::compute_failure_map(p, "cgal", size);
    EXPECT_GE(floating.disagreements, 1) << to_string(p);
    EXPECT_EQ(adaptive.disagreements, 0) << to_string(p);
    EXPECT_EQ(cgal.disagreements, 0) << to_string(p);
    // The counts are what the cells say.
    std::int64_t wrong = 0;
    for (std::size_t k = 0; k < floating.sign.size(); ++k)
      wrong += floating.sign[k] != floating.exact_sign[k];
    EXPECT_EQ(wrong, floating.disagreements);
  }
}

/// The sign of the map's determinant at cell (i, j), evaluated here in GMP rationals from the
/// construction documented in failure_map.hpp — not by any molar backend, and not by the map.
/// orient2d(p, q, r) = sign det[q − p, r − p] with q = (12, 12), r = (24, 24); orient3d(p, q, r, s) =
/// sign det[q − p, r − p, s − p] with q = (12, 12, 12), r = (24, 24, 24), s = (3, 5, 7) (sign.hpp).
int independent_sign(Predicate pred, int i, int j) {
  double pd[3] = {0, 0, 0};
  xp::failure_map_point(pred, i, j, pd);
  const mpq_class p[3] = {pd[0], pd[1], pd[2]};
  mpq_class d;
  if (pred == Predicate::orient2d) {
    const mpq_class qx = 12 - p[0], qy = 12 - p[1], rx = 24 - p[0], ry = 24 - p[1];
    d = qx * ry - qy * rx;
  } else {
    const double q[3] = {12, 12, 12}, r[3] = {24, 24, 24}, s[3] = {3, 5, 7};
    mpq_class m[3][3];
    for (int k = 0; k < 3; ++k) m[0][k] = q[k] - p[k], m[1][k] = r[k] - p[k], m[2][k] = s[k] - p[k];
    d = m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) -
        m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
  }
  return sgn(d);
}

TEST(FailureMap, EveryBackendAgainstAnIndependentGmpDeterminant) {
  // The map's exact_sign and disagreements come from one evaluation with the `exact` backend; here
  // every cell of every backend's map is compared with a determinant computed in the test, so a
  // wrong exact reference (or a map of the wrong determinant) cannot agree with itself.
  for (auto p : {Predicate::orient2d, Predicate::orient3d}) {
    for (const char* backend : {"floating", "adaptive", "exact", "cgal"}) {
      const auto m = xp::compute_failure_map(p, backend, size);
      std::int64_t wrong = 0, exact_wrong = 0, zero = 0;
      for (int j = 0; j < size; ++j)
        for (int i = 0; i < size; ++i) {
          const int truth = independent_sign(p, i, j);
          const auto k = static_cast<std::size_t>(j) * size + i;
          wrong += m.sign[k] != truth;
          exact_wrong += m.exact_sign[k] != truth;
          zero += truth == 0;
        }
      EXPECT_EQ(exact_wrong, 0) << to_string(p) << " " << backend;
      EXPECT_EQ(m.disagreements, wrong) << to_string(p) << " " << backend;
      if (std::string(backend) == "floating") {
        EXPECT_GE(wrong, 1) << to_string(p);
      } else {
        EXPECT_EQ(wrong, 0) << to_string(p) << " " << backend;
      }
      // The degenerate line crosses the grid (i = j for orient2d, i = 2j for orient3d).
      EXPECT_EQ(zero, p == Predicate::orient2d ? size : size / 2) << to_string(p);
    }
  }
}

TEST(FailureMap, WritesPgmPngAndCsv) {
  const auto dir = std::filesystem::temp_directory_path() / "molar_failure_map_test";
  std::filesystem::create_directories(dir);
  const auto m = xp::compute_failure_map(Predicate::orient2d, "floating", 16);
  const auto pgm = (dir / "map.pgm").string(), png = (dir / "map.png").string(),
             csv = (dir / "map.csv").string();
  xp::write_failure_map_pgm(m, pgm);
  xp::write_failure_map_png(m, png);
  xp::write_failure_map_csv(m, csv);
  std::ifstream in(pgm, std::ios::binary);
  std::string magic;
  int w = 0, h = 0, maxval = 0;
  in >> magic >> w >> h >> maxval;
  in.get();
  EXPECT_EQ(magic, "P5");
  EXPECT_EQ(w, 16);
  EXPECT_EQ(h, 16);
  EXPECT_EQ(maxval, 255);
  std::string pixels((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  ASSERT_EQ(pixels.size(), 256u);
  // Top-left pixel is cell (0, 15).
  const int s = m.sign[15 * 16 + 0];
  EXPECT_EQ(static_cast<unsigned char>(pixels[0]), s < 0 ? 0 : (s == 0 ? 128 : 255));
  std::ifstream pn(png, std::ios::binary);
  char sig[8];
  pn.read(sig, 8);
  EXPECT_EQ(std::string(sig, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::ifstream cs(csv);
  std::string line;
  std::getline(cs, line);
  EXPECT_EQ(line, "i,j,sign,exact_sign");
  int rows = 0;
  while (std::getline(cs, line)) ++rows;
  EXPECT_EQ(rows, 256);
  std::filesystem::remove_all(dir);
}

TEST(FailureMap, RejectsBadArguments) {
  EXPECT_THROW(xp::compute_failure_map(Predicate::insphere, "exact", 4), std::invalid_argument);
  EXPECT_THROW(xp::compute_failure_map(Predicate::orient2d, "nonsense", 4), std::invalid_argument);
  EXPECT_THROW(xp::compute_failure_map(Predicate::orient2d, "exact", 0), std::invalid_argument);
}

}  // namespace
