// libFuzzer target for the slice JSON reader (scripts/fuzz --target slices).
#include "tooth_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return molar::fuzz::parse_slices_once(data, size);
}
