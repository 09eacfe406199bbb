// config/lindelta.yaml → ControllerConfig + the drive half of the Robot.
// The schema is the annotated config/lindelta.yaml; every key is checked here.
#include <fmt/format.h>
#include <yaml-cpp/depthguard.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <numbers>
#include <string>

#include "lindelta/canopen/interpolation_period.hpp"
#include "lindelta/config/load.hpp"
#include "drive_profile_reader.hpp"
#include "homing_reader.hpp"
#include "lindelta/config/number_text.hpp"
#include "lindelta/control/gains.hpp"
#include "read_text.hpp"
#include "setup_rules.hpp"
#include "lindelta/io/file_kind.hpp"
#include "urdf_model.hpp"
#include "yaml_reader.hpp"

namespace lindelta {
namespace {

using config_detail::fail_at;
using config_detail::Map;
using config_detail::non_negative;
using config_detail::num;
using config_detail::positive;
using config_detail::Range;

constexpr std::size_t kMaxYamlBytes = 1u << 20;

// "generic current" / "temperature, voltage" -> the names' bits in `table`; "" -> 0.
template <std::size_t N>
std::uint32_t bits_of(const Map& m, const char* key, const std::array<const char*, N>& table) {
  std::uint32_t bits = 0;
  std::string s = m.string(key), word;
  for (char& c : s)
    if (c == ',') c = ' ';
  std::istringstream words(s);
  while (words >> word) {
    std::size_t i = 0;
    while (i < N && (table[i] == nullptr || word != table[i])) ++i;
    if (i == N) {
      std::string names;
      for (const char* t : table)
        if (t) names += std::string(names.empty() ? "" : ", ") + t;
      m.fail(key, "unknown name '" + word + "' (known: " + names + ")");
    }
    bits |= 1u << i;
  }
  return bits;
}

// drives: what every drive is asked at bring-up, and which of its EMCYs stop a run.
void read_drives(const Map& top, ControllerConfig& cfg) {
  const Map m = top.map("drives", {"quick_stop_option", "quick_stop_deceleration", "emcy_stop_register",
                                   "emcy_stop_classes"});
  if (m.has("quick_stop_option"))
    cfg.quick_stop.option_code = static_cast<std::int16_t>(m.integer("quick_stop_option", -32768, 8));
  cfg.quick_stop.deceleration = m.number_or("quick_stop_deceleration", non_negative(1e4), cfg.quick_stop.deceleration);
  // Error register bits 0..7 (6 is reserved) and the EmcyClass enumerators, in order.
  static constexpr std::array<const char*, 8> reg{"generic", "current", "voltage", "temperature",
                                                  "communication", "device_profile", nullptr, "manufacturer"};
  static constexpr std::array<const char*, canopen::emcy_class_count> cls{
      nullptr, "generic", "current", "voltage", "temperature", "device_hardware", "device_software",
      "additional_modules", "monitoring", "communication", "protocol", "external", "additional_functions",
      "device_specific", "unknown"};
  if (m.has("emcy_stop_register"))
    cfg.emcy.stop_register_bits = static_cast<std::uint8_t>(bits_of(m, "emcy_stop_register", reg));
  if (m.has("emcy_stop_classes")) cfg.emcy.stop_classes = bits_of(m, "emcy_stop_classes", cls);
}
// A cycle rate 0x60C2 cannot express, and the nearest ones it can.
std::string cycle_rate_problem(double rate) {
  double below = 0, above = 1e300;
  for (int index = -6; index <= 0; ++index)
    for (int v = 1; v <= 255; ++v) {
      const double f = 1.0 / (v * std::pow(10.0, index));
      if (f < rate) below = std::max(below, f);
      if (f > rate) above = std::min(above, f);
    }
  const auto hz = [](double f) { return short_number(f) + " Hz (" + short_number(1e3 / f) + " ms)"; };
  return "a period of " + short_number(1e3 / rate) + " ms, which 0x60C2 (1..255 × 10^n s) cannot express; the " +
         "nearest rates it can are " + hz(below) + " and " + hz(above) + " (got " + short_number(rate) + ")";
}


// Why a file the setup names cannot be read: "no such file 'x.urdf'", "'/tmp' is a directory, ...".
std::string input_problem(const std::string& path) {
  if (io::file_kind(path) == io::FileKind::Missing) return "no such file '" + path + "'";
  const std::string why = io::read_problem(path);
  return why.empty() ? why : "'" + path + "' " + why;
}

// Axis fields that go to Robot::drive[i] and ControllerConfig::axis[i].
void read_axis(const Map& a, Drive& drive, canopen::AxisConfig& axis) {
  axis.node_id = static_cast<int>(a.integer("node_id", 1, 127));
  if (const int master = canopen::MasterConfig{}.master_node; axis.node_id == master)
    a.fail("node_id", "node id " + std::to_string(master) + " is the controller's own: its heartbeat (COB-ID 0x" +
                          fmt::format("{:03X}", 0x700 + master) + "), which every drive watches, would clash with the "
                          "drive's; give 1.." + std::to_string(master - 1));
  drive.r = a.number("pulley_radius", positive(1.0));
  axis.pulley_radius = drive.r;
  const Map in = a.map("inertia", {"rotor", "coupling", "pulley"});
  // Summed in this order so the reference values reproduce J_m bit for bit.
  drive.J_m = in.number("rotor", non_negative(1.0)) + in.number("coupling", non_negative(1.0)) +
              in.number("pulley", non_negative(1.0));
  if (!(drive.J_m > 0)) a.fail("inertia", "rotor + coupling + pulley must be > 0 (got 0)");
  if (a.has("friction")) {
    const Map f = a.map("friction", {"coulomb", "viscous", "smoothing"});
    drive.F_c = f.number_or("coulomb", non_negative(100.0), 0.0);
    drive.F_v = f.number_or("viscous", non_negative(100.0), 0.0);
    drive.w_c = f.number_or("smoothing", positive(1e3), drive.w_c);
  }
  axis.counts_per_rev = a.number("counts_per_rev", Range{1, 4294967296.0});
  if (axis.counts_per_rev != std::floor(axis.counts_per_rev))
    a.fail("counts_per_rev", "must be a whole number of encoder counts (got " + num(axis.counts_per_rev) + ")");
  const long long pol = a.integer("polarity", -1, 1);
  if (pol == 0) a.fail("polarity", "must be 1 or -1 (got 0)");
  axis.polarity = static_cast<int>(pol);
  axis.home_offset = a.number("home_offset", Range{-100, 100});
  axis.rated_torque = a.number("rated_torque", positive(1e4));
  // 0x6076 holds whole mN·m: a value that rounds to 0 there reads back as 0 from the drive.
  if (std::round(axis.rated_torque * 1000.0) < 1)
    a.fail("rated_torque", "must be at least 0.0005 N·m: the drive's 0x6076 holds whole mN·m, and " +
                               num(axis.rated_torque) + " N·m rounds to 0 there");
  axis.max_torque = a.number("max_torque", positive(1e4));
  if (axis.max_torque < axis.rated_torque)
    a.fail("max_torque", "must be >= rated_torque " + num(axis.rated_torque) + " (got " +
                             num(axis.max_torque) + ")");
  // Torques travel in per-mille of the rated torque, in an INTEGER16 (0x6071, 0x60B2).
  if (axis.max_torque / axis.rated_torque * 1000.0 > 32767.0)
    a.fail("max_torque", "must be at most 32.767 × rated_torque = " + num(32.767 * axis.rated_torque) +
                             " N·m: torques go to the drive in per-mille of 0x6076 as 16-bit integers (got " +
                             num(axis.max_torque) + ")");
}

Setup parse(const YAML::Node& root, const std::string& file, bool is_plant);

// sim.plant: another setup (YAML + URDF) for the machine the simulated drives
// move, relative to the folder of `file`; it may not name a plant of its own.
void read_plant(const Map& s, const std::string& file, sim::PlantConfig& sim) {
  namespace fs = std::filesystem;
  const std::string name = s.string("plant");
  if (name.empty()) s.fail("plant", "must name the setup (YAML) of the simulated machine");
  fs::path p(name);
  if (p.is_relative()) p = fs::path(file).parent_path() / p;
  const std::string path = p.lexically_normal().string();
  std::error_code ec;
  if (const std::string why = input_problem(path); !why.empty())
    s.fail("plant", why + " (the path is relative to the folder of " + file + ")");
  if (fs::equivalent(path, file, ec)) s.fail("plant", "names this file itself; it must be another setup");
  const std::string text = config_detail::read_text(path, kMaxYamlBytes);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    fail_at(path, e.mark, "YAML", "malformed: " + e.msg);
  }
  try {
    const Setup machine = parse(root, path, true);
    sim.machine = machine.robot;
    sim.machine_urdf = machine.config.urdf_path;
    std::array<double, 3> home{};
    for (std::size_t i = 0; i < 3; ++i) home[i] = machine.config.axis[i].home_offset;
    sim.machine_home_offset = home;  // where the machine's encoders really count from
  } catch (const YAML::Exception& e) {
    fail_at(path, e.mark, "YAML", e.msg);
  }
  sim.machine_setup = path;
}

// sim.tracker: a simulated measuring device (sim/tracker.hpp) for calibration runs.
void read_tracker(const Map& s, sim::PlantConfig& sim) {
  const Map t = s.map("tracker", {"noise", "frame", "settle"});
  sim::TrackerConfig tc;
  tc.noise = t.number_or("noise", non_negative(0.1), tc.noise);
  tc.settle = t.number_or("settle", positive(60), tc.settle);
  if (t.has("frame")) {
    const Map f = t.map("frame", {"xyz", "rpy"});
    if (f.has("xyz")) {
      const std::vector<double> v = f.numbers("xyz", 3, Range{-100, 100});
      tc.xyz = Vec3(v[0], v[1], v[2]);
    }
    if (f.has("rpy")) {
      const std::vector<double> v = f.numbers("rpy", 3, Range{-10, 10});
      tc.rpy = Vec3(v[0], v[1], v[2]);
    }
  }
  sim.tracker = tc;
}

// controller.following_error: the CST supervision window (CSP: the drive's own).
void read_following_error(const Map& f, FollowingErrorLimit& fe) {
  fe.window = f.number_or("window", positive(1.0), fe.window);
  fe.time = f.number_or("time", non_negative(10.0), fe.time);
}

// lifecycle: the run's timeouts, standstill and the final power state; every key optional.
void read_lifecycle(const Map& top, controller::LifecycleConfig& lc) {
  const Map m = top.map("lifecycle", {"feedback_timeout", "settle_time", "enable_timeout", "start_hold",
                                      "standstill_velocity", "standstill_cycles", "standstill_timeout",
                                      "disable_timeout", "final_state"});
  lc.feedback_timeout = m.number_or("feedback_timeout", positive(600), lc.feedback_timeout);
  lc.settle_time = m.number_or("settle_time", non_negative(10), lc.settle_time);
  lc.enable_timeout = m.number_or("enable_timeout", positive(600), lc.enable_timeout);
  lc.start_hold = m.number_or("start_hold", non_negative(60), lc.start_hold);
  lc.standstill_velocity = m.number_or("standstill_velocity", positive(1.0), lc.standstill_velocity);
  lc.standstill_cycles = static_cast<int>(m.integer_or("standstill_cycles", 1, 100000, lc.standstill_cycles));
  lc.standstill_timeout = m.number_or("standstill_timeout", positive(600), lc.standstill_timeout);
  lc.disable_timeout = m.number_or("disable_timeout", positive(600), lc.disable_timeout);
  if (m.has("final_state")) {
    const std::string f = m.string("final_state");
    if (f == "disable_voltage") lc.final_state = controller::FinalState::DisableVoltage;
    else if (f == "shutdown") lc.final_state = controller::FinalState::Shutdown;
    else m.fail("final_state", "must be disable_voltage (Switch on disabled) or shutdown (Ready to switch on), got '" + f + "'");
  }
}

// manual: the jog's speed cap, dead-man, acceleration and jerk; every key optional.
void read_manual(const Map& top, ManualConfig& m) {
  const Map s = top.map("manual", {"max_speed", "deadman", "acceleration", "jerk"});
  m.max_speed = s.number_or("max_speed", positive(2.0), m.max_speed);
  m.deadman = s.number_or("deadman", Range{0.02, 5.0}, m.deadman);
  m.acceleration = s.number_or("acceleration", positive(100), m.acceleration);
  m.jerk = s.number_or("jerk", positive(1e5), m.jerk);
}

// serve: the resident controller (lindelta_ctrl serve); every key optional.
void read_serve(const Map& top, ServeConfig& c) {
  const Map s = top.map("serve", {"override_ramp", "stop_ramp", "queue", "max_connections",
                                  "read_only_without_token", "record_file_mb", "record_files"});
  c.override_ramp = s.number_or("override_ramp", Range{0.01, 10.0}, c.override_ramp);
  c.stop_ramp = s.number_or("stop_ramp", Range{0.01, 10.0}, c.stop_ramp);
  c.queue = static_cast<int>(s.integer_or("queue", 1, 1000, c.queue));
  c.max_connections = static_cast<int>(s.integer_or("max_connections", 1, 1000, c.max_connections));
  c.read_only_without_token = s.boolean_or("read_only_without_token", c.read_only_without_token);
  c.record_file_mb = s.number_or("record_file_mb", Range{0.01, 1e6}, c.record_file_mb);
  c.record_files = static_cast<int>(s.integer_or("record_files", 2, 1000, c.record_files));
}

// robot: the URDF and what URDF has no place for; the payload and the singularity margins.
struct RobotKeys {
  double payload = 0;
  SingularityLimits singular;
};

RobotKeys read_robot(const Map& top, const std::string& file, ControllerConfig& cfg) {
  const Map r = top.map("robot", {"urdf", "payload", "singularity"});
  const std::string urdf = r.string("urdf");
  if (urdf.empty()) r.fail("urdf", "must name the URDF file (relative to this file's folder)");
  namespace fs = std::filesystem;
  fs::path urdf_path(urdf);
  if (urdf_path.is_relative()) urdf_path = fs::path(file).parent_path() / urdf_path;
  cfg.urdf_path = urdf_path.lexically_normal().string();
  if (const std::string why = input_problem(cfg.urdf_path); !why.empty())
    r.fail("urdf", why + " (the path is relative to the folder of " + file + ")");
  RobotKeys k;
  k.payload = r.number("payload", non_negative(1e3));
  const Map sing = r.map("singularity", {"min_transmission", "min_det_jx"});
  k.singular.min_transmission = sing.number("min_transmission", Range{0, 1, true, true});
  k.singular.min_det_Jx = sing.number("min_det_jx", Range{0, 1, true, true});
  return k;
}

void read_controller(const Map& top, ControllerConfig& cfg) {
  const Map c = top.map("controller", {"cycle_rate", "mode", "gains", "following_error", "overspeed"});
  cfg.cycle_rate = c.number("cycle_rate", positive(1e5));
  if (!canopen::interpolation_period(1.0 / cfg.cycle_rate))
    c.fail("cycle_rate", cycle_rate_problem(cfg.cycle_rate));
  const std::string mode = c.string("mode");
  if (mode == "csp")
    cfg.mode = DriveMode::Csp;
  else if (mode == "cst")
    cfg.mode = DriveMode::Cst;
  else
    c.fail("mode", "must be csp (cyclic synchronous position) or cst (cyclic synchronous torque), got '" +
                       mode + "'");
  const Map g = c.map("gains", {"kp", "kd"});
  cfg.gains.kp = g.vec3("kp", positive(1e8));
  cfg.gains.kd = g.vec3("kd", non_negative(1e5));
  if (c.has("following_error")) read_following_error(c.map("following_error", {"window", "time"}), cfg.following_error);
  cfg.overspeed = c.number_or("overspeed", positive(100), 0.0);  // 0: kOverspeedFactor × limits.velocity
  if (cfg.mode == DriveMode::Cst) {
    if (const int i = gains_too_fast_for(cfg.gains, cfg.cycle_rate); i >= 0)
      g.fail("kd", gains_rate_problem(cfg.gains, i, cfg.cycle_rate));
  }
}

// axes: one entry per rail; node ids distinct, the torque limit within each motor's peak.
std::vector<Map> read_axes(const Map& top, const Map& limits, Robot& robot, ControllerConfig& cfg) {
  std::vector<Map> axes =
      top.maps("axes", 3, {"node_id", "pulley_radius", "inertia", "friction", "counts_per_rev",
                           "polarity", "home_offset", "rated_torque", "max_torque", "encoder"});
  for (std::size_t i = 0; i < 3; ++i) {
    read_axis(axes[i], robot.drive[i], cfg.axis[i]);
    config_detail::read_encoder(axes[i], cfg.axis[i]);
    for (std::size_t j = 0; j < i; ++j)
      if (cfg.axis[j].node_id == cfg.axis[i].node_id)
        axes[i].fail("node_id", "node id " + std::to_string(cfg.axis[i].node_id) +
                                    " is already used by axes[" + std::to_string(j) + "]");
    if (cfg.limits.max_torque[i] > cfg.axis[i].max_torque)
      limits.fail("torque", "exceeds axes[" + std::to_string(i) + "].max_torque " +
                                num(cfg.axis[i].max_torque) + " (got " + num(cfg.limits.max_torque[i]) + ")");
  }
  return axes;
}

void read_bus(const Map& top, canopen::BusConfig& bus) {
  const Map b = top.map("bus", {"interface", "bitrate", "sdo_timeout", "boot_timeout",
                                "heartbeat_period", "heartbeat_timeout", "pdo_timeout_cycles", "nmt_reset"});
  config_detail::read_nmt_reset(b, bus);
  bus.interface = b.string("interface");
  if (bus.interface.empty() || bus.interface.size() > 15 || bus.interface.find_first_of("/ \t:") != std::string::npos)
    b.fail("interface", "must be a network interface name of 1 to 15 characters without '/', ':' "
                        "or spaces (got '" + bus.interface + "')");
  bus.bitrate = static_cast<int>(b.integer("bitrate", 1, 1000000));
  constexpr std::array<int, 8> rates{10000, 20000, 50000, 125000, 250000, 500000, 800000, 1000000};
  if (std::find(rates.begin(), rates.end(), bus.bitrate) == rates.end())
    b.fail("bitrate", "must be a CiA 301 bit rate (10000, 20000, 50000, 125000, 250000, 500000, "
                      "800000 or 1000000), got " + std::to_string(bus.bitrate));
  bus.sdo_timeout = b.number("sdo_timeout", positive(60));
  bus.boot_timeout = b.number("boot_timeout", positive(600));
  // 0x1017 and 0x1016 hold whole milliseconds in 16 bits.
  const Range ms16{0.001, 65.535};
  bus.heartbeat_period = b.number("heartbeat_period", ms16);
  bus.heartbeat_timeout = b.number("heartbeat_timeout", ms16);
  for (const char* k : {"heartbeat_period", "heartbeat_timeout"}) {
    const double v = b.number(k, ms16) * 1000.0;
    if (std::abs(v - std::round(v)) > 1e-6)
      b.fail(k, "must be a whole number of milliseconds (got " + num(v / 1000.0) + " s)");
  }
  bus.pdo_timeout_cycles = static_cast<int>(b.integer_or("pdo_timeout_cycles", 1, 1000, bus.pdo_timeout_cycles));
  if (!(bus.heartbeat_timeout > bus.heartbeat_period))
    b.fail("heartbeat_timeout", "must exceed heartbeat_period " + num(bus.heartbeat_period) +
                                    " s, or every drive times out (got " + num(bus.heartbeat_timeout) + " s)");
}

// sim: what the simulated machine differs by, and who integrates it.
void read_sim(const Map& top, const std::string& file, bool is_plant, sim::PlantConfig& sim) {
  const Map s = top.map("sim", {"mass_mismatch", "friction", "friction_coulomb", "friction_viscous",
                                "torque_noise", "substeps", "seed", "plant", "drive", "engine", "start_position",
                                "rails", "tracker"});
  if (s.has("engine")) {
    const std::string e = s.string("engine");
    if (e == "lindelta") sim.engine = sim::Engine::Lindelta;
    else if (e == "pinocchio") sim.engine = sim::Engine::Pinocchio;
    else s.fail("engine", "must be lindelta (the model's own forward dynamics) or pinocchio (Pinocchio's "
                          "constrained dynamics of the URDF's tree), got '" + e + "'");
  }
  sim.mass_mismatch = s.number_or("mass_mismatch", Range{-1, 1, true, false}, sim.mass_mismatch);
  sim.friction = s.boolean_or("friction", sim.friction);
  sim.friction_coulomb = s.number_or("friction_coulomb", non_negative(100), sim.friction_coulomb);
  sim.friction_viscous = s.number_or("friction_viscous", non_negative(100), sim.friction_viscous);
  sim.torque_noise = s.number_or("torque_noise", non_negative(100), sim.torque_noise);
  sim.substeps = static_cast<int>(s.integer_or("substeps", 1, 1000, sim.substeps));
  sim.seed = static_cast<unsigned>(s.integer_or("seed", 0, 4294967295LL, sim.seed));
  if (s.has("plant")) {
    if (is_plant) s.fail("plant", "a plant's setup may not name a plant of its own");
    read_plant(s, file, sim);
  }
  if (s.has("drive")) config_detail::read_drive_profiles(s, sim.drives);
  config_detail::read_sim_start_and_rails(s, sim);
  if (s.has("tracker")) read_tracker(s, sim);
}

// Every position on a rail must be a count the drives can hold: 0x607A and
// 0x6064 are INTEGER32 (beyond it the position saturates and FK reads a wrong pose).
void check_counts_fit(const std::vector<Map>& axes, const Robot& robot, const ControllerConfig& cfg) {
  for (std::size_t i = 0; i < 3; ++i) {
    const canopen::AxisConfig& ax = cfg.axis[i];
    const double per_m = ax.counts_per_rev / (2 * std::numbers::pi * ax.pulley_radius);
    const Chain& ch = robot.chain[i];
    const double far = std::max(std::abs(ch.d_min - ax.home_offset), std::abs(ch.d_max - ax.home_offset));
    if (far * per_m > 2147483647.0)
      axes[i].fail("counts_per_rev",
                   "rail_" + std::to_string(i + 1) + "'s travel [" + num(ch.d_min) + ", " + num(ch.d_max) +
                       "] m lies up to " + short_number(far) + " m from home_offset " + num(ax.home_offset) + ", i.e. " +
                       short_number(far * per_m) +
                       " counts: beyond the 32-bit 0x607A/0x6064 (2147483647); at most " +
                       num(std::floor(2147483647.0 / far * 2 * std::numbers::pi * ax.pulley_radius)) +
                       " counts per revolution fit (got " + num(ax.counts_per_rev) + ")");
  }
}

// limits against the URDF: the speed within each rail's <limit velocity>, limits.position within its travel.
void apply_limits(const Map& l, const config_detail::UrdfModel& model, Robot& robot, const ControllerConfig& cfg) {
  for (std::size_t i = 0; i < 3; ++i)
    if (cfg.limits.max_velocity > model.rail_velocity[i])
      l.fail("velocity", "exceeds the <limit velocity> " + num(model.rail_velocity[i]) + " of rail_" +
                             std::to_string(i + 1) + " in " + cfg.urdf_path + " (got " +
                             num(cfg.limits.max_velocity) + ")");
  if (!l.has("position")) return;
  const std::vector<double> p = l.numbers("position", 2, config_detail::any_finite());
  if (!(p[0] < p[1])) l.fail("position", "needs [lower, upper] with lower < upper");
  for (std::size_t i = 0; i < 3; ++i) {
    Chain& ch = robot.chain[i];
    if (p[0] < ch.d_min || p[1] > ch.d_max)
      l.fail("position", "[" + num(p[0]) + ", " + num(p[1]) + "] leaves the travel [" +
                             num(ch.d_min) + ", " + num(ch.d_max) + "] of rail_" +
                             std::to_string(i + 1) + " in " + cfg.urdf_path);
    ch.d_min = p[0];
    ch.d_max = p[1];
  }
}

Setup parse(const YAML::Node& root, const std::string& file, bool is_plant) {
  Setup setup;
  Robot& robot = setup.robot;
  ControllerConfig& cfg = setup.config;
  cfg.config_path = file;
  if (root.IsNull() || !root.IsDefined())
    fail_at(file, root.Mark(), "", "empty: expected the keys robot, controller, limits, axes, bus");
  const Map top(file, root, "", {"robot", "controller", "limits", "axes", "bus", "drives", "lifecycle", "sim",
                                 "manual", "serve", "homing"});
  const RobotKeys rk = read_robot(top, file, cfg);
  read_controller(top, cfg);
  const Map l = top.map("limits", {"position", "velocity", "acceleration", "torque", "approach_speed"});
  cfg.limits.max_velocity = l.number("velocity", positive(100));
  cfg.limits.max_acceleration = l.number("acceleration", positive(1e4));
  cfg.limits.max_torque = Vec3::Constant(l.number("torque", positive(1e4)));
  cfg.limits.approach_speed = l.number("approach_speed", positive(100));
  const std::vector<Map> axes = read_axes(top, l, robot, cfg);
  read_bus(top, cfg.bus);
  if (top.has("drives")) read_drives(top, cfg);
  if (top.has("lifecycle")) read_lifecycle(top, cfg.lifecycle);
  if (top.has("manual")) read_manual(top, cfg.manual);
  if (top.has("serve")) read_serve(top, cfg.serve);
  config_detail::HomingKeys homing;
  if (top.has("homing")) config_detail::read_homing(top, cfg, homing);
  if (top.has("sim")) read_sim(top, file, is_plant, cfg.sim);
  if (cfg.sim.machine_urdf.empty()) cfg.sim.machine_urdf = cfg.urdf_path;  // the plant is the model

  // The geometry, then the checks that need both files.
  const config_detail::UrdfModel model = config_detail::read_urdf_file(cfg.urdf_path);
  const std::array<Drive, 3> drives = robot.drive;
  robot = model.robot;
  robot.drive = drives;
  robot.m_load = rk.payload;
  robot.singular = rk.singular;
  check_counts_fit(axes, robot, cfg);
  apply_limits(l, model, robot, cfg);
  config_detail::finish_homing(robot, homing, cfg);
  if (!is_plant) config_detail::check_setup_rules(top, cfg, robot);
  return setup;
}

}  // namespace

Setup parse_setup(std::string_view yaml_text, const std::string& yaml_path) {
  if (yaml_text.find('\0') != std::string_view::npos)
    throw ConfigError(yaml_path, 0, "", "contains a NUL byte: not a YAML text file");
  YAML::Node root;
  try {
    root = YAML::Load(std::string(yaml_text));
  } catch (const YAML::DeepRecursion&) {  // its mark is where scanning stopped, not the culprit
    throw ConfigError(yaml_path, 0, "YAML", "nested too deeply (yaml-cpp's recursion limit)");
  } catch (const YAML::Exception& e) {
    fail_at(yaml_path, e.mark, "YAML", "malformed: " + e.msg);
  }
  try {
    return parse(root, yaml_path, false);
  } catch (const YAML::Exception& e) {  // yaml-cpp on a node shape we did not foresee
    fail_at(yaml_path, e.mark, "YAML", e.msg);
  }
}

Setup load_setup(const std::string& yaml_path) {
  return parse_setup(config_detail::read_text(yaml_path, kMaxYamlBytes), yaml_path);
}

}  // namespace lindelta
