// libFuzzer target for the .xyz point reader (scripts/fuzz --target xyz).
#include "reader_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return molar::fuzz::read_points_once(data, size, "xyz");
}
