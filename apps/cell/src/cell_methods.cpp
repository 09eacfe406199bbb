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
  server->add_method("home", Access::motion, [this](Call& c) {
    c.params().only({});
    on_cell(*this, c, [this](serve::Responder&) {
      throw refused("home", err::not_available, "homing is not available in this build");
    });
  });
  add_power_methods();
  add_motion_methods();
  add_job_methods();
}

}  // namespace lindelta::cell
