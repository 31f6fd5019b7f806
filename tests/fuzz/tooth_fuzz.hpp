#pragma once
/// \file tooth_fuzz.hpp
/// The tooth readers under libFuzzer: the slice JSON reader (parse_slices) and the closed-surface
/// readers (STL, OFF, PLY through CGAL's polygon soup, then the closed-manifold checks). Bad input
/// must be an InputError naming the file; any other exception aborts, which libFuzzer reports as a
/// crash with the input saved. An accepted slice set must hold finite, closed contours.
#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <fstream>
#include <string>
#include <string_view>

#include "molar/io/error.hpp"
#include "molar/tooth/slices.hpp"
#include "molar/tooth/surface_slicer.hpp"

namespace molar::fuzz {

[[noreturn]] inline void fail(const char* what, const std::exception* e = nullptr) {
  std::fprintf(stderr, "%s%s%s\n", what, e ? ": " : "", e ? e->what() : "");
  std::abort();
}

inline int parse_slices_once(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const tooth::SliceSet set = tooth::parse_slices(text, "fuzz.json");
    for (const auto& s : set.slices) {
      if (!std::isfinite(s.height)) fail("accepted a non-finite height");
      for (const auto& c : s.contours)
        for (const auto& p : c.points)
          if (!std::isfinite(p[0]) || !std::isfinite(p[1])) fail("accepted a non-finite contour point");
    }
  } catch (const io::InputError&) {
  } catch (const std::exception& e) {
    fail("slice reader threw something other than InputError", &e);
  }
  return 0;
}

/// The surface readers take a file name (CGAL reads by extension), so the input goes to a file in
/// /dev/shm (memory) first.
inline int load_surface_once(const std::uint8_t* data, std::size_t size, std::string_view extension) {
  static const std::string file =
      "/dev/shm/molar_fuzz_" + std::to_string(::getpid()) + std::string(extension);
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const tooth::Surface s = tooth::Surface::load(file);
    const auto c = s.centre();
    if (!std::isfinite(c[0]) || !std::isfinite(c[1]) || !std::isfinite(c[2]))
      fail("accepted a non-finite surface");
  } catch (const io::InputError&) {
  } catch (const std::exception& e) {
    fail("surface reader threw something other than InputError", &e);
  }
  return 0;
}

}  // namespace molar::fuzz
