// JumpTable (jump_table.hpp): after a long jump of the insertion order, a one-thread walk starts
// from the tetrahedron recorded in its point's cell, if that one is alive; otherwise, and after
// short steps, from the hint it was given.
#include "molar/triangulation/jump_table.hpp"

#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <limits>

namespace {

using molar::triangulation::Index;
using molar::triangulation::JumpTable;
using molar::triangulation::no_index;

constexpr Index hint = 7;
const auto alive = [](Index) { return true; };

/// Records `count` points a distance `step` apart along x from (x0, y, 0), tetrahedron 1000 + i for
/// the i-th: the table's mean distance becomes `step` (its L1 mean: the points differ along x only).
void walk_along(JumpTable& table, double x0, double y, double step, int count) {
  for (int i = 0; i < count; ++i) {
    const double p[3] = {x0 + step * i, y, 0.0};
    (void)table.start(p, hint, alive);
    table.record(p, static_cast<Index>(1000 + i), 100000);
  }
}

// Catches: a long jump that ignores the table, a short step that consults it, and an entry
// returned for a cell other than the point's.
TEST(JumpTable, ALongJumpStartsFromTheTetrahedronOfItsCellAndAShortStepFromTheHint) {
  JumpTable table;
  table.clear();
  // 4096 points 1 apart: the level is set every 1024 records, so the cells are 1 or 2 wide.
  walk_along(table, 0.0, 0.0, 1.0, 4096);
  // The next point one step on: the hint, without a lookup.
  const double next[3] = {4096.0, 0.0, 0.0};
  EXPECT_EQ(table.start(next, hint, alive), hint);
  EXPECT_EQ(table.lookups(), 0u);
  // Back to the 100th point's place, a jump of about 4000 steps: its cell's tetrahedron, which
  // is that of the 100th point or of its neighbour in a 2-wide cell.
  const double back[3] = {100.25, 0.0, 0.0};
  const Index t = table.start(back, hint, alive);
  EXPECT_EQ(table.lookups(), 1u);
  EXPECT_EQ(table.jumps(), 1u);
  EXPECT_TRUE(t == 1100 || t == 1101) << t;
  // A jump to where nothing was recorded: the hint.
  const double empty[3] = {100.25, 50.0, 0.0};
  EXPECT_EQ(table.start(empty, hint, alive), hint);
  EXPECT_EQ(table.lookups(), 2u);
  EXPECT_EQ(table.jumps(), 1u);
}

// Catches: returning a tetrahedron the mesh has deleted (a dead slot cannot start a walk).
TEST(JumpTable, ADeadTetrahedronIsNeverAStart) {
  JumpTable table;
  table.clear();
  walk_along(table, 0.0, 0.0, 1.0, 4096);
  const double back[3] = {100.25, 0.0, 0.0};
  EXPECT_EQ(table.start(back, hint, [](Index) { return false; }), hint);
  EXPECT_EQ(table.jumps(), 0u);
}

// Catches: a lookup that tries the current level only. The points after a change of level
// (denser ones, as in the next BRIO round) have recorded nothing yet where the jump lands; the
// entries there are of the level before.
TEST(JumpTable, AJumpFindsTheEntriesOfTheLevelBefore) {
  JumpTable table;
  table.clear();
  walk_along(table, 0.0, 0.0, 1.0, 4096);         // cells of side 1
  walk_along(table, 4096.0, 0.0, 1.0 / 4, 4096);  // on from there, 4 times as dense: cells of 1/4
  const double back[3] = {100.25, 0.0, 0.0};
  const Index t = table.start(back, hint, alive);
  EXPECT_EQ(table.jumps(), 1u);
  EXPECT_TRUE(t == 1100 || t == 1101) << t;
}

// Catches: undefined conversions of huge, infinite or NaN coordinates (UBSan), and a table that
// starts before it has any entry.
TEST(JumpTable, ExtremeCoordinatesGiveTheHint) {
  JumpTable table;
  table.clear();
  const double inf = std::numeric_limits<double>::infinity();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (const auto& p : {std::array<double, 3>{0, 0, 0}, std::array<double, 3>{1e300, -1e300, 0},
                        std::array<double, 3>{inf, -inf, nan}, std::array<double, 3>{0, 0, 0}}) {
    EXPECT_EQ(table.start(p.data(), hint, alive), hint);
    table.record(p.data(), 3, 4);
  }
  EXPECT_EQ(table.jumps(), 0u);
  EXPECT_GT(table.bytes(), 0u);
}

}  // namespace
