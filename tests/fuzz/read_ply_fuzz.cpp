// libFuzzer target for the .ply point reader (scripts/fuzz --target ply).
#include "reader_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return molar::fuzz::read_points_once(data, size, "ply");
}
