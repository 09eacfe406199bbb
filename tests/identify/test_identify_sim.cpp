// Identification on the simulated robot, end to end: a hidden true machine
// (its own YAML + URDF, named by sim.plant) moved by the simulated drives while
// the controller runs the shipped model; an excitation run, fit(), the
// identified setup written and read back, and a validation run on another
// path whose torque the identified model predicts to the sensor noise.
// Built twice: against the lindelta plant (test_identify_sim) and against
// Pinocchio's (test_identify_sim_pinocchio, LINDELTA_TEST_PINOCCHIO_ENGINE).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "lindelta/identify/excitation.hpp"
#include "lindelta/identify/identify.hpp"
#include "lindelta/identify/validate.hpp"
#include "lindelta/identify/write_setup.hpp"
#include "lindelta/run/run.hpp"
#include "synthetic_log.hpp"
#ifdef LINDELTA_TEST_PINOCCHIO_ENGINE
#include "lindelta/sim/pinocchio_plant.hpp"
#endif

using namespace lindelta;
using namespace lindelta::identify;
namespace fs = std::filesystem;

namespace {

const std::string kSource = LINDELTA_SOURCE_DIR;
constexpr double kNoise = 0.005;

std::string slurp(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The folder with the machine (machine.yaml + .urdf) and the model (model.yaml
// naming it as its plant), made once for all tests here.
struct Rig {
  fs::path dir;
  Setup model;
  Robot machine;
  Rig() : dir(fs::temp_directory_path() / ("lindelta-identify-sim-" + std::to_string(::getpid()))) {
    fs::remove_all(dir);
    fs::create_directories(dir);
    const std::string shipped = kSource + "/config/lindelta.yaml";
    machine = test::hidden_machine(load_setup(shipped).robot);
    write_setup(shipped, machine, (dir / "machine.yaml").string(), "the hidden machine of test_identify_sim");
    std::string text = slurp(shipped);
    const auto replace = [&](const std::string& from, const std::string& to) {
      const std::size_t at = text.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      if (at != std::string::npos) text.replace(at, from.size(), to);
    };
    replace("urdf: lindelta.urdf", "urdf: " + kSource + "/config/lindelta.urdf");
    replace("  torque_noise: 0.0 ", "  torque_noise: " + std::to_string(kNoise) + " ");
    replace("  seed: 1 ", "  plant: machine.yaml\n  seed: 7 ");
#ifdef LINDELTA_TEST_PINOCCHIO_ENGINE
    sim::use_pinocchio_engine();
    replace("  engine: lindelta ", "  engine: pinocchio ");
#endif
    std::ofstream(dir / "model.yaml") << text;
    model = load_setup((dir / "model.yaml").string());
  }
  ~Rig() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
  run::RunOptions options(const std::string& tag) const {
    run::RunOptions o;
    o.pace = false;
    o.realtime = false;
    o.out_dir = (dir / tag).string();
    return o;
  }
};

Rig& rig() {
  static Rig r;
  return r;
}

// One excitation run for the tests that need it.
const RunLog& excitation_log() {
  static const RunLog log = [] {
    ExcitationOptions o;
    o.evaluations = 1500;
    o.duration = 150.0;  // the link masses need it: about 0.6 % σ each at 5 mN·m noise
    const Excitation ex = design_excitation(rig().model.robot, rig().model.config.limits,
                                            rig().model.config.limits.max_torque, 1000.0, o);
    run::RunOptions opt = rig().options("excitation");
    opt.path = std::make_shared<const FourierTrajectory>(ex.trajectory);
    // CST, as docs/identification.md advises: in CSP the drive's position loop
    // adds torque inside each period that the period-mean torque paired with
    // the mid-period state misreads as viscous friction (+2..5 %, 5-11 σ).
    opt.mode = DriveMode::Cst;
    const run::RunResult r = run::run(rig().model, opt);
    EXPECT_TRUE(r.completed) << r.error;
    return read_run_log(opt.out_dir);
  }();
  return log;
}

}  // namespace

TEST(SimPlant, TheMachineIsNotTheModel) {
  const lindelta::Setup& m = rig().model;
  ASSERT_TRUE(m.config.sim.machine.has_value());
  EXPECT_NEAR(m.config.sim.machine->m_p, rig().machine.m_p, 1e-9);
  EXPECT_NEAR(m.config.sim.machine->chain[2].m_l, rig().machine.chain[2].m_l, 1e-9);
  EXPECT_NEAR(m.config.sim.machine->drive[1].F_c, rig().machine.drive[1].F_c, 1e-9);
  EXPECT_EQ(m.robot.m_p, load_setup(kSource + "/config/lindelta.yaml").robot.m_p);  // the model is untouched
  // The model's own prediction along load-y is now visibly wrong (it was 0.002 N·m with the plant = model).
  run::RunOptions opt = rig().options("model-loady");
  opt.trajectory = "load-y";
  const run::RunResult r = run::run(m, opt);
  ASSERT_TRUE(r.completed) << r.error;
  for (int i = 0; i < 3; ++i) EXPECT_GT(r.report.path.rms_diff[i], 0.02) << "motor " << i + 1;
}

// Honest to its σ: every parameter within 4 σ of the truth, plus a floor of
// 0.1 % of the true value for what the pipeline itself leaves (measured on
// noise-free CST runs: ≤ 0.05 % for F_v, ≤ 0.11 % for J_m, ≤ 0.23 % for the
// link masses, whose σ is 0.6 %). A parameter off by more fails, whatever its σ.
TEST(IdentifySim, RecoversTheHiddenMachineWithin4Sigma) {
  const Identification id = fit(rig().model.robot, {excitation_log()}, {});
  EXPECT_EQ(id.base.rank, kNumDynParams);
  DynParams truth = dyn_params(rig().machine);
  truth[0] = rig().machine.m_p;
  std::printf("engine %s\n%-5s %12s %12s %12s %8s %8s %7s\n", to_string(rig().model.config.sim.engine).data(), "",
              "model", "true", "identified", "error", "rel. σ", "error/σ");
  for (const Estimate& e : id.estimates) {
    const double err = e.value - truth[e.index];
    std::printf("%-5s %12.5g %12.5g %12.5g %+7.2f%% %7.2f%% %+7.2f\n", e.name.c_str(), e.prior, truth[e.index], e.value,
                100 * err / truth[e.index], 100 * e.rel_stddev, err / e.stddev);
    EXPECT_LE(std::abs(err), 4 * e.stddev + 1e-3 * std::abs(truth[e.index]))
        << e.name << ": identified " << e.value << ", true " << truth[e.index] << " (σ " << e.stddev << ")";
  }
  // The fit's residual is the sensor noise through the 20 Hz filter, √(2·20/1000) of it.
  const double filtered_noise = kNoise * std::sqrt(2 * 20.0 / 1000.0);
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(id.sigma[i], filtered_noise, 0.25 * filtered_noise) << "motor " << i + 1;
}

TEST(IdentifySim, IdentifiedSetupPredictsAnotherPathToTheNoise) {
  const Identification id = fit(rig().model.robot, {excitation_log()}, {});
  const WrittenSetup w = write_setup((rig().dir / "model.yaml").string(), id.robot, (rig().dir / "ID.yaml").string());
  EXPECT_FALSE(w.changes.empty());
  const lindelta::Setup ided = load_setup(w.yaml);
  ASSERT_TRUE(ided.config.sim.machine.has_value()) << "sim.plant kept (rebased)";
  EXPECT_NEAR(ided.config.sim.machine->m_p, rig().machine.m_p, 1e-9);
  // Validation on load-x (0.1 kg, another path): before ≫ noise, after ≈ noise.
  run::RunOptions opt = rig().options("validate-loadx");
  opt.trajectory = "load-x";
  const run::RunResult r = run::run(rig().model, opt);
  ASSERT_TRUE(r.completed) << r.error;
  const RunLog log = read_run_log(opt.out_dir);
  const Validation v = validate(rig().model.robot, ided.robot, log, FilterOptions{}, (rig().dir / "validate.csv").string());
  // The floor: the true machine's own parameters predict no better.
  const Validation floor = validate(rig().machine, rig().machine, log, FilterOptions{});
  EXPECT_EQ(v.payload, 0.1);
  const double filtered_noise = kNoise * std::sqrt(2 * 20.0 / 1000.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_GT(v.rms_before[i], 4 * kNoise) << "motor " << i + 1;
    EXPECT_GT(floor.rms_after[i], kNoise) << "motor " << i + 1;
    EXPECT_LT(v.rms_after[i], 1.05 * floor.rms_after[i]) << "motor " << i + 1;
    EXPECT_LT(v.rms_after[i], 1.2 * kNoise) << "motor " << i + 1 << ": down to the noise";
    EXPECT_LT(v.rms_after_filtered[i], 1.5 * filtered_noise) << "motor " << i + 1;
    std::printf("motor %d: rms before %.4f, after %.4f, true parameters %.4f; filtered: before %.4f after %.4f (noise %.4f)\n",
                i + 1, v.rms_before[i], v.rms_after[i], floor.rms_after[i], v.rms_before_filtered[i],
                v.rms_after_filtered[i], filtered_noise);
  }
  EXPECT_TRUE(fs::exists(rig().dir / "validate.csv"));
}
