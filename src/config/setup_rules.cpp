#include "setup_rules.hpp"

#include <fmt/format.h>

#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <string>

#include "lindelta/canopen/bus_budget.hpp"
#include "lindelta/canopen/pdo.hpp"
#include "lindelta/config/error.hpp"
#include "lindelta/config/number_text.hpp"
#include "lindelta/control/velocity_estimator.hpp"
#include "read_text.hpp"

namespace lindelta::config_detail {

using controller::LifecycleConfig;

double standstill_confirm_time(double rate, double v0, double decel, double threshold, int cycles, double limit) {
  const double dt = 1.0 / rate;
  VelocityEstimator est = VelocityEstimator::for_cycle_rate(rate);
  est.reset(Vec3::Zero(), Vec3::Constant(v0));
  double pos = 0, vel = v0;
  int still = 0;
  const auto steps = static_cast<long long>(std::ceil(limit * rate));
  for (long long k = 1; k <= steps; ++k) {
    const double next = decel > 0 ? std::max(0.0, vel - decel * dt) : 0.0;
    pos += decel > 0 ? 0.5 * (vel + next) * dt : 0.0;
    vel = next;
    est.update(Vec3::Constant(pos));
    still = std::abs(est.velocity()[0]) < threshold ? still + 1 : 0;
    if (still >= cycles) return static_cast<double>(k) / rate;
  }
  return std::numeric_limits<double>::infinity();
}

double one_count_speed(double rate, double count) {
  VelocityEstimator est = VelocityEstimator::for_cycle_rate(rate);
  est.reset(Vec3::Zero());
  double peak = 0;
  for (int k = 0; k < 2000; ++k) {  // the tracker has settled long before (its poles are at 0.04 × rate)
    est.update(Vec3::Constant(count));
    peak = std::max(peak, std::abs(est.velocity()[0]));
  }
  return peak;
}

namespace {

// A key by its section path ("lifecycle", "controller.following_error", "axes" with an index).
struct Key {
  const char* section;
  const char* name;
  int index = -1;
};

class Keys {
 public:
  explicit Keys(const Map& top) : top_(top) {}

  std::optional<Map> section(const Key& k) const {
    std::string path = k.section;
    const std::size_t dot = path.find('.');
    const std::string first = path.substr(0, dot);
    if (!top_.has(first.c_str())) return std::nullopt;
    Map m = k.index >= 0 ? top_.again(first.c_str(), static_cast<std::size_t>(k.index)) : top_.again(first.c_str());
    if (dot == std::string::npos) return m;
    const std::string rest = path.substr(dot + 1);
    if (!m.has(rest.c_str())) return std::nullopt;
    return m.again(rest.c_str());
  }
  bool given(const Key& k) const {
    const auto m = section(k);
    return m && m->has(k.name);
  }
  std::string name(const Key& k) const {  // "axes[0].friction.coulomb"
    const std::string_view sec = k.section;
    const std::size_t dot = std::min(sec.find('.'), sec.size());
    const std::string index = k.index >= 0 ? fmt::format("[{}]", k.index) : std::string();
    return fmt::format("{}{}{}.{}", sec.substr(0, dot), index, sec.substr(dot), k.name);
  }
  // "lifecycle.standstill_cycles 20 (line 95)", or "(the default)" when not written.
  std::string cite(const Key& k, const std::string& value) const {
    const auto m = section(k);
    const std::string where = m && m->has(k.name) ? fmt::format("line {}", m->line(k.name)) : "the default";
    return fmt::format("{} {} ({})", name(k), value, where);
  }
  // At the first of `at` the file gives (else the first, without a line).
  [[noreturn]] void fail(std::initializer_list<Key> at, const std::string& what) const {
    for (const Key& k : at)
      if (const auto m = section(k); m && m->has(k.name)) m->fail(k.name, what);
    throw ConfigError(top_.file_name(), 0, name(*at.begin()), what);
  }

