#include "molar/tooth/quality.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace molar::tooth {

namespace {

constexpr double degrees = 180.0 / std::numbers::pi;
constexpr double infinity = std::numeric_limits<double>::infinity();

Vec3 sub(const Vec3& a, const Vec3& b) noexcept { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
Vec3 cross(const Vec3& a, const Vec3& b) noexcept {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}
double dot(const Vec3& a, const Vec3& b) noexcept { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double norm(const Vec3& a) noexcept { return std::sqrt(dot(a, a)); }

/// Per face (opposite vertex 0..3), the vertex triple whose right-hand normal points outward when
/// det[v1−v0, v2−v0, v3−v0] > 0.
constexpr std::array<std::array<int, 3>, 4> outward_faces{{{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}}};
/// Per edge (tet_edges order), the two vertices not on it: the edge's faces are opposite them.
constexpr std::array<std::array<int, 2>, 6> edge_faces{{{2, 3}, {1, 3}, {1, 2}, {0, 3}, {0, 2}, {0, 1}}};

}  // namespace

TetQuality tet_quality(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) noexcept {
  const std::array<const Vec3*, 4> p{&p0, &p1, &p2, &p3};
  TetQuality q;

  std::array<double, 6> len2;
  for (int e = 0; e < 6; ++e) {
    const Vec3 d = sub(*p[tet_edges[e][1]], *p[tet_edges[e][0]]);
    len2[e] = dot(d, d);
  }
  const Vec3 e1 = sub(p1, p0), e2 = sub(p2, p0), e3 = sub(p3, p0);
  const double det = dot(e1, cross(e2, e3));
  q.volume = det / 6.0;

  // Outward normals (twice the face areas in length); π minus the angle between two of them is the
  // interior dihedral angle. atan2 of |n×m| and −n·m keeps slivers' angles near 0° and 180° accurate
  // where acos of a cosine near ±1 would lose half the digits.
  std::array<Vec3, 4> n;
  double normal_sum = 0;  // twice the surface area
  for (int f = 0; f < 4; ++f) {
    const auto& v = outward_faces[f];
    n[f] = cross(sub(*p[v[1]], *p[v[0]]), sub(*p[v[2]], *p[v[0]]));
    normal_sum += norm(n[f]);
  }
  q.min_dihedral = 180.0;
  q.max_dihedral = 0.0;
  for (int e = 0; e < 6; ++e) {
    const Vec3& a = n[edge_faces[e][0]];
    const Vec3& b = n[edge_faces[e][1]];
    const double angle = std::atan2(norm(cross(a, b)), -dot(a, b)) * degrees;
    q.dihedral[e] = angle;
    q.min_dihedral = std::min(q.min_dihedral, angle);
    q.max_dihedral = std::max(q.max_dihedral, angle);
  }

  const double lmax2 = *std::max_element(len2.begin(), len2.end());
  const double lmin2 = *std::min_element(len2.begin(), len2.end());
  q.edge_ratio = lmin2 > 0 ? std::sqrt(lmax2 / lmin2) : infinity;

  const double adet = std::fabs(det);
  if (adet > 0) {
    // Circumcentre relative to p0: (|e1|² e2×e3 + |e2|² e3×e1 + |e3|² e1×e2) / (2 det), so
    // R = |that numerator| / (2|det|); inradius r = 3V / area = |det| / normal_sum.
    const Vec3 a = cross(e2, e3), b = cross(e3, e1), c = cross(e1, e2);
    const double l1 = dot(e1, e1), l2 = dot(e2, e2), l3 = dot(e3, e3);
    const Vec3 num{l1 * a[0] + l2 * b[0] + l3 * c[0], l1 * a[1] + l2 * b[1] + l3 * c[1],
                   l1 * a[2] + l2 * b[2] + l3 * c[2]};
    const double circumradius = norm(num) / (2.0 * adet);
    const double inradius = adet / normal_sum;
    q.radius_ratio = circumradius / (3.0 * inradius);
    q.aspect_ratio = std::sqrt(lmax2) / (2.0 * std::sqrt(6.0) * inradius);
  } else {
    q.radius_ratio = infinity;
    q.aspect_ratio = infinity;
  }

  // Scaled Jacobian: det is the same at every corner, so the corner whose three edges (indices in
  // tet_edges order) have the largest length product gives the smallest ratio. Verdict bounds the
  // product below by |det|; the √2 makes the regular tetrahedron 1.
  constexpr std::array<std::array<int, 3>, 4> corner_edges{{{0, 1, 2}, {0, 3, 4}, {1, 3, 5}, {2, 4, 5}}};
  double product2 = 0;
  for (const auto& c : corner_edges) product2 = std::max(product2, len2[c[0]] * len2[c[1]] * len2[c[2]]);
  const double product = std::max(std::sqrt(product2), adet);
  q.scaled_jacobian = product > 0 ? std::numbers::sqrt2 * det / product : 0.0;
  return q;
}

double verdict_min_angle(const Vec3& p0, const Vec3& p1, const Vec3& p2, const Vec3& p3) noexcept {
  const Vec3 ab = sub(p1, p0), ad = sub(p3, p0), bc = sub(p2, p1), cd = sub(p3, p2);
  const std::array<Vec3, 4> n{cross(ab, bc), cross(ab, ad), cross(ad, cd), cross(bc, cd)};
  double smallest = std::numbers::pi;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) {
      const double c = dot(n[i], n[j]) / (norm(n[i]) * norm(n[j]));
      smallest = std::min(smallest, std::acos(std::clamp(c, -1.0, 1.0)));
    }
  return smallest * degrees;
}

TetQuality tet_quality(const triangulation::MeshData& mesh, std::size_t t) noexcept {
  const auto& tet = mesh.tets[t];
  auto at = [&](int i) {
    const double* x = mesh.points[tet[i]];
    return Vec3{x[0], x[1], x[2]};
  };
  return tet_quality(at(0), at(1), at(2), at(3));
}

namespace {

std::string label_name(int code) {
  if (code >= 0 && code <= 3) return std::string(material_name(static_cast<Material>(code)));
  return "label " + std::to_string(code);
}

MaterialQuality empty_summary(int code, std::string name) {
  MaterialQuality m;
  m.code = code;
  m.name = std::move(name);
  m.min_dihedral = 180.0;
  m.max_dihedral = 0.0;
  m.min_scaled_jacobian = infinity;
  return m;
}

void add(MaterialQuality& m, const TetQuality& q) noexcept {
  ++m.tets;
  if (q.volume <= 0) ++m.inverted;
  m.volume += q.volume;
  m.min_dihedral = std::min(m.min_dihedral, q.min_dihedral);
  m.max_dihedral = std::max(m.max_dihedral, q.max_dihedral);
  if (q.min_dihedral < 5.0) ++m.below_5;
  if (q.max_dihedral > 175.0) ++m.above_175;
  m.min_scaled_jacobian = std::min(m.min_scaled_jacobian, q.scaled_jacobian);
  for (double a : q.dihedral) {
    const int bin = std::clamp(static_cast<int>(a / dihedral_bin_width), 0, dihedral_bins - 1);
    ++m.dihedral_histogram[bin];
  }
}

/// Nearest-rank percentiles of [first, last), reordering it.
void set_percentiles(MaterialQuality& m, double* first, double* last) {
  const auto n = static_cast<std::size_t>(last - first);
  if (n == 0) {
    m.min_dihedral = m.max_dihedral = m.min_scaled_jacobian = 0.0;
    m.radius_ratio_percentiles = {0, 0, 0};
    return;
  }
  for (std::size_t i = 0; i < 3; ++i) {
    const double rank = std::ceil(radius_ratio_percentile_levels[i] / 100.0 * static_cast<double>(n));
    const std::size_t k = std::clamp<std::size_t>(static_cast<std::size_t>(rank), 1, n) - 1;
    std::nth_element(first, first + k, last);
    m.radius_ratio_percentiles[i] = first[k];
  }
}

}  // namespace

QualityReport quality(const triangulation::MeshData& mesh) {
  const std::size_t n = mesh.tets.size();
  const bool labelled = !mesh.labels.empty();
  if (labelled && mesh.labels.size() != n)
    throw std::invalid_argument("quality: " + std::to_string(mesh.labels.size()) + " labels for " +
                                std::to_string(n) + " tetrahedra");

  // Materials present, ascending, and each tetrahedron's slot; the radius ratios are stored by slot
  // in contiguous ranges so each material's percentiles are selections within its range.
  std::vector<int> codes;
  if (labelled) {
    for (int c : mesh.labels)
      if (std::find(codes.begin(), codes.end(), c) == codes.end()) codes.push_back(c);
    std::sort(codes.begin(), codes.end());
  }
  auto slot_of = [&](std::size_t t) -> std::size_t {
    if (!labelled) return 0;
    return static_cast<std::size_t>(std::lower_bound(codes.begin(), codes.end(), mesh.labels[t]) -
                                    codes.begin());
  };
  const std::size_t slots = std::max<std::size_t>(codes.size(), 1);
  std::vector<std::size_t> offset(slots + 1, 0);
  for (std::size_t t = 0; t < n; ++t) ++offset[slot_of(t) + 1];
  for (std::size_t s = 0; s < slots; ++s) offset[s + 1] += offset[s];
  std::vector<std::size_t> fill(offset.begin(), offset.end() - 1);

  QualityReport report;
  for (int c : codes) report.materials.push_back(empty_summary(c, label_name(c)));
  report.total = empty_summary(-1, "total");
  std::vector<double> ratios(n);
  for (std::size_t t = 0; t < n; ++t) {
    const TetQuality q = tet_quality(mesh, t);
    const std::size_t s = slot_of(t);
    if (labelled) add(report.materials[s], q);
    add(report.total, q);
    ratios[fill[s]++] = q.radius_ratio;
  }
  for (std::size_t s = 0; s < report.materials.size(); ++s)
    set_percentiles(report.materials[s], ratios.data() + offset[s], ratios.data() + offset[s + 1]);
  set_percentiles(report.total, ratios.data(), ratios.data() + n);
  return report;
}

QualityReport quality(const MaterialMesh& mesh) { return quality(mesh.mesh); }

namespace {

nlohmann::json number(double v) {
  if (std::isfinite(v)) return v;
  if (std::isnan(v)) return "nan";
  return v > 0 ? "inf" : "-inf";
}

double number(const nlohmann::json& j) {
  if (j.is_number()) return j.get<double>();
  const auto s = j.get<std::string>();
  if (s == "inf") return infinity;
  if (s == "-inf") return -infinity;
  if (s == "nan") return std::numeric_limits<double>::quiet_NaN();
  throw std::invalid_argument("quality report: '" + s + "' is not a number");
}

nlohmann::json summary_json(const MaterialQuality& m) {
  return {{"code", m.code},
          {"name", m.name},
          {"tets", m.tets},
          {"inverted", m.inverted},
          {"volume", number(m.volume)},
          {"min_dihedral", number(m.min_dihedral)},
          {"max_dihedral", number(m.max_dihedral)},
          {"radius_ratio_p5", number(m.radius_ratio_percentiles[0])},
          {"radius_ratio_p50", number(m.radius_ratio_percentiles[1])},
          {"radius_ratio_p95", number(m.radius_ratio_percentiles[2])},
          {"below_5", m.below_5},
          {"above_175", m.above_175},
          {"min_scaled_jacobian", number(m.min_scaled_jacobian)},
          {"dihedral_bin_width", dihedral_bin_width},
          {"dihedral_histogram", m.dihedral_histogram}};
}

MaterialQuality summary_from_json(const nlohmann::json& j) {
  MaterialQuality m;
  m.code = j.at("code").get<int>();
  m.name = j.at("name").get<std::string>();
  m.tets = j.at("tets").get<std::uint64_t>();
  m.inverted = j.at("inverted").get<std::uint64_t>();
  m.volume = number(j.at("volume"));
  m.min_dihedral = number(j.at("min_dihedral"));
  m.max_dihedral = number(j.at("max_dihedral"));
  m.radius_ratio_percentiles = {number(j.at("radius_ratio_p5")), number(j.at("radius_ratio_p50")),
                                number(j.at("radius_ratio_p95"))};
  m.below_5 = j.at("below_5").get<std::uint64_t>();
  m.above_175 = j.at("above_175").get<std::uint64_t>();
  m.min_scaled_jacobian = number(j.at("min_scaled_jacobian"));
  if (j.at("dihedral_bin_width").get<double>() != dihedral_bin_width)
    throw std::invalid_argument("quality report: dihedral bins of another width");
  m.dihedral_histogram = j.at("dihedral_histogram").get<std::array<std::uint64_t, dihedral_bins>>();
  return m;
}

}  // namespace

nlohmann::json to_json(const QualityReport& report) {
  nlohmann::json materials = nlohmann::json::array();
  for (const auto& m : report.materials) materials.push_back(summary_json(m));
  return {{"materials", materials}, {"total", summary_json(report.total)}};
}

QualityReport quality_report_from_json(const nlohmann::json& j) {
  QualityReport r;
  for (const auto& m : j.at("materials")) r.materials.push_back(summary_from_json(m));
  r.total = summary_from_json(j.at("total"));
  return r;
}

std::string quality_table(const QualityReport& report) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "%-9s %9s %10s %8s %8s %7s %7s %7s %6s %6s %7s\n", "material", "tets",
                "volume", "min dih", "max dih", "RR p5", "RR p50", "RR p95", "<5", ">175", "min SJ");
  out += line;
  auto row = [&](const MaterialQuality& m) {
    std::snprintf(line, sizeof line, "%-9s %9llu %10.4g %8.3f %8.3f %7.4f %7.4f %7.4f %6llu %6llu %7.4f\n",
                  m.name.c_str(), static_cast<unsigned long long>(m.tets), m.volume, m.min_dihedral,
                  m.max_dihedral, m.radius_ratio_percentiles[0], m.radius_ratio_percentiles[1],
                  m.radius_ratio_percentiles[2], static_cast<unsigned long long>(m.below_5),
                  static_cast<unsigned long long>(m.above_175), m.min_scaled_jacobian);
    out += line;
  };
  for (const auto& m : report.materials) row(m);
  row(report.total);
  return out;
}

}  // namespace molar::tooth
