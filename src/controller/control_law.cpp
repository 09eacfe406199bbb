#include "lindelta/controller/control_law.hpp"

#include <limits>

#include "lindelta/control/control_law.hpp"

namespace lindelta::controller {

namespace {
// The controller clamps (and counts) every command itself.
const Vec3 kNoClamp = Vec3::Constant(std::numeric_limits<double>::infinity());
}  // namespace

Status CspFeedforward::compute(const Robot&, Data&, const LawInput& in, LawOutput& out) noexcept {
  out.position = in.ref.d;
  out.torque = csp_feedforward(in.ref, kNoClamp);
  return Status::Ok;
}

Status CstComputedTorque::compute(const Robot& robot, Data& data, const LawInput& in, LawOutput& out) noexcept {
  const Status st = computed_torque(robot, data, in.ref, in.d, in.d_dot, gains_, kNoClamp, out.torque);
  out.position = in.d;
  // Out of travel or a small margin stops the motion (the controller's
  // workspace check says so); the law still brakes meanwhile.
  return st == Status::OutOfTravel || st == Status::Singular ? Status::Ok : st;
}

}  // namespace lindelta::controller
