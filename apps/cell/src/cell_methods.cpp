// The cell's methods (docs/serve.md: Methods of the cell). Each handler checks
// its parameters on the server thread (Params throws BadParams: -32602) and
// posts the rest to the cell thread, which judges the state and answers.
#include <fmt/format.h>

#include "cell_impl.hpp"

namespace lindelta::cell {

using serve::Access;
using serve::Call;

serve::AppError Cell::Impl::refused(const char* method, int code, const std::string& why) const {
  const char* st = to_string(state());
  std::string data = fmt::format(R"({{"state":"{}")", st);
  if (code == err::faulted) data += ",\"last_fault\":" + last_fault;
  data += "}";
  return serve::AppError(code, fmt::format("{} refused in state {}: {}", method, st, why), data);
}

// Motion (a job or a jog) is accepted in standby and moving only.
void Cell::Impl::check_motion_allowed(const char* method) const {
  if (shutting_down) throw refused(method, err::shutting_down, "the controller is shutting down");
  switch (state()) {
    case GroupState::Disabled: throw refused(method, err::not_enabled, "enable first");
    case GroupState::ErrorStop: throw refused(method, err::faulted, "reset first");
    case GroupState::Stopping: throw refused(method, err::wrong_state, "wait for standby");
    case GroupState::Homing: throw refused(method, err::wrong_state, "wait for the homing to end");
    default: break;
  }
}

void Cell::Impl::add_methods() {
  server->add_topic("state", serve::Delivery::every);
  server->add_topic("motion", serve::Delivery::sampled);
  server->add_topic("done", serve::Delivery::every);
  server->add_topic("fault", serve::Delivery::every);
  server->add_method("status", Access::read, [this](Call& c) {
    c.params().only({});
    on_cell(*this, c, [this](serve::Responder& r) { r.reply(status_json()); });
  });
  server->add_method("robot", Access::read, [this](Call& c) {
    c.params().only({});
    on_cell(*this, c, [this](serve::Responder& r) { r.reply(robot_json()); });
  });
  server->add_method("home", Access::motion, [this](Call& c) {
    c.params().only({});
    on_cell(*this, c, [this](serve::Responder& r) {
      if (shutting_down) throw refused("home", err::shutting_down, "the controller is shutting down");
      bool any = false;
      for (const canopen::AxisConfig& a : setup.config.axis) any = any || a.encoder == canopen::EncoderKind::Incremental;
      if (!any) throw refused("home", err::not_available, "nothing to home: every axis has an absolute encoder (axes[].encoder)");
      if (state() == GroupState::ErrorStop) throw refused("home", err::faulted, "reset first");
      if (state() != GroupState::Disabled) throw refused("home", err::wrong_state, "homing is for a disabled group");
      Command h;
      h.kind = CommandKind::Home;
      send(h);
      // The group goes through homing and back to disabled (referenced), or to error_stop.
      auto seen = std::make_shared<bool>(false);
      const double timeout = setup.config.homing.timeout * 3 + 10.0;  // the drives may home one after another
      wait_for([this, r, seen](GroupState st) {
        if (st == GroupState::Homing) *seen = true;
        if (st == GroupState::ErrorStop) return r.fail(err::faulted, "homing failed: the group is in error_stop", R"({"state":"error_stop","last_fault":)" + last_fault + "}"), true;
        if (*seen && st == GroupState::Disabled)
          return r.reply(fmt::format(R"({{"state":"disabled","homed":{}}})", unhomed() ? "false" : "true")), true;
        return false;
      }, timeout, [r] { r.fail(err::timeout, "home: the homing did not start or did not end", R"({"state":"disabled"})"); });
    });
  });
  add_power_methods();
  add_motion_methods();
  add_job_methods();
}

}  // namespace lindelta::cell
