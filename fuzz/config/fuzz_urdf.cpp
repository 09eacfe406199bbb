// Any text as a URDF: a ConfigError or a Robot, never a crash, abort, hang or
// other exception (urdfdom and TinyXML included).
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lindelta/config/load.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    (void)lindelta::parse_urdf(std::string_view(reinterpret_cast<const char*>(data), size), "fuzz.urdf");
  } catch (const lindelta::ConfigError&) {
  }
  return 0;
}
