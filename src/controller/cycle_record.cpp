#include "lindelta/controller/cycle_record.hpp"

namespace lindelta::controller {

const char* to_string(Segment s) noexcept {
  switch (s) {
    case Segment::Hold: return "hold";
    case Segment::Approach: return "approach";
    case Segment::Path: return "path";
    case Segment::Stop: return "stop";
    case Segment::Halt: return "halt";
    case Segment::Fault: return "fault";
    case Segment::Homing: return "homing";
  }
  return "?";
}

}  // namespace lindelta::controller
