// The default thread count (thread_policy.hpp): every core, except one thread where the slabs of
// the parallel insertion would be under two point spacings thick (a thin column cut lengthwise) or
// the box is flat. Points on a convex surface (sphere, stacked contours) get every core: their
// rounds no longer lose against one thread (1M points, 2 threads: sphere 1.02x, contours 1.45x).
#include "molar/triangulation/thread_policy.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "molar/experiments/families.hpp"

namespace {

using namespace molar;
using triangulation::choose_insertion_threads;
using triangulation::PointSet;

TEST(ThreadPolicy, EveryFamilyGetsEveryCoreAtTwo) {
  for (const std::string f : {"uniform", "grid", "sphere", "contours", "rings"}) {
    const auto c = choose_insertion_threads(experiments::family(f, 200000, 3), 2);
    EXPECT_EQ(c.threads, 2u) << f << ": " << c.reason;
  }
}

TEST(ThreadPolicy, SlabsUnderTwoSpacingsThickGetOneThread) {
  // Rings: 36 wide and n/12 tall, a mean spacing of 0.24 of a 2-core slab (parallel: 1.76x at 1M
  // points), 0.48 of a 4-core one, 0.96 of an 8-core one (one thread).
  const PointSet rings = experiments::family("rings", 100000, 1);
  const auto two = choose_insertion_threads(rings, 2), eight = choose_insertion_threads(rings, 8);
  EXPECT_NEAR(two.spacing_share, 0.240, 0.005);
  EXPECT_EQ(two.threads, 2u) << two.reason;
  EXPECT_GE(eight.spacing_share, triangulation::max_spacing_share);
  EXPECT_EQ(eight.threads, 1u) << eight.reason;
  EXPECT_NE(eight.reason.find("spacing"), std::string::npos) << eight.reason;
  // A volume keeps every core at 8: uniform points' spacing is 0.02 of a 2-core slab.
  const auto uniform = choose_insertion_threads(experiments::family("uniform", 100000, 1), 8);
  EXPECT_LT(uniform.spacing_share, 0.2);
  EXPECT_EQ(uniform.threads, 8u) << uniform.reason;
}

TEST(ThreadPolicy, FlatBoxesOneCoreOrTinyInputsGetOneThread) {
  EXPECT_EQ(choose_insertion_threads(experiments::family("uniform", 100000, 1), 1).threads, 1u);
  EXPECT_EQ(choose_insertion_threads(experiments::family("uniform", 3, 1), 4).threads, 1u);
  PointSet plane;
  for (int i = 0; i < 100; ++i)
    for (int j = 0; j < 100; ++j) plane.xyz.insert(plane.xyz.end(), {double(i), double(j), 0.0});
  const auto flat = choose_insertion_threads(plane, 2);
  EXPECT_EQ(flat.threads, 1u) << flat.reason;
  // Deterministic: the same input, the same choice and share.
  const auto a = choose_insertion_threads(experiments::family("uniform", 50000, 2), 2);
  const auto b = choose_insertion_threads(experiments::family("uniform", 50000, 2), 2);
  EXPECT_EQ(a.spacing_share, b.spacing_share);
  EXPECT_EQ(a.threads, b.threads);
}

}  // namespace
