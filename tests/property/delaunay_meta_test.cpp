// Meta-properties: the property suite has teeth.
// (1) RapidCheck, run on "floating + none is always valid-delaunay" over the near-degenerate
//     generators, finds a counterexample within the CI budget and shrinks it (by removing points)
//     to at most a few dozen points.
// (2) A deliberately broken predicate backend — `adaptive` whose insphere answers zero, or the
//     wrong sign, whenever the determinant is small relative to the coordinates — driven through
//     the real Watson core with `symbolic` is caught by the exact properties (checker or CGAL),
//     while the unbroken backend passes the very same cases.
#include "delaunay_support.hpp"
#include "molar/degeneracy/registry_entry.hpp"
#include "molar/predicates/adaptive.hpp"
#include "molar/predicates/determinants.hpp"

namespace {

using namespace molar;
using namespace molar::test_support;
namespace xp = molar::experiments;
using predicates::Sign;

/// Parameters for a search that is expected to fail: fixed seed, not scaled down under ASan
/// (RapidCheck stops at the first failure, so the budget is only spent if nothing is found).
rc::detail::TestParams search_params(const std::string& id, int cases, int max_size) {
  rc::detail::TestParams p;
  p.seed = fnv1a(id);
  p.maxSuccess = cases;
  p.maxSize = max_size;
  return p;
}

/// A listener that stays silent: the failures searched for here are expected, and must not end
/// up in RapidCheck's "had failures, to reproduce…" summary at exit.
struct QuietListener : rc::detail::TestListener {
  void onTestCaseFinished(const rc::detail::CaseDescription&) override {}
  void onShrinkTried(const rc::detail::CaseDescription&, bool) override {}
  void onTestFinished(const rc::detail::TestMetadata&, const rc::detail::TestResult&) override {}
};

template <class Property>
rc::detail::TestResult search(const std::string& id, Property&& prop, int cases, int max_size) {
  rc::detail::TestMetadata md;
  md.id = id;
  md.description = id;
  current_property() = id;
  current_seed() = fnv1a(id);
  QuietListener quiet;
  return rc::detail::checkProperty(rc::detail::toProperty(std::forward<Property>(prop)), md,
                                   search_params(id, cases, max_size), quiet);
}

/// Searches "floating + none is always valid-delaunay" over near-degenerate clouds of at least
/// `min_points` points; returns the shrunk counterexample and checks what the meta-property claims.
void floating_none_search(const std::string& id, std::size_t min_points) {
  std::optional<Cloud> last_failing;
  std::size_t first_failing_size = 0;
  const auto result = search(
      id,
      [&] {
        const Cloud c = *xp::gen_cloud(xp::near_degenerate_kinds, 3000, {}, min_points);
        const RunResult x = run(c.points, "floating", "none");
        if (x.outcome != triangulation::Outcome::valid_delaunay) {
          // RapidCheck accepts every failing shrink, so the last failing case is the shrunk one.
          if (!last_failing) first_failing_size = c.size();
          last_failing = c;
          record_counterexample(
              c, std::string("floating/none: ") +
                     (x.degenerate ? "degenerate-input" : std::string(triangulation::to_string(x.outcome))));
        }
        RC_ASSERT(x.outcome == triangulation::Outcome::valid_delaunay);
      },
      400, 100);
  ASSERT_TRUE(result.is<rc::detail::FailureResult>()) << "no counterexample for floating + none was found";
  ASSERT_TRUE(last_failing.has_value());
  const Cloud& c = *last_failing;
  std::cout << id << ": " << c.recipe << ", " << first_failing_size << " -> " << c.size() << " points after "
            << result.get<rc::detail::FailureResult>().numSuccess << " passing cases\n"
            << xp::to_xyz(c);
  EXPECT_GE(first_failing_size, min_points);
  EXPECT_LE(c.size(), 48u) << "shrinking left more than a few dozen points";
  // The shrunk set still fails for floating/none, and is fine for an exact backend with symbolic.
  EXPECT_NE(run(c.points, "floating", "none").outcome, triangulation::Outcome::valid_delaunay);
  EXPECT_EQ(run(c.points, "adaptive", "symbolic").outcome, triangulation::Outcome::valid_delaunay);
}

TEST(DelaunayMeta, FloatingNoneCounterexampleIsFoundAndShrunk) {
  floating_none_search("DelaunayMeta.FloatingNoneCounterexampleIsFoundAndShrunk", 5);
}

TEST(DelaunayMeta, FloatingNoneCounterexampleShrinksFromHundredsOfPoints) {
  // Clouds of 300 points and more: shrinking by removal must still end at a few dozen.
  floating_none_search("DelaunayMeta.FloatingNoneCounterexampleShrinksFromHundredsOfPoints", 300);
}

/// Magnitude of insphere's terms: (largest coordinate difference to e)^5 bounds each of its
/// monomials up to a constant, so |det| below 1e-8 of it is "near-degenerate".
double insphere_scale(const double* a, const double* b, const double* c, const double* d, const double* e) {
  double m = 0;
  for (const double* p : {a, b, c, d})
    for (int k = 0; k < 3; ++k) m = std::max(m, std::abs(p[k] - e[k]));
  return m * m * m * m * m;
}

/// `adaptive` except that insphere says zero for near-degenerate inputs (a wrong zero).
struct ZeroWhenSmall : predicates::Adaptive {
  static constexpr std::string_view name = "broken-zero";
  static Sign insphere(const double* a, const double* b, const double* c, const double* d,
                       const double* e) noexcept {
    const double det = predicates::det::insphere<double>(a, b, c, d, e);
    if (std::abs(det) < 1e-8 * insphere_scale(a, b, c, d, e)) return Sign::zero;
    return predicates::Adaptive::insphere(a, b, c, d, e);
  }
};

/// `adaptive` except that insphere flips its sign for near-degenerate inputs (a wrong sign).
struct FlipWhenSmall : predicates::Adaptive {
  static constexpr std::string_view name = "broken-flip";
  static Sign insphere(const double* a, const double* b, const double* c, const double* d,
                       const double* e) noexcept {
    const Sign s = predicates::Adaptive::insphere(a, b, c, d, e);
    const double det = predicates::det::insphere<double>(a, b, c, d, e);
    if (s != Sign::zero && std::abs(det) < 1e-8 * insphere_scale(a, b, c, d, e)) return -s;
    return s;
  }
};

// The test doubles join the registry the way any new backend would: one file, one registry line.
const bool zero_registered = degeneracy::register_backend(
    degeneracy::backend_entry<ZeroWhenSmall>("test double: adaptive with insphere zero near degeneracy"));
const bool flip_registered = degeneracy::register_backend(
    degeneracy::backend_entry<FlipWhenSmall>("test double: adaptive with insphere flipped near degeneracy"));

/// The exact-backend properties (valid-delaunay, CGAL's .tets) for backend B, chosen by name
/// through the registry as the command line does.
template <class B>
rc::detail::TestResult exact_properties_with(const std::string& id) {
  return search(
      id,
      [] {
        const Cloud c = *xp::gen_any_cloud(1000);
        recorded(c, [&] {
          triangulation::DelaunayOptions o;
          o.predicates = std::string(B::name);
          o.strategy = "symbolic";
          triangulation::DelaunayResult r;
          try {
            r = degeneracy::triangulate(c.points, o);
          } catch (const degeneracy::DegenerateInput& e) {
            RC_FAIL(std::string("DegenerateInput on a 3D set: ") + e.what());
          }
          RC_ASSERT(r.outcome != triangulation::Outcome::failed);
          const auto report = triangulation::check_mesh(c.points, r.tets, {}, r.neighbours);
          RC_ASSERT(report.outcome == triangulation::Outcome::valid_delaunay);
          RC_ASSERT(io::canonical_tets(r.tets) == cgal_delaunay(c.points));
        });
      },
      150, 100);
}

TEST(DelaunayMeta, TestDoublesAreInTheRegistry) {
  ASSERT_TRUE(zero_registered && flip_registered);
  const auto* e = degeneracy::find_backend("broken-zero");
  ASSERT_NE(e, nullptr);
  EXPECT_TRUE(e->is_exact);  // inherited from Adaptive::is_exact, not a string test on the name
  EXPECT_THROW(degeneracy::register_backend(degeneracy::backend_entry<ZeroWhenSmall>("again")),
               std::invalid_argument);
}

TEST(DelaunayMeta, BrokenZeroInsphereIsCaught) {
  const auto broken = exact_properties_with<ZeroWhenSmall>("DelaunayMeta.BrokenZeroInsphere");
  EXPECT_TRUE(broken.is<rc::detail::FailureResult>()) << "a wrongly zero insphere went unnoticed";
}

TEST(DelaunayMeta, BrokenFlippedInsphereIsCaught) {
  const auto broken = exact_properties_with<FlipWhenSmall>("DelaunayMeta.BrokenFlippedInsphere");
  EXPECT_TRUE(broken.is<rc::detail::FailureResult>()) << "a wrongly signed insphere went unnoticed";
}

TEST(DelaunayMeta, UnbrokenBackendPassesTheSameCases) {
  // Same ids, hence same seeds and cases as the broken runs: the failures are the predicate's.
  for (const char* id : {"DelaunayMeta.BrokenZeroInsphere", "DelaunayMeta.BrokenFlippedInsphere"}) {
    const auto ok = exact_properties_with<predicates::Adaptive>(id);
    EXPECT_TRUE(ok.is<rc::detail::SuccessResult>()) << id;
  }
}

}  // namespace
