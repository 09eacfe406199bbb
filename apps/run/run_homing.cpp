// run --home and lindelta_ctrl home (docs/homing.md): after bring-up the
// controller homes the axes (CiA 402 mode 6, the lifecycle's Homing state),
// then checks the measured platform position against the workspace; an
// incremental axis that is not referenced refuses any motion.
#include <fmt/format.h>

#include <cmath>

#include "lindelta/canopen/homing_config.hpp"
#include "runner.hpp"

namespace lindelta::run::detail {

bool Runner::settle() {
  while (!ctl_->lifecycle().settled() && !ctl_->lifecycle().finished()) loop_->cycle(false);
  return !ctl_->lifecycle().finished();
}

// Positions of an incremental encoder that was never homed (or lost its
// reference) say nothing of where the slider is: no IK, no limit, no torque
// can be trusted on them.
bool Runner::referenced() {
  const int node = ctl_->unreferenced();
  if (node == 0) return true;
  const char* note = "";
  for (std::size_t i = 0; i < ctl_->master().size(); ++i)
    if (ctl_->master().drive(i).node() == node) note = ctl_->master().drive(i).reference_note();
  return abort(Cause::Refused, node,
               fmt::format("node {} not homed (incremental encoder): run `lindelta_ctrl home` or `run --home`{}", node,
                           note[0] == 'l' ? fmt::format(" (reference {})", note) : std::string()));
}

// A run stopped because a referenced incremental drive fell silent: a drive
// that reboots is silent until its boot-up (a second or more on many drives),
// and only that frame says its count, so its reference, is gone. The stopped
// run watches the bus for it, bus.boot_timeout at most, so the operator reads
// "node 2 reference lost: the drive rebooted (boot-up)" rather than a lost TPDO.
void Runner::await_boot_up() {
  const controller::Outcome& o = ctl_->lifecycle().outcome();
  const auto silent = [&] { return o.cause == Cause::PdoTimeout || o.cause == Cause::HeartbeatLost; };
  if (!loop_ || !silent()) return;
  bool referenced_incremental = false;
  for (std::size_t i = 0; i < ctl_->master().size(); ++i) {
    const canopen::DriveProxy& d = ctl_->master().drive(i);
    if (d.node() == o.node) referenced_incremental = d.encoder() == canopen::EncoderKind::Incremental && d.referenced();
  }
  if (!referenced_incremental) return;
  const long cycles = std::lround(choice_.cfg.bus.boot_timeout / period_);
  for (long k = 0; k < cycles && silent() && !signal(); ++k) loop_->cycle(false);
}

bool Runner::home_drives() {
  enter(RunStep::Homing);
  if (!settle()) return false;
  if (signal()) return abort(Cause::Operator, 0, "stopped by the operator before homing");
  if (!ctl_->home()) return abort(Cause::Refused, 0, ctl_->refusal());
  const controller::HomingRecord& rec = ctl_->homing_record();
  const canopen::MasterConfig& mc = ctl_->master().config();
  for (const controller::AxisReference& a : rec.axes)
    if (a.homed)
      say(fmt::format("homing node {}: method {} ({}), reference before: {}", a.node, a.method,
                      canopen::describe_homing_method(a.method), a.before ? "yes" : "no"));
  say(fmt::format("homing: {} (timeout {:.3g} s per drive)",
                  choice_.cfg.lifecycle.home_together ? "the three together" : "one after the other", mc.homing.timeout));
  while (!ctl_->lifecycle().finished() && ctl_->state() == LifecycleState::Homing) loop_->cycle(false);
  // Back in Configured: the controller checks the measured position once the feedback settled again.
  while (!ctl_->lifecycle().finished() && !rec.completed) loop_->cycle(false);
  report_homing();
  return !ctl_->lifecycle().finished();
}

// The steps and references go to the report (lifecycle: homing); here, one line per axis.
void Runner::report_homing() {
  const controller::HomingRecord& rec = ctl_->homing_record();
  for (const controller::AxisReference& a : rec.axes)
    if (a.homed)
      say(fmt::format("homing node {}: referenced {} -> {}, d {:.6f} -> {:.6f} m", a.node, a.before ? "yes" : "no",
                      a.after ? "yes" : "no", a.d_before, a.d_after));
  if (rec.completed)
    say(fmt::format("homed: platform at ({:.4f}, {:.4f}, {:.4f}) m, in the workspace", rec.platform.x(), rec.platform.y(),
                    rec.platform.z()));
}

}  // namespace lindelta::run::detail
