// override and jog: settings and velocities the cycle takes at once.
#include <fmt/format.h>

#include "cell_impl.hpp"
#include "lindelta/rt/periodic.hpp"

namespace lindelta::cell {

using serve::Access;
using serve::Call;
using serve::Responder;

void Cell::Impl::add_motion_methods() {
  server->add_method("override", Access::motion, [this](Call& c) {
    c.params().only({"factor"});
    const double f = c.params().number("factor", {0.0, 1.0});
    on_cell(*this, c, [this, f](Responder& r) {
      Command cmd;
      cmd.kind = CommandKind::Override;
      cmd.value = f;
      send(cmd);
      override_factor = f;
      r.reply(fmt::format(R"({{"factor":{}}})", num(f)));
    });
  });
  // The dead-man: a jog lives manual.deadman unless renewed; a client that
  // goes (or loses control) stops it at once.
  server->on_control_lost([this](serve::SessionId, serve::ControlLoss) {
    cell_thread->post([this] { send(Command{CommandKind::JogStop, 0, Vec3::Zero(), 0, 0}); });
  });
  server->add_method("jog", Access::motion, [this](Call& c) {
    c.params().only({"velocity"});
    const std::array<double, 3> v3 = c.params().vec3("velocity", {-10.0, 10.0});
    Vec3 v(v3[0], v3[1], v3[2]);
    const double cap = setup.config.manual.max_speed;
    const bool capped = v.norm() > cap;
    if (capped) v *= cap / v.norm();
    if (jog_hooked.insert(c.session()).second) {
      const serve::SessionId id = c.session();
      c.at_disconnect([this, id] {
        jog_hooked.erase(id);
        cell_thread->post([this] { send(Command{CommandKind::JogStop, 0, Vec3::Zero(), 0, 0}); });
      });
    }
    on_cell(*this, c, [this, v, capped](Responder& r) {
      check_motion_allowed("jog");
      if (outstanding > 0) throw refused("jog", err::busy, "jobs are under way or queued: stop first");
      const double deadman = setup.config.manual.deadman;
      Command cmd;
      cmd.kind = CommandKind::Jog;
      cmd.velocity = v;
      cmd.until_ns = rt::monotonic_ns() + static_cast<std::int64_t>(deadman * 1e9);
      send(cmd);
      last_jog = monotonic_s();
      r.reply(fmt::format(R"({{"velocity":{},"capped":{},"deadman":{}}})", vec_json(v), capped ? "true" : "false", num(deadman)));
    });
  });
}

}  // namespace lindelta::cell
