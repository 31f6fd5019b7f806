#pragma once
/// \file reader_fuzz.hpp
/// The bodies shared by the libFuzzer targets, one per reader: readers must reject
/// malformed input with an InputError and never crash; a set they accept has finite coordinates
/// (io.hpp: non-finite coordinates are an InputError). Any other exception, or a non-finite
/// coordinate, aborts, which libFuzzer reports as a crash with the input saved.
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <string_view>

#include "molar/io/io.hpp"

namespace molar::fuzz {

inline int read_points_once(const std::uint8_t* data, std::size_t size, std::string_view format) {
  namespace tri = molar::io;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const tri::PointSet p = tri::read_points_from_buffer("fuzz", bytes, format);
    if ((!p.labels.empty() && p.labels.size() != p.size()) ||
        (!p.steiner.empty() && p.steiner.size() != p.size())) {
      std::fprintf(stderr, "reader returned per-point fields of the wrong length\n");
      std::abort();
    }
    for (double x : p.xyz)
      if (!std::isfinite(x)) {
        std::fprintf(stderr, "reader accepted a non-finite coordinate\n");
        std::abort();
      }
  } catch (const tri::InputError&) {
    // The expected way to reject bad input.
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reader threw something other than InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}

/// The same for the single-file mesh readers (vtu, msh, mesh); an accepted mesh also has every
/// tetrahedron's indices in range and its per-point and per-cell fields sized as documented.
inline int read_mesh_once(const std::uint8_t* data, std::size_t size, std::string_view format) {
  namespace io = molar::io;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    io::ReadReport report;
    const io::MeshData m = io::read_mesh_from_buffer("fuzz", bytes, format, &report);
    bool ok = true;
    for (double x : m.points.xyz) ok = ok && std::isfinite(x);
    for (const io::Tet& t : m.tets)
      for (auto v : t) ok = ok && v < m.points.size();
    ok = ok && (m.labels.empty() || m.labels.size() == m.tets.size());
    ok = ok && (m.points.labels.empty() || m.points.labels.size() == m.points.size());
    ok = ok && (m.points.steiner.empty() || m.points.steiner.size() == m.points.size());
    if (!ok) {
      std::fprintf(stderr, "reader accepted an inconsistent mesh\n");
      std::abort();
    }
  } catch (const io::InputError&) {
  } catch (const std::exception& e) {
    std::fprintf(stderr, "reader threw something other than InputError: %s\n", e.what());
    std::abort();
  }
  return 0;
}

}  // namespace molar::fuzz
