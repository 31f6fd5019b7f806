#pragma once
/// \file reader_fuzz.hpp
/// The body shared by the libFuzzer targets, one per point reader (issue 5): readers must reject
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
  namespace tri = molar::triangulation;
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const tri::PointSet p = tri::read_points_from_buffer("fuzz", bytes, format);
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

}  // namespace molar::fuzz
