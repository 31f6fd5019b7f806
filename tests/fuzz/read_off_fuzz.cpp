// libFuzzer target for the .off point reader (scripts/fuzz --target off).
#include "reader_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return molar::fuzz::read_points_once(data, size, "off");
}
