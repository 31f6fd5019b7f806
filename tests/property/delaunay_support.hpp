#pragma once
/// \file delaunay_support.hpp
/// Shared by the Delaunay property tests (tests/property/delaunay_*_test.cpp) and the regression
/// replay: budgets (fixed seeds, scaled iteration counts), counterexample files, one run through
/// the registry, and an exact brute-force verdict that does not use the checker.
///
/// Budgets. `MOLAR_PROP(Suite, Name, cases, max_size, (args))` is RC_GTEST_PROP with two changes:
/// - the seed is fixed (FNV-1a of "Suite/Name") unless RC_PARAMS sets `seed=`, so CI is
///   reproducible and `scripts/fuzz` gets fresh seeds by setting it;
/// - the number of cases is `cases` × scale unless RC_PARAMS sets `max_success=`; the scale is
///   MOLAR_PROPERTY_SCALE if set, else 0.25 under AddressSanitizer (about 3–5× slower), else 1.
/// Counterexamples. When MOLAR_COUNTEREXAMPLE_DIR is set, every failing evaluation of a cloud is
/// written to DIR/<Suite>.<Name>.xyz (overwritten: RapidCheck accepts each failing shrink, so the
/// last file written is the shrunk counterexample), with the seed and replay command as comments.
#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <gmpxx.h>
#include <gtest/gtest.h>
#include <rapidcheck.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "cgal_oracle.hpp"
#include "check_counts.hpp"
#include "molar/degeneracy/registry.hpp"
#include "molar/experiments/generators.hpp"
#include "molar/experiments/isolation.hpp"
#include "molar/experiments/run.hpp"
#include "molar/io/io.hpp"
#include "molar/triangulation/checker.hpp"

#if defined(__SANITIZE_ADDRESS__)
#define MOLAR_UNDER_ASAN 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define MOLAR_UNDER_ASAN 1
#endif
#endif
#ifndef MOLAR_UNDER_ASAN
#define MOLAR_UNDER_ASAN 0
#endif