 private:
  const Map& top_;
};

std::string s_(double v) { return short_number(v) + " s"; }
std::string hz(double v) { return short_number(v) + " Hz"; }

// A stop from the velocity limit must be confirmable within the standstill timeout.
void standstill_rule(const Keys& k, const ControllerConfig& c) {
  const LifecycleConfig& lc = c.lifecycle;
  const double v0 = c.limits.max_velocity, decel = c.quick_stop.deceleration;
  const double t = standstill_confirm_time(c.cycle_rate, v0, decel, lc.standstill_velocity, lc.standstill_cycles,
                                           lc.standstill_timeout);
  if (t <= lc.standstill_timeout + 1e-9) return;
  const double search = std::min(3600.0, 2e6 / c.cycle_rate);  // bounded work for the message
  const double need = standstill_confirm_time(c.cycle_rate, v0, decel, lc.standstill_velocity, lc.standstill_cycles, search);
  const Key timeout{"lifecycle", "standstill_timeout"}, rate{"controller", "cycle_rate"};
  const std::string ramp = decel > 0 ? fmt::format("with the quick stop ramp of {}", k.cite({"drives", "quick_stop_deceleration"},
                                                                                          short_number(decel) + " m/s²"))
                                     : "even if the drive stopped at once";
  k.fail({timeout, rate},
         fmt::format("a stop can never be confirmed in time: from the velocity limit {} the speed estimate at {} "
                     "stays below {} for {} cycles only {} after the stop command ({}), later than {}; the power would "
                     "go off with the sliders unconfirmed. Give standstill_timeout at least {}, or fewer "
                     "standstill_cycles, or a higher cycle rate",
                     k.cite({"limits", "velocity"}, short_number(v0) + " m/s"), k.cite(rate, hz(c.cycle_rate)),
                     k.cite({"lifecycle", "standstill_velocity"}, short_number(lc.standstill_velocity) + " m/s"),
                     k.cite({"lifecycle", "standstill_cycles"}, std::to_string(lc.standstill_cycles)),
                     std::isfinite(need) ? s_(need) : "more than " + s_(search), ramp, k.cite(timeout, s_(lc.standstill_timeout)),
                     std::isfinite(need) ? s_(std::ceil(need * 100 - 1e-6) / 100) : "more than " + s_(search)));
}

// One encoder count: within the following-error window, and below standstill when dithering.
void encoder_rules(const Keys& k, const ControllerConfig& c) {
  const LifecycleConfig& lc = c.lifecycle;
  for (int i = 0; i < 3; ++i) {
    const canopen::AxisConfig& a = c.axis[static_cast<std::size_t>(i)];
    const double per_rev = 2 * std::numbers::pi * a.pulley_radius, q = per_rev / a.counts_per_rev;
    const Key counts{"axes", "counts_per_rev", i};
    const std::string count = fmt::format("one count of {} is {} mm of slider travel (pulley_radius {} m)",
                                          k.cite(counts, short_number(a.counts_per_rev)), short_number(q * 1e3),
                                          short_number(a.pulley_radius));
    if (q > c.following_error.window / 10)
      k.fail({counts}, fmt::format("{}, more than a tenth of {}: the controller measures the tracking error in counts "
                                   "and could not tell a following error from the encoder's resolution; at least {} "
                                   "counts per revolution are needed",
                                   count, k.cite({"controller.following_error", "window"},
                                                 short_number(c.following_error.window) + " m"),
                                   short_number(std::ceil(per_rev * 10 / c.following_error.window))));
    const double dither = one_count_speed(c.cycle_rate, q);
    if (dither >= lc.standstill_velocity)
      k.fail({counts}, fmt::format("{}: a slider at rest that moves by one count (a drive holding position dithers by "
                                   "one) reads up to {} m/s in the speed estimate at {}, not below {}, so standstill "
                                   "could never be confirmed; at least {} counts per revolution are needed, or a "
                                   "larger standstill_velocity",
                                   count, short_number(dither), k.cite({"controller", "cycle_rate"}, hz(c.cycle_rate)),
                                   k.cite({"lifecycle", "standstill_velocity"}, short_number(lc.standstill_velocity) + " m/s"),
                                   short_number(std::ceil(a.counts_per_rev * dither / lc.standstill_velocity * 1.001))));
  }
}

// Supervision times the cycle cannot resolve: each is counted in whole cycles.
void cycle_time_rules(const Keys& k, const ControllerConfig& c) {
  const double T = 1.0 / c.cycle_rate;
  const std::string cycle = fmt::format("one cycle is {} at {}", s_(T), k.cite({"controller", "cycle_rate"}, hz(c.cycle_rate)));
  const auto at_least = [&](const Key& key, double value, int cycles, const char* why) {
    if (value + 1e-12 >= cycles * T) return;
    k.fail({key, {"controller", "cycle_rate"}},
           fmt::format("{} is shorter than {} cycle{} ({}; {}): {}; give at least {}", s_(value), cycles,
                       cycles > 1 ? "s" : "", s_(cycles * T), cycle, why, s_(cycles * T)));
  };
  at_least({"controller.following_error", "time"}, c.following_error.time, 1,
           "the error is checked once a cycle, so the first cycle over the window would already be a following error");
  at_least({"lifecycle", "feedback_timeout"}, c.lifecycle.feedback_timeout, 2,
           "a drive answers the first SYNC with its TPDO, which is read in the next cycle");
  if (c.lifecycle.settle_time > 0)
    at_least({"lifecycle", "settle_time"}, c.lifecycle.settle_time, 1,
             "the positions are read once a cycle, so it would silently mean one cycle (0 says so)");
  at_least({"lifecycle", "enable_timeout"}, c.lifecycle.enable_timeout, 4,
           "enabling takes three CiA 402 transitions, each commanded in one cycle and seen in the next");
  at_least({"lifecycle", "disable_timeout"}, c.lifecycle.disable_timeout, 2,
           "the final state is commanded in one cycle and seen in the next");
}

// A heartbeat (the drives' and the controller's own) is read and sent once a cycle.
void heartbeat_rule(const Keys& k, const ControllerConfig& c) {
  const double T = 1.0 / c.cycle_rate, P = c.bus.heartbeat_period, gap = P + T;
  if (c.bus.heartbeat_timeout > gap + 1e-9) return;
  const Key timeout{"bus", "heartbeat_timeout"};
  k.fail({timeout, {"controller", "cycle_rate"}},
         fmt::format("{} cannot be kept at {}: the controller reads the bus and sends its own heartbeat once a cycle, "
                     "so a heartbeat every {} is seen, or sent, up to one cycle ({}) late and two of them can be {} "
                     "apart; every drive would be lost, or would fault, on a healthy bus. Give heartbeat_timeout more "
                     "than {}",
                     k.cite(timeout, s_(c.bus.heartbeat_timeout)), k.cite({"controller", "cycle_rate"}, hz(c.cycle_rate)),
                     k.cite({"bus", "heartbeat_period"}, s_(P)), s_(T), s_(gap), s_(gap)));
}

// The cycle's frames must fit the bus (docs/canopen.md, the bus budget).
void bus_budget_rule(const Keys& k, const ControllerConfig& c) {
  canopen::PdoLayout layout;
  layout.rpdo_bytes = {canopen::default_rpdo(c.mode).bytes(), 0, 0, 0};
  layout.tpdo_bytes = {canopen::default_tpdo().bytes(), 0, 0, 0};
  const canopen::BusBudget b = canopen::bus_budget(layout, 3, c.cycle_rate, c.bus.bitrate);
  if (b.fits()) return;
  k.fail({{"controller", "cycle_rate"}, {"bus", "bitrate"}},
         fmt::format("the bus cannot carry the cycle: {} frames of {} bits (worst-case stuffing) per cycle at {} are "
                     "{:.0f} % of {}; at most {} fit: lower the cycle rate or raise the bit rate",
                     b.frames, b.bits_worst, k.cite({"controller", "cycle_rate"}, hz(c.cycle_rate)), 100 * b.load_worst,
                     k.cite({"bus", "bitrate"}, std::to_string(c.bus.bitrate) + " bit/s"),
                     hz(std::floor(c.bus.bitrate / static_cast<double>(b.bits_worst)))));
}

// Friction the motor cannot overcome at the velocity limit: nothing would move as planned.
void friction_rules(const Keys& k, const ControllerConfig& c, const Robot& robot) {
  const Vec3 limit = torque_limit(c);
  for (int i = 0; i < 3; ++i) {
    const Drive& d = robot.drive[static_cast<std::size_t>(i)];
    const double w = c.limits.max_velocity / d.r, at_limit = d.F_c + d.F_v * w;
    if (at_limit < limit[i]) continue;
    const Key coulomb{"axes.friction", "coulomb", i}, viscous{"axes.friction", "viscous", i};
    k.fail(d.F_v * w > d.F_c ? std::initializer_list<Key>{viscous, coulomb} : std::initializer_list<Key>{coulomb, viscous},
           fmt::format("friction of {} N·m at the velocity limit ({} + {} × {} rad/s) leaves nothing of the motor's "
                       "{} N·m (the least of limits.torque and max_torque): the slider could not be moved as planned",
                       short_number(at_limit), k.cite({"axes.friction", "coulomb", i}, short_number(d.F_c) + " N·m"),
                       k.cite({"axes.friction", "viscous", i}, short_number(d.F_v) + " N·m·s/rad"), short_number(w),
                       short_number(limit[i])));
  }
  const sim::PlantConfig& s = c.sim;
  if (!s.friction) return;
  for (int i = 0; i < 3; ++i) {
    const double w = c.limits.max_velocity / robot.drive[static_cast<std::size_t>(i)].r;
    const double at_limit = s.friction_coulomb + s.friction_viscous * w;
    if (at_limit < limit[i]) continue;
    const Key coulomb{"sim", "friction_coulomb"}, viscous{"sim", "friction_viscous"};
    k.fail(s.friction_viscous * w > s.friction_coulomb ? std::initializer_list<Key>{viscous, coulomb}
                                                       : std::initializer_list<Key>{coulomb, viscous},
           fmt::format("the simulated machine's friction of {} N·m at the velocity limit ({} + {} × {} rad/s) leaves "
                       "nothing of motor {}'s {} N·m: the simulated sliders could not be moved",
                       short_number(at_limit), k.cite({"sim", "friction_coulomb"}, short_number(s.friction_coulomb) + " N·m"),
                       k.cite({"sim", "friction_viscous"}, short_number(s.friction_viscous) + " N·m·s/rad"),
                       short_number(w), i + 1, short_number(limit[i])));
  }
}

}  // namespace

void check_setup_rules(const Map& top, const ControllerConfig& cfg, const Robot& robot) {
  const Keys k(top);
  bus_budget_rule(k, cfg);
  heartbeat_rule(k, cfg);
  cycle_time_rules(k, cfg);
  encoder_rules(k, cfg);
  standstill_rule(k, cfg);
  friction_rules(k, cfg, robot);
}

}  // namespace lindelta::config_detail
