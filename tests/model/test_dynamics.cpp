// Inverse dynamics against energy balance, the joint-space split and symmetry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/torque_sample.hpp"
#include "support/model_checks.hpp"
#include "support/naive_dynamics.hpp"
#include "support/robots.hpp"
#include "paths.hpp"

using namespace lindelta;

namespace {

struct State {
  Vec3 P, v, a;
};

// Random reachable states away from singularities.
std::vector<State> random_states(const Robot& robot, int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> pos(-0.15, 0.15), depth(-1.05, -0.80), vel(-0.5, 0.5),
      acc(-10.0, 10.0);
  std::vector<State> out;
  Data data;
  while (static_cast<int>(out.size()) < n) {
    State s{Vec3(pos(rng), pos(rng), depth(rng)), Vec3(vel(rng), vel(rng), vel(rng)),
            Vec3(acc(rng), acc(rng), acc(rng))};
    if (kinematics(robot, data, s.P, s.v, s.a) == Status::Ok) out.push_back(s);
  }
  return out;
}

using test::perturbed_robot;

// M_d is the kinetic energy's matrix (T = ½ ḋᵀ M_d ḋ): symmetric and positive
// definite on a robot whose every chain differs, radii included, and no
// smaller than the sliders and rotors alone (the links and platform only add
// energy). M = R M_d is torque per slider acceleration: not symmetric when the
// radii differ, while R M_d R (motor angles) is.
TEST(Dynamics, JointSpaceInertiaIsSymmetricPositiveDefinite) {
  for (const Robot& robot : {reference_robot(), perturbed_robot()}) {
    SCOPED_TRACE(robot.name);
    Data data;
    double worst_asym_M = 0;
    for (const State& s : random_states(robot, 200, 1)) {
      ASSERT_EQ(kinematics(robot, data, s.P, s.v, s.a), Status::Ok);
      mass_matrix(robot, data);
      EXPECT_LT((data.M_d - data.M_d.transpose()).norm(), 1e-14 * data.M_d.norm());
      const Eigen::SelfAdjointEigenSolver<Mat3> eig(data.M_d);  // reads one triangle: symmetry checked above
      double floor = INFINITY;
      for (int i = 0; i < 3; ++i) {
        const Drive& dr = robot.drive[i];
        floor = std::min(floor, robot.chain[i].m_s + dr.J_m / (dr.r * dr.r));
      }
      EXPECT_GT(eig.eigenvalues().minCoeff(), floor * (1 - 1e-12));
      EXPECT_NEAR(2 * kinetic_energy(robot, data), data.d_dot.dot(data.M_d * data.d_dot),
                  1e-12 * data.d_dot.dot(data.M_d * data.d_dot));
      const Mat3 Mt = motor_inertia(robot, data);
      EXPECT_LT((Mt - Mt.transpose()).norm(), 1e-14 * Mt.norm());
      Mat3 R = Mat3::Zero();
      for (int i = 0; i < 3; ++i) R(i, i) = robot.drive[i].r;
      EXPECT_LT((data.M - R * data.M_d).norm(), 1e-15 * data.M.norm());
      EXPECT_LT((Mt - data.M * R).norm(), 1e-15 * Mt.norm());
      worst_asym_M = std::max(worst_asym_M, (data.M - data.M.transpose()).norm() / data.M.norm());
    }
    std::printf("[ inertia ] %s: max |M - M^T|/|M| = %.1e (M_d, R M_d R symmetric to 1e-14)\n", robot.name.c_str(),
                worst_asym_M);
    if (robot.name == "perturbed") EXPECT_GT(worst_asym_M, 1e-2);  // M itself is not symmetric here
    else EXPECT_LT(worst_asym_M, 1e-14);                          // equal radii: M = r M_d is
  }
}

// The paper's form (link Jacobians J_vi, J_ωi, the rod inertia tensor, ω̇ and
// ω × Iω; support/naive_dynamics) against lindelta's reduced one: τ, M, c, G.
TEST(Dynamics, AgreesWithThePapersLinkJacobianForm) {
  for (const Robot& robot : {reference_robot(), perturbed_robot()}) {
    SCOPED_TRACE(robot.name);
    const naive::NaiveRobot nr = naive::to_naive(robot);
    Data data;
    double worst = 0;
    for (const State& s : random_states(robot, 200, 7)) {
      ASSERT_EQ(inverse_dynamics(robot, data, s.P, s.v, s.a), Status::Ok);
      joint_terms(robot, data);
      const Vec3 tau(naive::inverse_dynamics(nr, s.P, s.v, s.a));
      const Mat3 M(naive::mass_matrix(nr, s.P));
      const Vec3 G(naive::inverse_dynamics(nr, s.P, Vec3::Zero(), Vec3::Zero()));
      const Vec3 c = tau - M * data.d_ddot - G;
      const double scale = tau.cwiseAbs().maxCoeff() + (M * data.d_ddot).cwiseAbs().maxCoeff();
      const double e = std::max({(data.tau - tau).cwiseAbs().maxCoeff() / scale,
                                 (data.M - M).cwiseAbs().maxCoeff() / M.cwiseAbs().maxCoeff(),
                                 (data.G - G).cwiseAbs().maxCoeff() / scale, (data.c - c).cwiseAbs().maxCoeff() / scale});
      worst = std::max(worst, e);
    }
    EXPECT_LT(worst, 1e-12);
    std::printf("[ paper  ] %s: tau, M, c, G against the link-Jacobian form: max rel err %.1e\n",
                robot.name.c_str(), worst);
  }
}

// Two routes to τ: the Cartesian virtual-work sum and M d̈ + c + G.
TEST(Dynamics, JointSpaceSplitReproducesTheCartesianTorque) {
  for (const Robot& robot : {reference_robot(), perturbed_robot()}) {
    Data data;
    for (const State& s : random_states(robot, 200, 2)) {
      ASSERT_EQ(inverse_dynamics(robot, data, s.P, s.v, s.a), Status::Ok);
      joint_terms(robot, data);
      const Vec3 split = data.M * data.d_ddot + data.c + data.G;
      EXPECT_LT((split - data.tau).norm(), 1e-12 * (1.0 + data.tau.norm()));
    }
  }
}

// τ(d̈ + δ) − τ(d̈) = M δ at fixed (d, ḋ): drive the Cartesian route with ẍ = J⁻¹(d̈ − u).
TEST(Dynamics, TorqueIsAffineInSliderAccelerationWithSlopeM) {
  for (const Robot& robot : {reference_robot(), perturbed_robot()}) {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> n(-5.0, 5.0);
    Data data;
    for (const State& s : random_states(robot, 100, 4)) {
      ASSERT_EQ(kinematics(robot, data, s.P, s.v, Vec3::Zero()), Status::Ok);
      mass_matrix(robot, data);
      const Mat3 M = data.M, Jinv = data.Jinv;
      const Vec3 u = data.u, d_ddot = Vec3(n(rng), n(rng), n(rng)), delta = Vec3(n(rng), n(rng), n(rng));
      ASSERT_EQ(inverse_dynamics(robot, data, s.P, s.v, Jinv * (d_ddot - u)), Status::Ok);
      ASSERT_LT((data.d_ddot - d_ddot).norm(), 1e-10);
      const Vec3 tau0 = data.tau;
      ASSERT_EQ(inverse_dynamics(robot, data, s.P, s.v, Jinv * (d_ddot + delta - u)), Status::Ok);
      EXPECT_LT((data.tau - tau0 - M * delta).norm(), 1e-12 * (M * delta).norm());
    }
  }
}

// evaluate() splits τ without forming M: its inertia term is M d̈ all the same.
TEST(Dynamics, EvaluatedSplitIsTheJointSpaceForm) {
  Robot robot = perturbed_robot();
  for (auto& dr : robot.drive) dr.F_v = 0.002;  // friction stays out of the inertia term
  Data data, full;
  TorqueSample s;
  for (const State& st : random_states(robot, 100, 8)) {
    ASSERT_EQ(evaluate(robot, data, TrajectoryPoint{0.0, st.P, st.v, st.a}, s), Status::Ok);
    ASSERT_EQ(inverse_dynamics(robot, full, st.P, st.v, st.a), Status::Ok);
    joint_terms(robot, full);
    const double scale = full.tau.cwiseAbs().maxCoeff();
    EXPECT_LT((s.tau_inertia - full.M * full.d_ddot).cwiseAbs().maxCoeff(), 1e-12 * scale);
    EXPECT_LT((s.tau_velocity - full.c).cwiseAbs().maxCoeff(), 1e-15 * scale);
    EXPECT_LT((s.tau_gravity - full.G).cwiseAbs().maxCoeff(), 1e-15 * scale);
    EXPECT_EQ(s.tau, full.tau);
  }
}

TEST(Dynamics, GravityIsTheTorqueAtRestAndVelocityTermIsQuadratic) {
  const Robot robot = reference_robot();
  Data data;
  for (const State& s : random_states(robot, 50, 5)) {
    ASSERT_EQ(inverse_dynamics(robot, data, s.P, Vec3::Zero(), Vec3::Zero()), Status::Ok);
    gravity_term(robot, data);
    EXPECT_LT((data.tau - data.G).norm(), 1e-14);
    ASSERT_EQ(kinematics(robot, data, s.P, s.v, s.a), Status::Ok);
    joint_terms(robot, data);
    const Vec3 c1 = data.c;
    ASSERT_EQ(kinematics(robot, data, s.P, 2.0 * s.v, s.a), Status::Ok);
    joint_terms(robot, data);
    EXPECT_LT((data.c - 4.0 * c1).norm(), 1e-12 * (1.0 + c1.norm()));
    ASSERT_EQ(kinematics(robot, data, s.P, Vec3::Zero(), s.a), Status::Ok);
    velocity_term(robot, data);
    EXPECT_LT(data.c.norm(), 1e-15);
  }
}

// Σ τ_i θ̇_i = d/dt (T + V): the power the motors put in is the energy the bodies gain.
void expect_power_balance(const Robot& robot, const SpiralPath& path) {
  const test::PowerCheck c = test::power_balance(robot, robot, path, 1e-5, 0.02, 0.02, path.duration() - 0.02);
  EXPECT_TRUE(c.ok);
  EXPECT_GT(c.peak, 1.0);             // W: the check is not vacuous
  EXPECT_LT(c.worst, 1e-6 * c.peak);  // difference truncation ~1e-9 W
}

TEST(Dynamics, PowerBalanceAlongTheSpiral) {
  const SpiralPath path = *paper_trajectory("spiral");
  expect_power_balance(test::robot_for(path), path);
}

TEST(Dynamics, PowerBalanceOnAnAsymmetricRobotAlongEveryPath) {
  for (std::string_view name : test::kPaths) expect_power_balance(perturbed_robot(), *paper_trajectory(name));
}

TEST(Dynamics, LoadXMotorsTwoAndThreeMirrorEachOther) {
  const SpiralPath path = *paper_trajectory("load-x");
  const Robot robot = test::robot_for(path);
  Data data;
  double worst = 0, spread = 0;
  for (double t = 0; t <= path.duration(); t += 0.001) {
    const TrajectoryPoint pt = sample(path, t);
    ASSERT_EQ(inverse_dynamics(robot, data, pt.p, pt.v, pt.a), Status::Ok);
    worst = std::max(worst, std::abs(data.tau[1] - data.tau[2]));
    spread = std::max(spread, std::abs(data.tau[0] - data.tau[1]));
  }
  EXPECT_LT(worst, 1e-12);
  EXPECT_GT(spread, 0.1);  // motor 1 differs: the test could tell a wrong symmetry
}

// The paper's Fig. 5 along the spiral: the inertia term M d̈ dominates the
// variation of τ, the velocity term is small, the gravity term nearly constant.
TEST(Dynamics, SpiralTorqueSplitMatchesThePapersFindings) {
  const SpiralPath path = *paper_trajectory("spiral");
  const Robot robot = test::robot_for(path);
  Data data;
  TorqueSample s;
  const int n = 2001;
  Eigen::Matrix<double, Eigen::Dynamic, 3> tau(n, 3), in(n, 3), vel(n, 3), grav(n, 3);
  for (int k = 0; k < n; ++k) {
    ASSERT_EQ(evaluate(robot, data, sample(path, k * path.duration() / (n - 1)), s), Status::Ok);
    tau.row(k) = s.tau.transpose();
    in.row(k) = s.tau_inertia.transpose();
    vel.row(k) = s.tau_velocity.transpose();
    grav.row(k) = s.tau_gravity.transpose();
  }
  for (int i = 0; i < 3; ++i) {
    const auto centred = [&](const auto& m) { return (m.col(i).array() - m.col(i).mean()).matrix(); };
    const double peak_in = in.col(i).cwiseAbs().maxCoeff();
    const double peak_vel = vel.col(i).cwiseAbs().maxCoeff();
    const double range_g = grav.col(i).maxCoeff() - grav.col(i).minCoeff();
    const double range_in = in.col(i).maxCoeff() - in.col(i).minCoeff();
    const double corr = centred(tau).dot(centred(in)) / (centred(tau).norm() * centred(in).norm());
    EXPECT_LT(peak_vel, 0.1 * peak_in) << "motor " << i + 1;      // measured ≈ 0.06–0.07
    EXPECT_LT(range_g, 0.15 * range_in) << "motor " << i + 1;     // measured ≈ 0.11–0.13
    EXPECT_LT(range_g, 0.3 * std::abs(grav.col(i).mean())) << "motor " << i + 1;
    EXPECT_GT(corr, 0.95) << "motor " << i + 1;                   // τ's swing is the inertia term's
  }
}

TEST(Dynamics, ExternalForceDoesVirtualWork) {
  const Robot robot = reference_robot();
  Data data;
  const Vec3 f(3.0, -2.0, 5.0);
  for (const State& s : random_states(robot, 50, 6)) {
    ASSERT_EQ(inverse_dynamics(robot, data, s.P, s.v, s.a), Status::Ok);
    const Vec3 tau0 = data.tau;
    ASSERT_EQ(inverse_dynamics(robot, data, s.P, s.v, s.a, f), Status::Ok);
    const Vec3 dtau = data.tau - tau0;
    EXPECT_LT((dtau - data.tau_external).norm(), 1e-14);
    // δW = Σ Δτ_i δd_i / r_i = −f·δP for any δP, with δd = J δP.
    for (int k = 0; k < 3; ++k) {
      const Vec3 dP = Vec3::Unit(k), dd = data.J * dP;
      double work = 0;
      for (int i = 0; i < 3; ++i) work += dtau[i] * dd[i] / robot.drive[i].r;
      EXPECT_NEAR(work, -f.dot(dP), 1e-12);
    }
  }
}

TEST(Dynamics, FrictionOpposesMotionAndIsOffByDefault) {
  Robot robot = reference_robot();
  EXPECT_EQ(friction_torque(robot, Vec3(0.3, -0.2, 0.0)), Vec3::Zero());
  for (auto& dr : robot.drive) {
    dr.F_c = 0.05;
    dr.F_v = 0.001;
  }
  const Vec3 tf = friction_torque(robot, Vec3(0.3, -0.3, 0.0));
  EXPECT_NEAR(tf[0], 0.05 + 0.001 * 0.3 / 0.031, 1e-6);  // tanh saturated at θ̇ ≈ 9.7 rad/s
  EXPECT_NEAR(tf[1], -tf[0], 1e-15);
  EXPECT_EQ(tf[2], 0.0);
  Data data;
  ASSERT_EQ(inverse_dynamics(robot, data, Vec3(0, 0, -0.9), Vec3(0, 0, -0.2), Vec3::Zero()), Status::Ok);
  EXPECT_LT((data.tau_friction - friction_torque(robot, data.d_dot)).norm(), 1e-15);
}

}  // namespace
