// libFuzzer target for the closed-surface reader on .off files (scripts/fuzz --target surface_off).
#include "tooth_fuzz.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return molar::fuzz::load_surface_once(data, size, ".off");
}
