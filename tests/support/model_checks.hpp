// Model checks that need no reference data, shared by the model's and the
// config loader's tests (reference, perturbed and URDF-loaded robots).
#pragma once
#include <algorithm>
#include <cmath>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"

namespace lindelta::test {

struct PowerCheck {
  double worst = 0;  // max |Σ τ_i θ̇_i − d(T + V)/dt| [W]
  double peak = 0;   // max |Σ τ_i θ̇_i| [W]
  bool ok = true;    // every state evaluated
};

// Σ τ_i θ̇_i with τ from `model` and θ̇ of the robot `physics`, against
// d/dt (T + V) of physics' bodies (central differences, step h), at
// t = t0, t0 + dt, … < t1. With model = physics this is the power balance;
// a wrong model breaks it.
inline PowerCheck power_balance(const Robot& model, const Robot& physics, const SpiralPath& path, double h,
                                double t0, double dt, double t1) {
  PowerCheck c;
  Data data, real, ahead, behind;
  const auto energy = [&](Data& d, double t) {
    const TrajectoryPoint q = sample(path, t);
    c.ok = c.ok && kinematics(physics, d, q.p, q.v, q.a) == Status::Ok;
    return kinetic_energy(physics, d) + potential_energy(physics, d);
  };
  for (double t = t0; t < t1; t += dt) {
    const TrajectoryPoint q = sample(path, t);
    c.ok = c.ok && inverse_dynamics(model, data, q.p, q.v, q.a) == Status::Ok;
    c.ok = c.ok && kinematics(physics, real, q.p, q.v, q.a) == Status::Ok;
    double power = 0;
    for (int i = 0; i < 3; ++i) power += data.tau[i] * real.d_dot[i] / physics.drive[i].r;
    const double dEdt = (energy(ahead, t + h) - energy(behind, t - h)) / (2 * h);
    c.worst = std::max(c.worst, std::abs(power - dEdt));
    c.peak = std::max(c.peak, std::abs(power));
  }
  return c;
}

struct RoundTrip {
  int points = 0;     // reachable grid points checked
  double worst = 0;   // max |FK(IK(P)) − P| [m]
  bool ok = true;     // FK succeeded wherever IK did
};

// FK(IK(P)) = P over the grid lo..hi (inclusive) with the given step.
inline RoundTrip fk_round_trip(const Robot& robot, const Vec3& lo, const Vec3& hi, double step) {
  RoundTrip r;
  Data data, back;
  for (double x = lo.x(); x <= hi.x() + 1e-9; x += step)
    for (double y = lo.y(); y <= hi.y() + 1e-9; y += step)
      for (double z = lo.z(); z <= hi.z() + 1e-9; z += step) {
        const Vec3 P(x, y, z);
        if (inverse_kinematics(robot, data, P) != Status::Ok) continue;
        r.ok = r.ok && forward_kinematics(robot, back, data.d) == Status::Ok;
        r.worst = std::max(r.worst, (back.P - P).norm());
        ++r.points;
      }
  return r;
}

}  // namespace lindelta::test
