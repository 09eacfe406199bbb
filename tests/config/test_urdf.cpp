// The URDF loader: the shipped file is lindelta-ref, and per-chain values of a
// non-symmetric machine reach the model (which then stays self-consistent).
#include <console_bridge/console.h>
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "lindelta/config/load.hpp"
#include "support/model_checks.hpp"
#include "lindelta/model/dynamics.hpp"
#include "lindelta/model/kinematics.hpp"
#include "lindelta/trajectory/paper_trajectory.hpp"

using namespace lindelta;

namespace {

const std::string kUrdf = std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.urdf";

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string fmt(const Vec3& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "%.17g %.17g %.17g", v.x(), v.y(), v.z());
  return buf;
}

// Replaces the first `from` after `anchor` (both must exist).
void replace_after(std::string& text, const std::string& anchor, const std::string& from,
                   const std::string& to) {
  const std::size_t a = text.find(anchor);
  ASSERT_NE(a, std::string::npos) << anchor;
  const std::size_t f = text.find(from, a);
  ASSERT_NE(f, std::string::npos) << from;
  text.replace(f, from.size(), to);
}

void expect_chains_equal(const Robot& a, const Robot& b, double tol) {
  for (int i = 0; i < 3; ++i) {
    SCOPED_TRACE("chain " + std::to_string(i + 1));
    const Chain &x = a.chain[i], &y = b.chain[i];
    EXPECT_LE((x.f0 - y.f0).norm(), tol);
    EXPECT_LE((x.s - y.s).norm(), tol);
    EXPECT_LE((x.b - y.b).norm(), tol);
    EXPECT_NEAR(x.l, y.l, tol);
    EXPECT_NEAR(x.m_s, y.m_s, tol);
    EXPECT_NEAR(x.m_l, y.m_l, tol);
    EXPECT_NEAR(x.d_min, y.d_min, tol);
    EXPECT_NEAR(x.d_max, y.d_max, tol);
  }
  EXPECT_NEAR(a.m_p, b.m_p, tol);
}

TEST(Urdf, ShippedFileIsTheReferenceRobot) {
  const Robot loaded = load_urdf(kUrdf);
  const Robot ref = reference_robot();
  EXPECT_EQ(loaded.name, "lindelta-ref");
  expect_chains_equal(loaded, ref, 1e-12);
  for (const Chain& ch : loaded.chain) EXPECT_NEAR(ch.s.norm(), 1.0, 1e-15);
  // The URDF carries no drive data: left unset rather than guessed.
  for (const Drive& d : loaded.drive) EXPECT_EQ(d.r, 0.0);
}

TEST(Urdf, TextAndFileLoadersAgree) {
  const Robot a = load_urdf(kUrdf), b = parse_urdf(slurp(kUrdf), "in-memory.urdf");
  expect_chains_equal(a, b, 0.0);
}

// One rail tilted 4° further about its own tilt axis and moved 5 mm, link 2
// lengthened by 5 mm, chain 2 heavier: a calibrated, non-symmetric machine.
struct Tilted {
  Robot robot;
  Vec3 s2, f0_2;
  double l2 = 0.605;
};

Tilted tilted_robot() {
  Tilted t;
  const Robot ref = reference_robot();
  const Vec3 s = ref.chain[1].s;
  const Vec3 axis = s.cross(Vec3::UnitZ()).normalized();  // horizontal, across the rail
  t.s2 = Eigen::AngleAxisd(4.0 * M_PI / 180.0, axis) * s;
  t.f0_2 = ref.chain[1].f0 + Vec3(0.003, -0.004, 0.0);
  std::string text = slurp(kUrdf);
  replace_after(text, "<joint name=\"rail_2\"", "<axis xyz=\"0.307830737662829 -0.533178477763426 -0.788010753606722\"/>",
                "<axis xyz=\"" + fmt(2.0 * t.s2) + "\"/>");  // not unit: the loader normalises
  replace_after(text, "<joint name=\"rail_2\"",
                "<origin xyz=\"-0.299389650507781 0.518558085939767 0.0400179958961678\"",
                "<origin xyz=\"" + fmt(t.f0_2) + "\"");
  replace_after(text, "<joint name=\"link_2_tip_joint\"", "xyz=\"0 0 -0.6\"", "xyz=\"0 0 -0.605\"");
  replace_after(text, "<link name=\"link_2\"", "xyz=\"0 0 -0.3\"", "xyz=\"0 0 -0.3025\"");
  replace_after(text, "<link name=\"link_2\"", "<mass value=\"0.12\"/>", "<mass value=\"0.15\"/>");
  replace_after(text, "<link name=\"slider_2\"", "<mass value=\"0.80\"/>", "<mass value=\"0.95\"/>");
  t.robot = parse_urdf(text, "tilted.urdf");
  for (int i = 0; i < 3; ++i) t.robot.drive[i] = ref.drive[i];
  t.robot.m_load = 0.1;
  return t;
}

