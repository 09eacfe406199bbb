// A motor's holding brake, as a servo drive controls it: released while the
// power stage drives the motor, commanded closed when it stops doing so, and
// holding `engage_delay` later (a real brake needs tens of milliseconds to
// close). A drive without a brake never holds. Time is the mechanics' (the
// dt of each torque step), so it follows simulated time.
#pragma once

namespace lindelta::sim::detail {

class HoldingBrake {
 public:
  HoldingBrake(bool present, double engage_delay) noexcept : present_(present), delay_(engage_delay) {}

  void release() noexcept { closing_ = false, holding_ = false; }
  void engage() noexcept {
    if (!present_ || holding_ || closing_) return;
    closing_ = true;
    left_ = delay_;
    if (left_ <= 0) closing_ = false, holding_ = true;
  }
  void hold_now() noexcept { closing_ = false, holding_ = present_; }  // power-on: closed
  void advance(double dt) noexcept {
    if (!closing_) return;
    left_ -= dt;
    if (left_ <= 0) closing_ = false, holding_ = true;
  }
  bool holding() const noexcept { return holding_; }
  bool closing() const noexcept { return closing_; }
  bool present() const noexcept { return present_; }

 private:
  bool present_;
  double delay_;
  bool closing_ = false, holding_ = false;
  double left_ = 0;
};

}  // namespace lindelta::sim::detail
