// lindelta's closed-form dynamics against an independent Pinocchio model of
// the same robot (a kinematic tree plus loop closures, see pinocchio_delta.hpp).
#include <gtest/gtest.h>

#include <Eigen/Cholesky>

#include <algorithm>
#include <cstdio>
#include <limits>
#include <random>
#include <stdexcept>
#include <string>

#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/model/robot.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"
#include "support/naive_dynamics.hpp"
#include "support/robots.hpp"
#include "pinocchio_delta.hpp"

namespace lindelta {
namespace {

using oracle::Joints;
using oracle::PinocchioDelta;

const char* spelled(Joints j) { return j == Joints::Compact ? "compact joints" : "elementary joints"; }
constexpr double kTol = 1e-9;  // relative

template <class A, class B>
double rel_err(const A& got, const B& want) {
  return (got - want).cwiseAbs().maxCoeff() / std::max(want.cwiseAbs().maxCoeff(), 1e-12);
}

// Worst relative errors seen by one comparison run, printed for the record.
struct Worst {
  double tau = 0, M = 0, G = 0, c = 0, d = 0;
  void print(const std::string& what) const {
    std::printf("[ oracle ] %-36s max rel err: tau %.2e  M %.2e  G %.2e  c %.2e  d, d_dot, d_ddot %.2e\n",
                what.c_str(), tau, M, G, c, d);
  }
};

// One state: lindelta vs the oracle on τ, M, G, c and the joint motion.
void compare(const Robot& robot, PinocchioDelta& pin, const Vec3& P, const Vec3& xd, const Vec3& xdd,
             Worst& worst, const std::string& where) {
  SCOPED_TRACE(where);
  Data data;
  ASSERT_EQ(inverse_dynamics(robot, data, P, xd, xdd), Status::Ok);
  joint_terms(robot, data);

  ASSERT_TRUE(pin.set_position(P));
  EXPECT_LT(pin.closure_residual(), 1e-12);
  const Vec3 tau = pin.torque(xd, xdd);
  EXPECT_LT(pin.velocity_residual(), 1e-12);
  EXPECT_LT(pin.acceleration_residual(), 1e-9);
  const Vec3 d_ddot = pin.slider_acceleration();
  Vec3 tau_fast;
  ASSERT_TRUE(pin.inverse_dynamics(P, xd, xdd, tau_fast));
  EXPECT_LT(rel_err(tau_fast, tau), kTol) << "the benchmark's route " << tau_fast.transpose();
  EXPECT_LT(rel_err(pin.slider_acceleration(), d_ddot), kTol);
  const double ed = std::max({rel_err(data.d, pin.slider_position()), rel_err(data.d_dot, pin.slider_velocity()),
                              rel_err(data.d_ddot, d_ddot)});
  const Mat3 M = pin.mass_matrix();
  // The oracle's inertia in slider coordinates, R⁻¹M: symmetric, and lindelta's M_d.
  Mat3 M_d = M;
  for (int i = 0; i < 3; ++i) M_d.row(i) /= robot.drive[i].r;
  EXPECT_LT(rel_err(M_d, Mat3(M_d.transpose())), 1e-12);
  EXPECT_LT(rel_err(data.M_d, M_d), kTol) << "lindelta M_d\n" << data.M_d << "\n  oracle R⁻¹M\n" << M_d;
  pin.set_gravity(Vec3::Zero());
  const Vec3 G_free = pin.torque(Vec3::Zero(), Vec3::Zero());  // must be 0
  pin.set_gravity(robot.g);
  const Vec3 G = pin.torque(Vec3::Zero(), Vec3::Zero());
  const Vec3 c = tau - M * d_ddot - G;

  const double scale = tau.cwiseAbs().maxCoeff() + (M * d_ddot).cwiseAbs().maxCoeff();
  const double et = rel_err(data.tau, tau), eM = rel_err(data.M, M), eG = rel_err(data.G, G),
               ec = (data.c - c).cwiseAbs().maxCoeff() / scale;
  EXPECT_LT(et, kTol) << "lindelta tau " << data.tau.transpose() << "\n  oracle tau " << tau.transpose();
  EXPECT_LT(eM, kTol) << "lindelta M\n" << data.M << "\n  oracle M\n" << M;
  EXPECT_LT(eG, kTol) << "lindelta G " << data.G.transpose() << "\n  oracle G " << G.transpose();
  EXPECT_LT(ec, kTol) << "lindelta c " << data.c.transpose() << "\n  oracle c " << c.transpose();
  EXPECT_LT(ed, kTol);
  EXPECT_LT(G_free.cwiseAbs().maxCoeff(), 1e-12);
  worst.tau = std::max({worst.tau, et, rel_err(data.tau, tau_fast)});
  worst.M = std::max(worst.M, eM);
  worst.G = std::max(worst.G, eG);
  worst.c = std::max(worst.c, ec);
  worst.d = std::max(worst.d, ed);
}

// Random states where lindelta's kinematics is Ok (in travel, away from singularities).
struct RandomStates {
  std::mt19937_64 rng{20261213};
  std::uniform_real_distribution<double> u{-1.0, 1.0};
  bool next(const Robot& robot, Vec3& P, Vec3& xd, Vec3& xdd) {
    for (int tries = 0; tries < 10000; ++tries) {
      P = Vec3(0.3 * u(rng), 0.3 * u(rng), -0.95 + 0.25 * u(rng));
      xd = Vec3(u(rng), u(rng), u(rng));               // up to 1 m/s per axis
      xdd = 20.0 * Vec3(u(rng), u(rng), u(rng));       // up to 20 m/s² per axis
      Data data;
      if (kinematics(robot, data, P, xd, xdd) == Status::Ok) return true;
    }
    return false;
  }
};

using test::perturbed_robot;  // every per-chain value differs: no symmetry to hide behind

TEST(OraclePinocchio, AgreesAlongPaperTrajectories) {
  for (const Joints joints : {Joints::Elementary, Joints::Compact}) {
    for (const char* name : {"spiral", "load-x", "load-y"}) {
      const auto path = paper_trajectory(name);
      ASSERT_TRUE(path.has_value()) << name;
      Robot robot = reference_robot();
      robot.m_load = path->payload().value_or(0.0);
      PinocchioDelta pin(robot, joints);
      Worst worst;
      constexpr int n = 50;
      for (int k = 0; k < n; ++k) {
        const double t = path->duration() * k / (n - 1);
        const TrajectoryPoint s = sample(*path, t);
        compare(robot, pin, s.p, s.v, s.a, worst,
                std::string(name) + " t=" + std::to_string(t) + ", " + spelled(joints));
      }
      worst.print(std::string(name) + " (50), " + spelled(joints));
    }
  }
}

// n random reachable states of `robot`, through both spellings of the tree.
void expect_agreement_at_random_states(const Robot& robot, int n, const std::string& label) {
  for (const Joints joints : {Joints::Elementary, Joints::Compact}) {
    PinocchioDelta pin(robot, joints);
    RandomStates states;
    Worst worst;
    for (int k = 0; k < n; ++k) {
      Vec3 P, xd, xdd;
      ASSERT_TRUE(states.next(robot, P, xd, xdd));
      compare(robot, pin, P, xd, xdd, worst, label + " state " + std::to_string(k) + ", " + spelled(joints));
    }
    worst.print(label + " (" + std::to_string(n) + "), " + spelled(joints));
  }
}

TEST(OraclePinocchio, AgreesAtRandomStates) { expect_agreement_at_random_states(reference_robot(), 200, "random"); }

TEST(OraclePinocchio, AgreesOnAnAsymmetricRobot) {
  expect_agreement_at_random_states(perturbed_robot(), 100, "perturbed");
}

// The oracle's M (CRBA on the tree, projected on the closure null space) is the
// same as its own τ(d̈ = e_k) − τ(0) without gravity at rest: the two oracle
// routes agree with each other, not only with lindelta.
TEST(OraclePinocchio, MassMatrixIsTheTorquePerSliderAcceleration) {
  const Robot robot = reference_robot();
  PinocchioDelta pin(robot);
  pin.set_gravity(Vec3::Zero());
  RandomStates states;
  for (int k = 0; k < 20; ++k) {
    Vec3 P, xd, xdd;
    ASSERT_TRUE(states.next(robot, P, xd, xdd));
    ASSERT_TRUE(pin.set_position(P));
    const Mat3 M = pin.mass_matrix();
    EXPECT_LT(rel_err(M, Mat3(M.transpose())), 1e-12);
    Mat3 cols;
    for (int j = 0; j < 3; ++j) cols.col(j) = pin.torque_joint(Vec3::Zero(), Vec3::Unit(j));
    EXPECT_LT(rel_err(cols, M), kTol) << "CRBA route\n" << M << "\nRNEA columns\n" << cols;
    EXPECT_EQ(M.llt().info(), Eigen::Success) << "M not positive definite";
  }
}

// The comparison is sharp: a 1% error in one link mass, or a forgotten rotor
// inertia, is many orders of magnitude above the tolerance.
TEST(OraclePinocchio, DetectsAWrongModel) {
  const Robot robot = reference_robot();
  const auto path = paper_trajectory("spiral");
  ASSERT_TRUE(path.has_value());
  const TrajectoryPoint s = sample(*path, 0.7);
  Data data;
  ASSERT_EQ(inverse_dynamics(robot, data, s.p, s.v, s.a), Status::Ok);

  Robot heavier = robot;
  heavier.chain[1].m_l *= 1.01;
  PinocchioDelta pin_heavier(heavier);
  ASSERT_TRUE(pin_heavier.set_position(s.p));
  EXPECT_GT(rel_err(data.tau, pin_heavier.torque(s.v, s.a)), 1e3 * kTol);

  Robot no_rotor = robot;
  for (auto& dr : no_rotor.drive) dr.J_m = 0;
  PinocchioDelta pin_no_rotor(no_rotor);
  ASSERT_TRUE(pin_no_rotor.set_position(s.p));
  EXPECT_GT(rel_err(data.tau, pin_no_rotor.torque(s.v, s.a)), 1e3 * kTol);
}

TEST(OraclePinocchio, RejectsUnreachablePositions) {
  PinocchioDelta pin(reference_robot());
  EXPECT_FALSE(pin.set_position(Vec3(0, 0, -5.0)));
  EXPECT_FALSE(pin.set_position(Vec3(0, 0, std::numeric_limits<double>::quiet_NaN())));
  Robot bad = reference_robot();
  bad.chain[2].s *= 2.0;
  EXPECT_THROW(PinocchioDelta{bad}, std::invalid_argument);
}

// The benchmark's naive dynamic-size baseline computes the same torques.
TEST(NaiveBaseline, AgreesWithLindelta) {
  const Robot robot = perturbed_robot();
  const naive::NaiveRobot nr = naive::to_naive(robot);
  RandomStates states;
  double worst = 0;
  for (int k = 0; k < 200; ++k) {
    Vec3 P, xd, xdd;
    ASSERT_TRUE(states.next(robot, P, xd, xdd));
    Data data;
    ASSERT_EQ(inverse_dynamics(robot, data, P, xd, xdd), Status::Ok);
    const Eigen::VectorXd tau = naive::inverse_dynamics(nr, P, xd, xdd);
    ASSERT_EQ(tau.size(), 3);
    const double e = rel_err(Vec3(tau), data.tau);
    EXPECT_LT(e, kTol) << "state " << k;
    worst = std::max(worst, e);
  }
  std::printf("[ naive  ] random (200 states) max rel err tau %.2e\n", worst);
  EXPECT_EQ(naive::inverse_dynamics(nr, Vec3(0, 0, -5.0), Vec3::Zero(), Vec3::Zero()).size(), 0);
}

}  // namespace
}  // namespace lindelta
