#include "lindelta/canopen/homing_config.hpp"

namespace lindelta::canopen {

const char* to_string(EncoderKind k) noexcept { return k == EncoderKind::Incremental ? "incremental" : "absolute"; }

bool known_homing_method(int m) noexcept {
  return (m >= 17 && m <= 22) || m == 33 || m == 34 || m == 35 || m == 37 || m == -1 || m == -2;
}

const char* describe_homing_method(int m) noexcept {
  switch (m) {
    case 17: return "negative limit switch";
    case 18: return "positive limit switch";
    case 19: return "positive home switch, final approach negative";
    case 20: return "positive home switch, final approach positive";
    case 21: return "negative home switch, final approach positive";
    case 22: return "negative home switch, final approach negative";
    case 33: return "index pulse, negative direction";
    case 34: return "index pulse, positive direction";
    case 35: return "current position";
    case 37: return "current position";
    case -1: return "negative hard stop, then the index pulse";
    case -2: return "positive hard stop, then the index pulse";
    default: return "unknown method";
  }
}

}  // namespace lindelta::canopen
