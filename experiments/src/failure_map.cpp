#include "molar/experiments/failure_map.hpp"

#include <zlib.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "molar/experiments/run.hpp"
#include "molar/predicates/backends.hpp"

namespace molar::experiments {
namespace {

using predicates::Predicate;
using predicates::Sign;

constexpr double u = 0x1p-53;
constexpr double q2[2] = {12, 12}, r2[2] = {24, 24};
constexpr double q3[3] = {12, 12, 12}, r3[3] = {24, 24, 24}, s3[3] = {3, 5, 7};

template <class B>
Sign evaluate(Predicate predicate, const double* p) {
  return predicate == Predicate::orient2d ? B::orient2d(p, q2, r2) : B::orient3d(p, q3, r3, s3);
}

/// Writes through a temporary name and renames, so a failed run leaves no partial file.
template <class Write>
void write_atomically(const std::string& path, Write&& write) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) throw std::runtime_error(path + ": cannot open for writing");
    write(out);
    out.flush();
    if (!out) {
      std::filesystem::remove(tmp);
      throw std::runtime_error(path + ": write failed");
    }
  }
  std::filesystem::rename(tmp, path);
}

unsigned char grey(std::int8_t s) { return s < 0 ? 0 : (s == 0 ? 128 : 255); }

/// Image rows top to bottom: j = size − 1 first.
std::vector<unsigned char> image_rows(const FailureMap& m, bool png_filter_bytes) {
  std::vector<unsigned char> px;
  px.reserve(static_cast<std::size_t>(m.size) * (m.size + 1));
  for (int j = m.size - 1; j >= 0; --j) {
    if (png_filter_bytes) px.push_back(0);  // PNG filter type "None"
    for (int i = 0; i < m.size; ++i) px.push_back(grey(m.sign[static_cast<std::size_t>(j) * m.size + i]));
  }
  return px;
}

void put_u32(std::string& s, std::uint32_t v) {
  for (int k = 3; k >= 0; --k) s.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

void png_chunk(std::ostream& out, const char* type, const std::string& data) {
  std::string c;
  put_u32(c, static_cast<std::uint32_t>(data.size()));
  c.append(type, 4);
  c += data;
  const auto crc = crc32(0L, reinterpret_cast<const Bytef*>(c.data() + 4), static_cast<uInt>(c.size() - 4));
  put_u32(c, static_cast<std::uint32_t>(crc));
  out.write(c.data(), static_cast<std::streamsize>(c.size()));
}

}  // namespace

void failure_map_point(Predicate predicate, int i, int j, double* p) {
  p[0] = 0.5 + i * u;
  p[1] = 0.5 + j * u;
  if (predicate == Predicate::orient3d) p[2] = 0.5;
}

FailureMap compute_failure_map(Predicate predicate, std::string_view backend, int size) {
  if (predicate != Predicate::orient2d && predicate != Predicate::orient3d)
    throw std::invalid_argument("failure map: predicate must be orient2d or orient3d");
  if (size < 1) throw std::invalid_argument("failure map: size must be at least 1");
  FailureMap m;
  m.predicate = predicate;
  m.backend = std::string(backend);
  m.size = size;
  const auto cells = static_cast<std::size_t>(size) * size;
  m.sign.resize(cells);
  m.exact_sign.resize(cells);
  predicates::dispatch_backend(backend, [&]<class B>() {
    for (int j = 0; j < size; ++j)
      for (int i = 0; i < size; ++i) {
        double p[3];
        failure_map_point(predicate, i, j, p);
        const auto k = static_cast<std::size_t>(j) * size + i;
        m.sign[k] = static_cast<std::int8_t>(evaluate<B>(predicate, p));
        m.exact_sign[k] = static_cast<std::int8_t>(evaluate<predicates::Exact>(predicate, p));
      }
  });
  for (std::size_t k = 0; k < cells; ++k) {
    m.disagreements += m.sign[k] != m.exact_sign[k];
    m.positive += m.sign[k] > 0;
    m.negative += m.sign[k] < 0;
    m.zero += m.sign[k] == 0;
  }
  return m;
}

void write_failure_map_pgm(const FailureMap& m, const std::string& path) {
  write_atomically(path, [&](std::ostream& out) {
    out << "P5\n" << m.size << ' ' << m.size << "\n255\n";
    const auto px = image_rows(m, false);
    out.write(reinterpret_cast<const char*>(px.data()), static_cast<std::streamsize>(px.size()));
  });
}

void write_failure_map_png(const FailureMap& m, const std::string& path) {
  // PNG (ISO/IEC 15948): signature, IHDR (8-bit greyscale), one zlib-compressed IDAT, IEND.
  const auto raw = image_rows(m, true);
  uLongf zlen = compressBound(static_cast<uLong>(raw.size()));
  std::string z(zlen, '\0');
  if (compress2(reinterpret_cast<Bytef*>(z.data()), &zlen, raw.data(), static_cast<uLong>(raw.size()), 9) !=
      Z_OK)
    throw std::runtime_error(path + ": zlib compression failed");
  z.resize(zlen);
  std::string ihdr;
  put_u32(ihdr, static_cast<std::uint32_t>(m.size));
  put_u32(ihdr, static_cast<std::uint32_t>(m.size));
  ihdr += std::string{8, 0, 0, 0, 0};  // bit depth 8, colour type 0 (grey), deflate, filter 0, no interlace
  write_atomically(path, [&](std::ostream& out) {
    out.write("\x89PNG\r\n\x1a\n", 8);
    png_chunk(out, "IHDR", ihdr);
    png_chunk(out, "IDAT", z);
    png_chunk(out, "IEND", "");
  });
}

void write_failure_map_csv(const FailureMap& m, const std::string& path) {
  write_atomically(path, [&](std::ostream& out) {
    out << "i,j,sign,exact_sign\n";
    for (int j = 0; j < m.size; ++j)
      for (int i = 0; i < m.size; ++i) {
        const auto k = static_cast<std::size_t>(j) * m.size + i;
        out << i << ',' << j << ',' << int(m.sign[k]) << ',' << int(m.exact_sign[k]) << '\n';
      }
  });
}

nlohmann::json failure_map_record(const FailureMap& m) {
  const auto rows = [&](const std::vector<std::int8_t>& sign) {
    std::vector<std::string> out(static_cast<std::size_t>(m.size),
                                 std::string(static_cast<std::size_t>(m.size), '0'));
    for (int j = 0; j < m.size; ++j)
      for (int i = 0; i < m.size; ++i) {
        const auto s = sign[static_cast<std::size_t>(j) * m.size + i];
        out[static_cast<std::size_t>(j)][static_cast<std::size_t>(i)] = s < 0 ? '-' : (s > 0 ? '+' : '0');
      }
    return out;
  };
  nlohmann::json j;
  j["kind"] = "failure-map";
  j["schema"] = 1;
  j["predicate"] = m.predicate == Predicate::orient2d ? "orient2d" : "orient3d";
  j["backend"] = m.backend;
  j["size"] = m.size;
  j["u"] = "2^-53";
  j["positive"] = m.positive;
  j["negative"] = m.negative;
  j["zero"] = m.zero;
  j["disagreements"] = m.disagreements;
  j["signs"] = rows(m.sign);
  j["exact_signs"] = rows(m.exact_sign);
  j["provenance"] = current_provenance_json();
  return j;
}

}  // namespace molar::experiments
