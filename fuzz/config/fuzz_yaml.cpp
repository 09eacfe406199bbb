// Any text as config/lindelta.yaml: a ConfigError or a Setup, never a crash,
// abort, hang or other exception. Named as a file among the fixtures (the seeds)
// so that their relative URDF paths reach real URDFs, good and bad.
#include <cstddef>
#include <cstdint>
#include <string_view>

#include "lindelta/config/load.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = std::string(LINDELTA_SOURCE_DIR) + "/tests/config/bad/fuzz.yaml";
  try {
    (void)lindelta::parse_setup(std::string_view(reinterpret_cast<const char*>(data), size), path);
  } catch (const lindelta::ConfigError&) {
  }
  return 0;
}
