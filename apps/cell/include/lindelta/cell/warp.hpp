// The override as a time warp: the planned job P(τ) is followed at path time
// τ = σ(t), with dσ/dt = s(t) the override factor, so the commanded
//   velocity      Ṗ = P'(τ)·s
//   acceleration  P̈ = P''(τ)·s² + P'(τ)·ṡ
// stay on the same path whatever s does. s moves between values along quintic
// ramps that start from the current (s, ṡ, s̈) and end at rest in s (ṡ = s̈ = 0),
// so the acceleration never steps. σ(t) is the ramp's exact integral.
// noexcept, allocation-free: the cycle evaluates it.
#pragma once

namespace lindelta::cell {

// s(t) on [t0, t0 + duration] as a quintic from (s, ṡ, s̈) at t0 to (target, 0, 0);
// constant before (the start value) and after (the target).
class Ramp {
 public:
  Ramp() noexcept = default;
  Ramp(double t0, double duration, double sigma0, double s0, double ds0, double dds0, double target) noexcept;
  double s(double t) const noexcept;
  double ds(double t) const noexcept;    // ṡ
  double dds(double t) const noexcept;   // s̈
  double sigma(double t) const noexcept; // σ(t) = σ0 + ∫ s
  double t0() const noexcept { return t0_; }
  double t_end() const noexcept { return t0_ + d_; }
  double target() const noexcept { return c_[0] + c_[1] + c_[2] + c_[3] + c_[4] + c_[5]; }

 private:
  double t0_ = 0, d_ = 1, sigma0_ = 0;
  double c_[6] = {1, 0, 0, 0, 0, 0};  // s(u) = Σ c_k u^k, u = (t − t0)/d
};

// The warp clock: the ramp in force and the one before it (a cycle samples a
// little before the instant a new ramp starts).
class Warp {
 public:
  explicit Warp(double s = 1) noexcept : cur_(0, 1, 0, s, 0, 0, s), prev_(cur_) {}
  // From `t` on, move to `target` over `duration` [s], from where s is at t.
  void ramp_to(double t, double target, double duration) noexcept;
  // s jumps to `s` (only while nothing moves); σ stays continuous.
  void reset(double t, double s) noexcept;
  double s(double t) const noexcept { return at(t).s(t); }
  double ds(double t) const noexcept { return at(t).ds(t); }
  double sigma(double t) const noexcept { return at(t).sigma(t); }
  bool ramping(double t) const noexcept { return t < cur_.t_end(); }
  double target() const noexcept { return cur_.target(); }
  double ramp_start() const noexcept { return cur_.t0(); }

 private:
  const Ramp& at(double t) const noexcept { return t >= cur_.t0() ? cur_ : prev_; }
  Ramp cur_, prev_;
};

}  // namespace lindelta::cell
