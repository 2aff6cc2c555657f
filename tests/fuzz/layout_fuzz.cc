// libFuzzer: a layout JSON. Any input is refused with sim::SimError or read.
#include <cstddef>
#include <cstdint>
#include <string>

#include "sim/scene.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const mearm::sim::Layout layout =
        mearm::sim::ParseLayoutJson(std::string(reinterpret_cast<const char*>(data), size), "fuzz.json");
    (void)mearm::sim::LayoutToJson(layout);
  } catch (const mearm::sim::SimError&) {
  }
  return 0;
}
