// lindelta_ctrl check-rt: cyclictest and lindelta's own loop side by side, and
// what this PC's set-up means for real-time (the work: rt/rt_check.hpp).
#include <fmt/format.h>

#include <memory>

#include "command.hpp"
#include "lindelta/rt/rt_check.hpp"
#include "lindelta/run/exit_status.hpp"
#include "options.hpp"
#include "stop_signals.hpp"

namespace lindelta_ctrl {

namespace {
constexpr lindelta::NumberRange kCheckRate{1, 100000, false, false, "Hz"};
}  // namespace

void add_check_rt_command(CLI::App& app, Globals&, Action& action) {
  auto* sub = app.add_subcommand("check-rt", "wake-up latency of cyclictest and of lindelta's loop, and the PC's real-time set-up");
  auto o = std::make_shared<lindelta::rt::RtCheckOptions>();
  add_number(sub, "--duration", o->duration_s, "how long each runs, at the same time [s]", kCheckDuration)->capture_default_str();
  add_number(sub, "--rate", o->rate_hz, "wake-ups per second (the controller's cycle rate) [Hz]", kCheckRate)->capture_default_str();
  sub->callback([&action, o] {
    action = [o] {
      lindelta::rt::RtCheckResult r;
      o->cancel = &stop_request().flag;
      try {
        r = lindelta::rt::check_rt(*o);
      } catch (const lindelta::rt::CyclictestMissing& e) {
        throw lindelta::run::StatusError(lindelta::run::ExitStatus::Missing, e.what());
      }
      stop_point("check-rt", "cyclictest was ended too");
      fmt::print("{}", lindelta::rt::format_rt_check(r));
      return lindelta::run::code(lindelta::run::ExitStatus::Ok);
    };
  });
}

}  // namespace lindelta_ctrl