TEST(Urdf, PerChainValuesAreHonoured) {
  const Tilted t = tilted_robot();
  const Robot ref = reference_robot();
  const Chain& c2 = t.robot.chain[1];
  EXPECT_LT((c2.s - t.s2).norm(), 1e-12);
  EXPECT_GT((c2.s - ref.chain[1].s).norm(), 0.06);  // really tilted (4° ≈ 0.07)
  EXPECT_LT((c2.f0 - t.f0_2).norm(), 1e-12);
  EXPECT_NEAR(c2.l, t.l2, 1e-12);
  EXPECT_NEAR(c2.m_l, 0.15, 1e-15);
  EXPECT_NEAR(c2.m_s, 0.95, 1e-15);
  for (int i : {0, 2}) {  // the other chains are untouched
    EXPECT_LT((t.robot.chain[i].s - ref.chain[i].s).norm(), 1e-12);
    EXPECT_NEAR(t.robot.chain[i].l, ref.chain[i].l, 1e-12);
  }
}

TEST(Urdf, TiltedRailKeepsForwardOfInverseKinematics) {
  const test::RoundTrip r = test::fk_round_trip(tilted_robot().robot, Vec3(-0.12, -0.12, -1.05), Vec3(0.12, 0.12, -0.80), 0.02);
  std::printf("FK(IK(P)) on the tilted robot: %d points, worst |P' - P| = %.3g m\n", r.points, r.worst);
  EXPECT_TRUE(r.ok);
  EXPECT_GT(r.points, 1000);  // most of the grid is in the workspace
  EXPECT_LT(r.worst, 1e-9);
}

TEST(Urdf, TiltedRailKeepsPowerBalance) {
  const Robot robot = tilted_robot().robot;
  const SpiralPath path = *paper_trajectory("spiral");
  const test::PowerCheck c = test::power_balance(robot, robot, path, 1e-4, 0.05, 0.05, path.duration() - 0.05);
  std::printf("power balance on the tilted robot: max |P_motor| = %.3g W, worst residual = %.3g W\n", c.peak, c.worst);
  EXPECT_TRUE(c.ok);
  EXPECT_GT(c.peak, 0.5);  // a path that does real work [W]
  EXPECT_LT(c.worst, 1e-5 * c.peak);
}

// Power balance is no tautology: a model that ignored the loaded chain-2
// values (here: the reference robot's torques on the tilted machine) breaks it.
TEST(Urdf, PowerBalanceDetectsAWrongModel) {
  const Robot robot = tilted_robot().robot;
  Robot wrong = reference_robot();
  wrong.m_load = 0.1;
  const test::PowerCheck c = test::power_balance(wrong, robot, *paper_trajectory("spiral"), 1e-4, 0.1, 0.1, 1.9);
  std::printf("power residual of the wrong model: %.3g W\n", c.worst);
  EXPECT_GT(c.worst, 1e-2);
}

// The loader silences urdfdom only while it parses: a program's own
// console_bridge handler and level are back afterwards.
TEST(Urdf, ConsoleBridgeHandlerIsRestored) {
  struct Keep : console_bridge::OutputHandler {
    std::vector<std::string> seen;
    void log(const std::string& text, console_bridge::LogLevel, const char*, int) override {
      seen.push_back(text);
    }
  } mine;
  console_bridge::useOutputHandler(&mine);
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_DEBUG);
  EXPECT_THROW(load_urdf(std::string(LINDELTA_SOURCE_DIR) + "/tests/config/bad/no_limit.urdf"), ConfigError);
  EXPECT_TRUE(mine.seen.empty());  // urdfdom's complaint went into the ConfigError
  EXPECT_EQ(console_bridge::getLogLevel(), console_bridge::CONSOLE_BRIDGE_LOG_DEBUG);
  CONSOLE_BRIDGE_logInform("after");
  console_bridge::restorePreviousOutputHandler();
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_WARN);
  ASSERT_EQ(mine.seen.size(), 1u);
  EXPECT_EQ(mine.seen[0], "after");
}

}  // namespace
