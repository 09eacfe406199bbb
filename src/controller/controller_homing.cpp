// The controller's side of homing (docs/homing.md): the request, the
// starts the lifecycle decides handed to the master, what the cycle
// supervises while the sliders search (a failed drive, the speed, the
// distance travelled), the record of every step, and the references.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "lindelta/controller/controller.hpp"

namespace lindelta::controller {

using canopen::EncoderKind;
using canopen::HomingPhase;

namespace {
// The speed a homing slider may reach: above it the drive is not homing as configured.
double homing_speed_limit(const canopen::HomingConfig& h) noexcept {
  return 1.5 * std::max(h.search_speed, h.zero_speed) + 0.01;
}
}  // namespace

const char* to_string(HomingEventKind k) noexcept {
  switch (k) {
    case HomingEventKind::Requested: return "homing requested";
    case HomingEventKind::Configured: return "mode 6 confirmed, method, speeds, acceleration, offset read back";
    case HomingEventKind::Enabled: return "every drive taking part in Operation enabled";
    case HomingEventKind::Started: return "start: bit 4 rising edge";
    case HomingEventKind::Attained: return "homing attained (bits 10 + 12)";
    case HomingEventKind::Failed: return "homing failed";
    case HomingEventKind::Standstill: return "standstill confirmed";
    case HomingEventKind::PoweredOff: return "power off";
    case HomingEventKind::Restored: return "run's mode confirmed (0x6061)";
    case HomingEventKind::Checked: return "measured platform position in the workspace";
    case HomingEventKind::Refused: return "measured platform position refused";
  }
  return "?";
}

int Controller::unreferenced() const noexcept {
  for (std::size_t i = 0; i < kAxes; ++i) {
    const canopen::DriveProxy& d = master_.drive(i);
    if (d.encoder() == EncoderKind::Incremental && !d.referenced()) return d.node();
  }
  return 0;
}

bool Controller::references_usable() const noexcept { return unreferenced() == 0; }

void Controller::log_homing(HomingEventKind k, int node) noexcept { homing_.add(k, node, cycle_, bus_.now()); }

bool Controller::home() noexcept {
  std::array<bool, kAxes> axes{};
  for (std::size_t i = 0; i < kAxes; ++i) axes[i] = master_.drive(i).encoder() == EncoderKind::Incremental;
  if (!(axes[0] || axes[1] || axes[2])) {
    std::snprintf(refusal_, sizeof refusal_, "%s", "nothing to home: every axis has an absolute encoder (axes[].encoder)");
    return false;
  }
  return home(axes);
}

bool Controller::home(const std::array<bool, kAxes>& axes) noexcept {
  refusal_[0] = '\0';
  if (lc_.state() != LifecycleState::Configured || !lc_.settled() || master_.homing_active()) {
    std::snprintf(refusal_, sizeof refusal_, "homing needs the drives configured, their feedback settled and no homing "
                  "under way (state %s)", to_string(lc_.state()));
    return false;
  }
  const can::Nanos now = bus_.now();
  if (!lc_.home(axes, now)) {
    std::snprintf(refusal_, sizeof refusal_, "%s", "homing: no axis to home");
    return false;
  }
  homing_ = HomingRecord{};
  homing_.requested = true;
  for (std::size_t i = 0; i < kAxes; ++i) {
    const canopen::DriveProxy& d = master_.drive(i);
    AxisReference& r = homing_.axes[i];
    r = AxisReference{d.node(), d.encoder(), axes[i], master_.config().axes[i].homing_method, d.referenced(), false,
                      d.feedback().position, 0, d.feedback().position_counts, 0};
    if (axes[i]) master_.begin_homing(i, now);
    travel_[i] = 0;
    last_d_[i] = d.feedback().position;
    fast_[i] = 0;
    last_phase_[i] = d.homing().phase;
  }
  last_step_ = HomingStep::Preparing;
  just_homed_ = false;
  check_logged_ = true;
  log_homing(HomingEventKind::Requested);
  return true;
}

// A drive whose homing failed, and while the sliders search: no slider
// faster than 1.5 × the homing speed (for three TPDOs in a row: the one step
// in which a drive redefines its position is no motion), none further than
// 1.5 × its rail without finding its home.
void Controller::supervise_homing(Event& ev) noexcept {
  const canopen::HomingConfig& hc = master_.config().homing;
  const double per_period = homing_speed_limit(hc) * period_;
  for (std::size_t i = 0; i < kAxes; ++i) {
    const canopen::DriveProxy& d = master_.drive(i);
    const canopen::HomingStatus& h = d.homing();
    if (h.phase == HomingPhase::Failed && last_phase_[i] != HomingPhase::Failed) seen(ev, Cause::Homing, d.node(), h.reason);
    const canopen::Feedback& fb = d.feedback();
    if (!fb.fresh) continue;
    const double step = std::abs(fb.position - last_d_[i]);
    last_d_[i] = fb.position;
    if (h.phase != HomingPhase::Running || step > 4 * per_period) continue;
    travel_[i] += step;
    fast_[i] = step > per_period ? fast_[i] + 1 : 0;
    char text[192];
    if (fast_[i] >= 3) {
      std::snprintf(text, sizeof text, "node %d: slider speed %.3g m/s while homing, above %.3g m/s (1.5 x the homing speed)",
                    d.node(), step / period_, per_period / period_);
      seen(ev, Cause::Overspeed, d.node(), text);
    }
    const Chain& ch = robot_.chain[i];
    const double rail = ch.d_max - ch.d_min;
    if (travel_[i] > 1.5 * rail + 0.05) {
      std::snprintf(text, sizeof text, "node %d: travelled %.3f m since its homing began without finding its home (the "
                    "rail is %.3f m): is the switch missing, or on another input?", d.node(), travel_[i], rail);
      seen(ev, Cause::Homing, d.node(), text);
    }
  }
}

// The steps for the record: each drive's phase changes, and the lifecycle's.
void Controller::observe_homing() noexcept {
  for (std::size_t i = 0; i < kAxes; ++i) {
    const canopen::DriveProxy& d = master_.drive(i);
    const HomingPhase p = d.homing().phase;
    if (p == last_phase_[i]) continue;
    if (p == HomingPhase::Ready) log_homing(HomingEventKind::Configured, d.node());
    if (p == HomingPhase::Running) log_homing(HomingEventKind::Started, d.node());
    if (p == HomingPhase::Attained) {
      log_homing(HomingEventKind::Attained, d.node());
      estimator_.reset(rec_.d);  // the drive has redefined its position: no speed across that step
    }
    if (p == HomingPhase::Failed) log_homing(HomingEventKind::Failed, d.node());
    if (p == HomingPhase::Done && d.homing().restored) log_homing(HomingEventKind::Restored, d.node());
    last_phase_[i] = p;
  }
  if (lc_.state() != LifecycleState::Homing || lc_.homing_step() == last_step_) return;
  const HomingStep s = lc_.homing_step();
  if (s == HomingStep::Running) log_homing(HomingEventKind::Enabled);
  if (s == HomingStep::PoweringOff) log_homing(HomingEventKind::Standstill);
  if (s == HomingStep::Restoring) log_homing(HomingEventKind::PoweredOff);
  last_step_ = s;
}

// The lifecycle's starts to the master; when Homing ends, the references, and
// after a stop every drive still homing abandoned (and its mode given back).
void Controller::after_homing_decision(const Decision& dec, LifecycleState before) noexcept {
  const LifecycleState now = lc_.state();
  if (now == LifecycleState::Homing)
    for (std::size_t i = 0; i < kAxes; ++i)
      if (dec.home[i]) master_.start_homing(i);
  if (before != LifecycleState::Homing || now == LifecycleState::Homing) return;
  if (now == LifecycleState::Configured) {
    just_homed_ = true;
    check_logged_ = false;
    estimator_ready_ = false;  // positions in the new reference: the estimate starts again
  } else {
    char why[288];
    std::snprintf(why, sizeof why, "homing stopped (%s)", lc_.outcome().text);
    master_.abort_homing(why);
  }
  for (std::size_t i = 0; i < kAxes; ++i) {
    const canopen::DriveProxy& d = master_.drive(i);
    AxisReference& r = homing_.axes[i];
    r.after = d.referenced();
    r.d_after = d.feedback().position;
    r.counts_after = d.feedback().position_counts;
  }
}

}  // namespace lindelta::controller
