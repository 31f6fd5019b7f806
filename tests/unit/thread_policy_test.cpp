// The default thread count (thread_policy.hpp): inputs whose parallel insertion was slower than one
// thread at 1M points (points on a convex surface: sphere, stacked contours; a thin column: rings)
// get one thread, inputs that fill a volume (uniform, grid) get every core.
#include "molar/triangulation/thread_policy.hpp"

#include <gtest/gtest.h>

#include <string>

#include "molar/experiments/families.hpp"

namespace {

using namespace molar;
using triangulation::choose_insertion_threads;

TEST(ThreadPolicy, HullHeavyAndThinInputsGetOneThreadVolumesEveryCore) {
  for (const unsigned cores : {2u, 4u}) {
    for (const std::string f : {"sphere", "contours", "rings"}) {
      const auto c = choose_insertion_threads(experiments::family(f, 200000, 3), cores);
      EXPECT_EQ(c.threads, 1u) << f << " at " << cores << " cores: " << c.reason;
    }
    for (const std::string f : {"uniform", "grid"}) {
      const auto c = choose_insertion_threads(experiments::family(f, 200000, 3), cores);
      EXPECT_EQ(c.threads, cores) << f << " at " << cores << " cores: " << c.reason;
    }
  }
}

TEST(ThreadPolicy, TheReasonsAreTheMeasuredShares) {
  const auto sphere = choose_insertion_threads(experiments::family("sphere", 100000, 1), 2);
  EXPECT_EQ(sphere.hull_share, 1.0);  // every point of a sphere is extreme
  const auto uniform = choose_insertion_threads(experiments::family("uniform", 100000, 1), 2);
  EXPECT_GT(uniform.hull_share, 0.0);
  EXPECT_LT(uniform.hull_share, 0.1);
  EXPECT_LT(uniform.spacing_share, 0.1);
  // Rings: 36 wide and n/12 tall, every ring's points inside the outer rings' hull or not, the column
  // is what decides.
  const auto rings = choose_insertion_threads(experiments::family("rings", 100000, 1), 2);
  EXPECT_LT(rings.hull_share, triangulation::max_hull_share);
  EXPECT_GE(rings.spacing_share, triangulation::max_spacing_share);
  EXPECT_NE(rings.reason.find("spacing"), std::string::npos) << rings.reason;
}

TEST(ThreadPolicy, OneCoreOrTinyInputsGetOneThread) {
  EXPECT_EQ(choose_insertion_threads(experiments::family("uniform", 100000, 1), 1).threads, 1u);
  EXPECT_EQ(choose_insertion_threads(experiments::family("uniform", 3, 1), 4).threads, 1u);
  // Deterministic: the same input, the same choice and shares.
  const auto a = choose_insertion_threads(experiments::family("uniform", 50000, 2), 2);
  const auto b = choose_insertion_threads(experiments::family("uniform", 50000, 2), 2);
  EXPECT_EQ(a.hull_share, b.hull_share);
  EXPECT_EQ(a.threads, b.threads);
}

}  // namespace
