// An excitation trajectory for identification: a finite Fourier series
// (trajectory/fourier_trajectory.hpp) whose coefficients are searched for the
// best-conditioned identification regressor (prior-scaled, as identify() sees
// it) while every sample of a period stays inside the workspace and a share
// of every limit: rail travel, singularity margins, slider speed and
// acceleration, motor torque. The result is checked at the cycle rate with
// check_motion before it is returned. Set-up code: allocates, throws.
#pragma once
#include "lindelta/trajectory/limits.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/fourier_trajectory.hpp"

namespace lindelta::identify {

struct ExcitationOptions {
  double period = 1.5;        // [s] fundamental period
  int harmonics = 6;
  double duration = 120.0;    // [s] rounded up to whole periods
  Vec3 centre{0.0, 0.0, -0.90};  // where the search starts (and the robot rests before and after)
  double limit_share = 0.8;   // use at most this share of each speed, acceleration and torque limit
  double travel_margin = 0.03;   // [m] kept from each end of the rails
  double margin_extra = 0.05;    // added to the robot's singularity limits
  int evaluations = 4000;     // of the objective in the search
  unsigned seed = 1;
};

struct Excitation {
  FourierTrajectory trajectory;
  double condition = 0;  // of the prior-scaled regressor over one period
  int evaluations = 0;
};

Excitation design_excitation(const Robot& model, const MotionLimits& limits, const Vec3& tau_max, double rate,
                             const ExcitationOptions& opt = {});

}  // namespace lindelta::identify