namespace molar::test_support {

using experiments::Cloud;
using triangulation::DelaunayOptions;
using triangulation::DelaunayResult;
using triangulation::Outcome;
using triangulation::PointSet;
using triangulation::Tet;

inline std::string rc_params_env() {
  const char* e = std::getenv("RC_PARAMS");
  return e ? e : "";
}

inline double property_scale() {
  if (const char* s = std::getenv("MOLAR_PROPERTY_SCALE")) {
    const double v = std::atof(s);
    if (v > 0) return v;
  }
  return MOLAR_UNDER_ASAN ? 0.25 : 1.0;
}

inline std::uint64_t fnv1a(const std::string& s) {
  std::uint64_t h = 0xcbf29ce484222325ull;
  for (unsigned char c : s) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

/// The parameters a property runs with (see the file comment).
inline rc::detail::TestParams property_params(const std::string& id, int cases, int max_size) {
  rc::detail::TestParams p = rc::detail::configuration().testParams;
  const std::string env = rc_params_env();
  if (env.find("seed=") == std::string::npos) p.seed = fnv1a(id);
  if (env.find("max_success=") == std::string::npos)
    p.maxSuccess = std::max(1, static_cast<int>(std::lround(cases * property_scale())));
  if (env.find("max_size=") == std::string::npos) p.maxSize = max_size;
  return p;
}

/// The id of the running property, for counterexample files.
inline std::string& current_property() {
  static std::string id;
  return id;
}
inline std::uint64_t& current_seed() {
  static std::uint64_t s = 0;
  return s;
}

template <class Testable>
void check_gtest(Testable&& testable, int cases, int max_size) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  rc::detail::TestMetadata md;
  md.id = std::string(info->test_suite_name()) + "/" + info->name();
  md.description = info->name();
  const auto params = property_params(md.id, cases, max_size);
  current_property() = std::string(info->test_suite_name()) + "." + info->name();
  current_seed() = params.seed;
  const auto result = rc::detail::checkTestable(std::forward<Testable>(testable), md, params);
  if (!result.template is<rc::detail::SuccessResult>()) {
    std::ostringstream ss;
    rc::detail::printResultMessage(result, ss);
    FAIL() << ss.str() << "\nreplay: RC_PARAMS=\"seed=" << params.seed << " max_success=" << params.maxSuccess
           << "\" " << info->test_suite_name() << " --gtest_filter=" << md.id.substr(0, md.id.find('/'))
           << "." << info->name();
  }
}

#define MOLAR_PROP(Suite, Name, Cases, MaxSize, ArgList)                                                  \
  void molar_prop_##Suite##_##Name ArgList;                                                               \
  TEST(Suite, Name) { ::molar::test_support::check_gtest(&molar_prop_##Suite##_##Name, Cases, MaxSize); } \
  void molar_prop_##Suite##_##Name ArgList

/// Writes `c` to $MOLAR_COUNTEREXAMPLE_DIR/<property>.xyz (if the variable is set).
inline void record_counterexample(const Cloud& c, const std::string& why) {
  const char* dir = std::getenv("MOLAR_COUNTEREXAMPLE_DIR");
  if (!dir || !*dir) return;
  std::filesystem::create_directories(dir);
  const auto file = std::filesystem::path(dir) / (current_property() + ".xyz");
  std::ofstream os(file);
  os << "# counterexample of " << current_property() << "\n";
  std::istringstream lines(why);
  int count = 0;
  for (std::string l; std::getline(lines, l) && count < 12;)
    if (!l.empty()) os << "#   " << l.substr(0, 300) << "\n", ++count;
  os << "# rapidcheck seed " << current_seed() << "; replay: RC_PARAMS=\"seed=" << current_seed()
     << "\" <test binary> --gtest_filter=" << current_property() << "\n"
     << experiments::to_xyz(c);
}

/// Runs `body()`; on a failure (RC_ASSERT or an exception) records `c` and rethrows.
template <class F>
void recorded(const Cloud& c, F&& body) {
  try {
    body();
  } catch (const rc::detail::CaseResult& r) {
    if (r.type == rc::detail::CaseResult::Type::Failure) record_counterexample(c, r.description);
    throw;
  } catch (const std::exception& e) {
    record_counterexample(c, e.what());
    throw;
  }
}

/// What an isolated check ended in.
struct Isolated {
  enum class Kind { passed, failed, crashed, timeout } kind = Kind::passed;
  std::string message;  ///< the failure's description, or the signal
};

/// Runs `check()` in a child process (experiments::run_isolated, the experiment runner's own
/// isolation), so a crash or a hang of the code under test becomes an ordinary, shrinkable property
/// failure instead of killing the test binary. The child reports an RC_ASSERT failure or exception
/// as its payload.
template <class F>
Isolated isolated(F&& check, double timeout_seconds) {
  std::fflush(nullptr);
  const experiments::IsolatedRun run = experiments::run_isolated(
      [&](std::string& payload) {
        try {
          check();
          return 0;
        } catch (const rc::detail::CaseResult& r) {
          payload = r.description;
        } catch (const std::exception& e) {
          payload = std::string("exception: ") + e.what();
        }
        return 1;
      },
      {timeout_seconds, 0});
  using End = experiments::IsolatedRun::End;
  switch (run.end) {
    case End::timeout:
      return {Isolated::Kind::timeout, "did not terminate within " + std::to_string(timeout_seconds) + " s"};
    case End::crashed:
      return {Isolated::Kind::crashed,
              "crashed with signal " + std::to_string(run.signal) + " (" + strsignal(run.signal) + ")"};
    case End::fork_failed:
      return {Isolated::Kind::failed, "fork() failed"};
    case End::returned:
      break;
  }
  if (run.exit_code == 0) return {Isolated::Kind::passed, run.payload};
  return {Isolated::Kind::failed,
          run.payload.empty() ? "exit code " + std::to_string(run.exit_code) : run.payload};
}

/// One run through the registry, judged by the exact checker as the CLI does.
struct RunResult {
  bool degenerate = false;  ///< DegenerateInput was thrown
  std::string message;
  DelaunayResult result;
  Outcome outcome = Outcome::failed;  ///< checker's verdict, or failed when the core gave up
  triangulation::CheckReport report;
};

/// The run pipeline (experiments/run.hpp) unchecked, then this suite's own verdict: the checker on
/// the input points alone (a Steiner point's tetrahedra count against the mesh here), which the
/// brute-force verdict below mirrors.
inline RunResult run(const PointSet& points, const std::string& backend, const std::string& strategy,
                     triangulation::InsertionOrder order = triangulation::InsertionOrder::brio) {
  experiments::RunOptions o;
  o.delaunay.predicates = backend;
  o.delaunay.strategy = strategy;
  o.delaunay.order = order;
  o.check = false;
  RunResult x;
  const experiments::RunRecord rec = experiments::run_delaunay(points, "property", o, &x.result);
  if (rec.input_error) {
    x.degenerate = true;
    x.message = rec.input_error->reason;
    return x;
  }
  if (rec.outcome == Outcome::failed) {
    x.outcome = Outcome::failed;
    x.message = rec.failure;
    return x;
  }
  x.report = check_mesh_one_and_two_threads(points, x.result.tets, {}, x.result.neighbours);
  x.outcome = x.report.outcome;
  return x;
}

/// Every input index replaced by the smallest index of an equal point (duplicates merged as molar
/// and the oracle do, whatever the order), then canonical.
inline std::vector<Tet> canonical_by_first_occurrence(const PointSet& points, std::vector<Tet> tets) {
  std::map<std::tuple<double, double, double>, triangulation::Index> first;
  std::vector<triangulation::Index> rep(points.size());
  for (std::size_t i = 0; i < points.size(); ++i)
    rep[i] = first
                 .emplace(std::make_tuple(points[i][0], points[i][1], points[i][2]),
                          static_cast<triangulation::Index>(i))
                 .first->second;
  for (auto& t : tets)
    for (auto& v : t) v = v < rep.size() ? rep[v] : v;
  return io::canonical_tets(std::move(tets));
}

/// An exact verdict computed without the checker: global empty spheres instead of local faces, and
/// exact volume instead of adjacency. `structurally_valid`: every tetrahedron has in-range distinct
/// indices and positive exact orientation, no tetrahedron repeats, every input point is a vertex
/// or equal to one, and the exact volumes sum to the convex hull's (the sum over CGAL's
/// triangulation). `empty_spheres`: no input point strictly inside any tetrahedron's circumsphere.
struct BruteVerdict {
  bool structurally_valid = false;
  bool empty_spheres = false;
  bool valid_delaunay() const { return structurally_valid && empty_spheres; }
};

inline mpq_class six_volume(const PointSet& p, const Tet& t) {
  mpq_class d[3][3];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) d[r][c] = mpq_class(p[t[r + 1]][c]) - mpq_class(p[t[0]][c]);
  return d[0][0] * (d[1][1] * d[2][2] - d[1][2] * d[2][1]) -
         d[0][1] * (d[1][0] * d[2][2] - d[1][2] * d[2][0]) +
         d[0][2] * (d[1][0] * d[2][1] - d[1][1] * d[2][0]);
}

inline BruteVerdict brute_force_verdict(const PointSet& points, const std::vector<Tet>& tets) {
  using K = CGAL::Exact_predicates_inexact_constructions_kernel;
  BruteVerdict v;
  const std::size_t n = points.size();
  auto P = [&](triangulation::Index i) { return K::Point_3(points[i][0], points[i][1], points[i][2]); };
  std::set<Tet> seen;
  std::vector<char> used(n, 0);
  bool ok = true;
  for (const Tet& t : tets) {
    for (auto i : t) ok = ok && i < n;
    if (!ok) break;
    Tet s = t;
    std::sort(s.begin(), s.end());
    ok = ok && std::adjacent_find(s.begin(), s.end()) == s.end() && seen.insert(s).second;
    ok = ok && CGAL::orientation(P(t[0]), P(t[1]), P(t[2]), P(t[3])) == CGAL::POSITIVE;
    for (auto i : t) used[i] = 1;
  }
  if (ok) {
    std::set<std::tuple<double, double, double>> vertex_points;
    for (std::size_t i = 0; i < n; ++i)
      if (used[i]) vertex_points.emplace(points[i][0], points[i][1], points[i][2]);
    for (std::size_t i = 0; i < n && ok; ++i)
      ok = used[i] || vertex_points.count({points[i][0], points[i][1], points[i][2]});
  }
  if (ok) {
    mpq_class sum = 0, hull = 0;
    for (const Tet& t : tets) sum += six_volume(points, t);
    for (const Tet& t : cgal_delaunay(points)) hull += abs(six_volume(points, t));
    ok = sum == hull;
  }
  v.structurally_valid = ok;
  bool empty = true;
  for (const Tet& t : tets) {
    if (!empty) break;
    bool in_range = true;
    for (auto i : t) in_range = in_range && i < n;
    if (!in_range) continue;
    const K::Point_3 a = P(t[0]), b = P(t[1]), c = P(t[2]), d = P(t[3]);
    if (CGAL::orientation(a, b, c, d) == CGAL::COPLANAR) continue;
    for (std::size_t i = 0; i < n && empty; ++i)
      empty = CGAL::side_of_bounded_sphere(a, b, c, d, P(static_cast<triangulation::Index>(i))) !=
              CGAL::ON_BOUNDED_SIDE;
  }
  v.empty_spheres = empty;
  return v;
}

}  // namespace molar::test_support
