// The slice file format (tooth/slices.hpp): round trip, and every validation rule triggered by an
// input that breaks it, with the error naming the slice and the contour.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <string>

#include "molar/io/io.hpp"
#include "molar/tooth/slices.hpp"

namespace molar::tooth {
namespace {

std::vector<Point2> square(double cx, double cy, double half) {
  return {{cx - half, cy - half}, {cx + half, cy - half}, {cx + half, cy + half}, {cx - half, cy + half}};
}

SliceSet good_set() {
  SliceSet set;
  set.source = "unit test";
  Slice a;
  a.height = 0.5;
  a.contours.push_back({Boundary::enamel, square(0, 0, 5)});
  a.contours.push_back({Boundary::dentine, square(0, 0, 4)});
  a.contours.push_back({Boundary::pulp, square(-1, 0, 1)});
  a.contours.push_back({Boundary::pulp, square(2, 0, 0.5)});
  Slice b;
  b.height = 1.5;
  b.contours.push_back({Boundary::enamel, square(0, 0, 5)});
  b.contours.push_back({Boundary::enamel, square(0, 0, 1)});  // a hole (fossa)
  set.slices = {a, b};
  return set;
}

/// Expects parse_slices(text) to fail with an InputError whose message is exactly `message` (so
/// that a different error — any input error names a contour — cannot pass) and holds every needle.
void expect_error(const std::string& text, const std::string& message,
                  const std::vector<std::string>& needles = {}) {
  try {
    parse_slices(text, "test.json");
    ADD_FAILURE() << "accepted:\n" << text.substr(0, 400);
  } catch (const io::InputError& e) {
    const std::string what = e.what();
    EXPECT_EQ(what, message);
    EXPECT_EQ(what.rfind("test.json:", 0), 0u) << what;
    for (const auto& n : needles)
      EXPECT_NE(what.find(n), std::string::npos) << "\"" << n << "\" not in: " << what;
  }
}

std::string with_contour(const std::string& boundary, const std::string& points, double height = 0.0) {
  return R"({"format": "molar-slices", "version": 1, "units": "mm", "slices": [{"height": )" +
         std::to_string(height) + R"(, "contours": [{"boundary": ")" + boundary + R"(", "points": )" +
         points + "}]}]}";
}

TEST(ToothSlices, RoundTripIsExact) {
  SliceSet set = good_set();
  set.slices[0].contours[0].points[0] = {-5.000000000000001, -4.9999999999999991};
  set.frame.origin = {0.1, 0.2, 1.0 / 3.0};
  const SliceSet back = parse_slices(slices_to_json(set), "round trip");
  ASSERT_EQ(back.slices.size(), set.slices.size());
  EXPECT_EQ(back.source, set.source);
  EXPECT_EQ(back.frame.origin, set.frame.origin);
  for (std::size_t s = 0; s < set.slices.size(); ++s) {
    EXPECT_EQ(back.slices[s].height, set.slices[s].height);
    ASSERT_EQ(back.slices[s].contours.size(), set.slices[s].contours.size());
    for (std::size_t c = 0; c < set.slices[s].contours.size(); ++c) {
      EXPECT_EQ(back.slices[s].contours[c].boundary, set.slices[s].contours[c].boundary);
      EXPECT_EQ(back.slices[s].contours[c].points, set.slices[s].contours[c].points);
    }
  }
}

TEST(ToothSlices, ClosedSquareIsAccepted) {
  const auto set = parse_slices(with_contour("pulp", "[[0,0],[1,0],[1,1],[0,1],[0,0]]"), "ok.json");
  ASSERT_EQ(set.slices.size(), 1u);
  EXPECT_EQ(set.slices[0].contours[0].points.size(), 4u);
  EXPECT_DOUBLE_EQ(signed_area(set.slices[0].contours[0].points), 1.0);
  EXPECT_DOUBLE_EQ(perimeter(set.slices[0].contours[0].points), 4.0);
}

TEST(ToothSlices, OpenContourIsRejected) {
  expect_error(
      with_contour("enamel", "[[0,0],[1,0],[1,1],[0,1]]"),
      "test.json: slice 0 (height 0), contour 0 (enamel): not closed (the last point must repeat the first)",
      {"slice 0", "contour 0 (enamel)", "not closed"});
}

TEST(ToothSlices, SelfIntersectingContourIsRejected) {
  // A bow tie.
  expect_error(with_contour("dentine", "[[0,0],[1,1],[1,0],[0,1],[0,0]]"),
               "test.json: slice 0 (height 0), contour 0 (dentine): self-intersecting",
               {"slice 0", "contour 0 (dentine)", "self-intersecting"});
}

TEST(ToothSlices, DegenerateContoursAreRejected) {
  expect_error(with_contour("pulp", "[[0,0],[1,0],[0,0]]"),
               "test.json: slice 0 (height 0), contour 0 (pulp): fewer than 3 vertices",
               {"contour 0 (pulp)", "fewer than 3"});
  expect_error(with_contour("pulp", "[[0,0],[1,0],[1,0],[0,1],[0,0]]"),
               "test.json: slice 0 (height 0), contour 0 (pulp): vertex 1 repeats the next vertex",
               {"contour 0 (pulp)", "repeats"});
  expect_error(with_contour("pulp", "[[0,0],[1,0],[2,0],[0,0]]"),
               "test.json: slice 0 (height 0), contour 0 (pulp): self-intersecting", {"contour 0 (pulp)"});
  expect_error(with_contour("pulp", "[[0,0],[1,0],[1,1e999],[0,0]]"),
               "test.json: malformed JSON: [json.exception.out_of_range.406] number overflow parsing '1e999'",
               {"test.json"});
}

TEST(ToothSlices, HeightsMustStrictlyIncrease) {
  SliceSet set = good_set();
  set.slices[1].height = 0.5;
  try {
    validate_slices(set, "equal.json");
    ADD_FAILURE() << "equal heights accepted";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("slice 1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("strictly increase"), std::string::npos) << e.what();
    EXPECT_EQ(
        std::string(e.what()),
        "equal.json: slice 1 (height 0.5): heights must strictly increase (previous slice 0 (height 0.5))");
  }
  set.slices[1].height = 0.4;
  expect_error(
      slices_to_json(set),
      "test.json: slice 1 (height 0.4): heights must strictly increase (previous slice 0 (height 0.5))",
      {"slice 1", "strictly increase"});
}

TEST(ToothSlices, CrossingContoursAreRejected) {
  SliceSet set = good_set();
  set.slices[0].contours[3].points = square(3.9, 0, 0.5);  // pulp crossing the dentine
  expect_error(slices_to_json(set),
               "test.json: slice 0 (height 0.5), contour 3 (pulp): crosses or touches contour 1 (dentine)",
               {"slice 0", "contour 3 (pulp)", "crosses or touches contour 1 (dentine)"});
  set = good_set();
  set.slices[0].contours[3].points = square(-0.5, 0, 0.5);  // two pulp contours overlapping
  expect_error(slices_to_json(set),
               "test.json: slice 0 (height 0.5), contour 3 (pulp): crosses or touches contour 2 (pulp)",
               {"slice 0", "contour 3 (pulp)", "crosses or touches contour 2 (pulp)"});
}

// Contours that only touch — along an edge, or at one vertex — are as invalid as crossing ones, and
// the sweep must find them exactly (an edge whose x-interval ends where another's starts is still
// active there).
TEST(ToothSlices, TouchingContoursAreRejected) {
  SliceSet set = good_set();  // pulp 2 is [-2, 0] × [-1, 1]
  set.slices[0].contours[3].points = {{0, -0.5}, {1, -0.5}, {1, 0.5}, {0, 0.5}};  // shares part of x = 0
  expect_error(slices_to_json(set),
               "test.json: slice 0 (height 0.5), contour 3 (pulp): crosses or touches contour 2 (pulp)");
  set.slices[0].contours[3].points = {{0, 1}, {1, 1}, {1, 2}, {0, 2}};  // one common vertex (0, 1)
  expect_error(slices_to_json(set),
               "test.json: slice 0 (height 0.5), contour 3 (pulp): crosses or touches contour 2 (pulp)");
  set.slices[0].contours[3].points = {{1e-300, 1}, {1, 1}, {1, 2}, {1e-300, 2}};  // apart by 1e-300
  EXPECT_NO_THROW(parse_slices(slices_to_json(set), "apart.json"));
}

TEST(ToothSlices, NestingFollowsTheMaterials) {
  SliceSet set = good_set();
  set.slices[0].contours[3].points = square(6, 6, 0.5);  // pulp outside dentine and enamel
  expect_error(slices_to_json(set),
               "test.json: slice 0 (height 0.5), contour 3 (pulp): pulp contour lies outside the dentine",
               {"slice 0", "contour 3 (pulp)", "outside the dentine"});
  set = good_set();
  set.slices[0].contours[1].points = square(0, 0, 6);  // dentine around the enamel
  expect_error(
      slices_to_json(set),
      "test.json: slice 0 (height 0.5), contour 1 (dentine): dentine contour lies outside the enamel",
      {"slice 0", "contour", "outside the enamel"});
  set = good_set();
  set.slices[1].contours.push_back(
      {Boundary::dentine, square(0, 0, 0.5)});  // dentine inside the enamel's hole
  expect_error(
      slices_to_json(set),
      "test.json: slice 1 (height 1.5), contour 2 (dentine): dentine contour lies outside the enamel",
      {"slice 1", "contour 2 (dentine)", "outside the enamel"});
  // A pulp contour inside the enamel but outside the dentine: only the dentine rule can catch it
  // (dropping the pulp-in-dentine check would let it through the enamel check).
  set = good_set();
  set.slices[0].contours[3].points = square(4.5, 4.5, 0.2);
  expect_error(slices_to_json(set),
               "test.json: slice 0 (height 0.5), contour 3 (pulp): pulp contour lies outside the dentine",
               {"contour 3 (pulp)", "outside the dentine"});
  // Pulp without dentine but inside enamel is consistent ("where both exist").
  set = good_set();
  set.slices[1].contours.push_back({Boundary::pulp, square(3, 3, 0.5)});
  EXPECT_NO_THROW(parse_slices(slices_to_json(set), "pulp in enamel"));
}

TEST(ToothSlices, MalformedFilesNameTheLine) {
  try {
    parse_slices(
        "{\n  \"format\": \"molar-slices\",\n  \"version\": 1,\n  \"slices\": [\n    {\"height\": 1,,}\n",
        "bad.json");
    ADD_FAILURE();
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.line(), 5u) << e.what();
  }
  expect_error(R"({"format": "other", "version": 1, "slices": []})",
               "test.json:1: not a molar slice file (expected \"format\": \"molar-slices\")",
               {"not a molar slice file"});
  expect_error(R"({"format": "molar-slices", "version": 2, "slices": []})",
               "test.json: unsupported version 2 (this molar reads version 1)", {"unsupported version 2"});
  expect_error(R"({"format": "molar-slices", "version": 1, "slices": []})", "test.json: no slices",
               {"no slices"});
  expect_error(R"({"format": "molar-slices", "version": 1, "units": "inch", "slices": []})",
               "test.json: units must be \"mm\", not \"inch\"", {"units"});
  expect_error(
      with_contour("cementum", "[[0,0],[1,0],[1,1],[0,0]]"),
      "test.json: slice 0 (height 0), contour 0: unknown boundary \"cementum\" (enamel, dentine or pulp)",
      {"slice 0", "contour 0", "unknown boundary"});
  expect_error(
      R"({"format": "molar-slices", "version": 1, "frame": {"origin": [0,0,0], "u": [1,0,0], "v": [0,0,1], "axis": [0,1,0]}, "slices": []})",
      "test.json: frame: u, v, axis must be orthonormal and right-handed", {"right-handed"});
}

// Wrong field types gave raw nlohmann messages ("[json.exception.type_error.302] type must be
// string, but is number") naming neither file nor field; a version of 4294967297 was read as 1
// through get<int>(); a contour at 1e308 passed validation and failed later in the fit with
// "singular fit" naming nothing.
TEST(ToothSlices, FieldTypesAndValuesNameFileAndField) {
  expect_error(R"({"format": 7, "version": 1, "slices": []})",
               "test.json: field \"format\" must be the string \"molar-slices\", not 7");
  expect_error(R"({"format": "molar-slices", "version": 4294967297, "slices": []})",
               "test.json: unsupported version 4294967297 (this molar reads version 1)");
  expect_error(R"({"format": "molar-slices", "version": -1, "slices": []})",
               "test.json: unsupported version -1 (this molar reads version 1)");
  expect_error(R"({"format": "molar-slices", "version": 1, "units": 3, "slices": []})",
               "test.json: field \"units\" must be a string, not 3");
  expect_error(R"({"format": "molar-slices", "version": 1, "source": [1], "slices": []})",
               "test.json: field \"source\" must be a string, not [1]");
  expect_error(
      with_contour("enamel", "[[1e308,1e308],[1.0000001e308,1e308],[1e308,1.0000001e308],[1e308,1e308]]"),
      "test.json: slice 0 (height 0), contour 0 (enamel): area or perimeter is not finite (coordinates too "
      "large for double arithmetic)");
  // A contour far out but small enough for double arithmetic is valid.
  EXPECT_NO_THROW(parse_slices(
      with_contour("enamel",
                   "[[1e150,1e150],[1.0000000001e150,1e150],[1e150,1.0000000001e150],[1e150,1e150]]"),
      "far.json"));
}

TEST(ToothSlices, ReadsAndWritesFiles) {
  const auto file =
      std::filesystem::temp_directory_path() / ("molar_tooth_slices_" + std::to_string(::getpid()) + ".json");
  write_slices(file, good_set());
  const SliceSet back = read_slices(file);
  EXPECT_EQ(back.contour_count(), good_set().contour_count());
  EXPECT_EQ(back.point_count(), good_set().point_count());
  std::filesystem::remove(file);
  EXPECT_THROW(read_slices(file), io::InputError);
}

TEST(ToothSlices, FrameMapsToWorld) {
  SliceFrame f;
  f.origin = {1, 2, 3};
  f.u = {0, 1, 0};
  f.v = {0, 0, 1};
  f.axis = {1, 0, 0};
  const auto p = f.to_world(0.5, 0.25, 2.0);
  EXPECT_EQ(p, (std::array<double, 3>{3.0, 2.5, 3.25}));
}

}  // namespace
}  // namespace molar::tooth
