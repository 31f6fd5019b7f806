#pragma once
/// \file png.hpp
/// The size a PNG file declares, for the tests of the figure scripts: a file that is not a picture
/// reads as 0 x 0.
#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>

namespace molar::test_support {

/// Width and height from a PNG's IHDR chunk (0, 0 when the file is not a PNG).
inline std::pair<std::uint32_t, std::uint32_t> png_size(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  unsigned char h[24] = {};
  in.read(reinterpret_cast<char*>(h), sizeof h);
  const unsigned char magic[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (!in || !std::equal(magic, magic + 8, h) || std::string(reinterpret_cast<char*>(h + 12), 4) != "IHDR")
    return {0, 0};
  auto be = [&](int o) {
    return std::uint32_t(h[o]) << 24 | std::uint32_t(h[o + 1]) << 16 | std::uint32_t(h[o + 2]) << 8 |
           h[o + 3];
  };
  return {be(16), be(20)};
}

}  // namespace molar::test_support
