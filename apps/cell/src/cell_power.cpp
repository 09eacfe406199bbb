// enable, disable, stop, reset, shutdown: commands to the cycle whose replies
// wait for the group state they lead to.
#include <fmt/format.h>

#include "cell_impl.hpp"

namespace lindelta::cell {

using serve::Access;
using serve::Call;
using serve::Responder;

namespace {
std::string state_reply(GroupState s) { return fmt::format(R"({{"state":"{}"}})", to_string(s)); }
Command cmd(CommandKind k, std::uint64_t epoch = 0) {
  Command c;
  c.kind = k;
  c.epoch = epoch;
  return c;
}
}  // namespace

const DriveSnapshot* Cell::Impl::unhomed() const {
  if (!have_snap) return nullptr;
  for (const DriveSnapshot& d : snap.drives)
    if (d.incremental && !d.homed) return &d;
  return nullptr;
}

void Cell::Impl::begin_shutdown(std::optional<Responder> r) {
  const bool first = !shutting_down;
  shutting_down = true;
  if (first) {
    log_event(fmt::format(R"({{"t":{},"event":"shutdown"}})", num(monotonic_s())));
    const GroupState s = state();
    if (s != GroupState::Disabled && s != GroupState::ErrorStop) {
      stopping = true;
      send(cmd(CommandKind::Disable, ++epoch));
    }
  }
  auto answer = [this, r](GroupState st) {
    if (st != GroupState::Disabled && st != GroupState::ErrorStop) return false;
    if (r) r->reply(state_reply(st));
    finished.store(true, std::memory_order_release);
    return true;
  };
  // Every lifecycle step has its own timeout; this one only guards the cell.
  wait_for(answer, 30.0, [this] { finished.store(true); });
}

void Cell::Impl::add_power_methods() {
  server->add_method("enable", Access::motion, [this](Call& c) {
    c.params().only({});
    on_cell(*this, c, [this](Responder& r) {
      if (shutting_down) throw refused("enable", err::shutting_down, "the controller is shutting down");
      const GroupState s = state();
      if (s == GroupState::Standby) return static_cast<void>(r.reply(state_reply(s)));
      if (s == GroupState::ErrorStop) throw refused("enable", err::faulted, "reset first");
      if (s != GroupState::Disabled) throw refused("enable", err::wrong_state, "enable is for a disabled group");
      // The controller would refuse too (no motion on a position that means nothing): say so at once.
      if (const DriveSnapshot* d = unhomed())
        throw refused("enable", err::not_homed, fmt::format("node {} not homed (incremental encoder{}): call home first",
                                                            d->node, d->reference_lost ? "; its reference was lost" : ""));
      send(cmd(CommandKind::Enable));
      const double timeout = setup.config.lifecycle.enable_timeout + 3.0;
      wait_for([this, r](GroupState st) {
        if (st == GroupState::Standby) return r.reply(state_reply(st)), true;
        if (st == GroupState::ErrorStop) return r.fail(err::timeout, "enable failed: the group is in error_stop", R"({"state":"error_stop","last_fault":)" + last_fault + "}"), true;
        return false;
      }, timeout, [r] { r.fail(err::timeout, "enable: the drives did not enable", R"({"state":"disabled"})"); });
    });
  });
  server->add_method("disable", Access::motion, [this](Call& c) {
    c.params().only({});
    on_cell(*this, c, [this](Responder& r) {
      const GroupState s = state();
      if (s == GroupState::Disabled) return static_cast<void>(r.reply(state_reply(s)));
      if (s == GroupState::ErrorStop) throw refused("disable", err::faulted, "reset first");
      stopping = true;
      send(cmd(CommandKind::Disable, ++epoch));
      wait_for([r](GroupState st) {
        if (st == GroupState::Disabled || st == GroupState::ErrorStop) return r.reply(state_reply(st)), true;
        return false;
      }, 30.0, [r] { r.fail(err::timeout, "disable did not complete", R"({"state":"stopping"})"); });
    });
  });
  server->add_method("stop", Access::command, [this](Call& c) {
    c.params().only({});
    on_cell(*this, c, [this](Responder& r) {
      const GroupState s = state();
      send(cmd(CommandKind::Stop, ++epoch));
      if (s == GroupState::Disabled || s == GroupState::ErrorStop) return static_cast<void>(r.reply(state_reply(s)));
      stopping = true;
      wait_for([this, r](GroupState st) {
        if (st == GroupState::Moving || st == GroupState::Stopping) return false;
        if (st == GroupState::Standby) stopping = false;
        return r.reply(fmt::format(R"({{"state":"{}","at":{}}})", to_string(st), vec_json(snap.platform))), true;
      }, 30.0, [r] { r.fail(err::timeout, "stop did not complete", R"({"state":"stopping"})"); });
    });
  });
  server->add_method("reset", Access::motion, [this](Call& c) {
    c.params().only({});
    on_cell(*this, c, [this](Responder& r) {
      if (state() != GroupState::ErrorStop) throw refused("reset", err::wrong_state, "reset is for error_stop");
      send(cmd(CommandKind::Reset));
      wait_for([r](GroupState st) {
        return st == GroupState::Disabled ? (r.reply(state_reply(st)), true) : false;
      }, 3.0 + setup.config.lifecycle.standstill_timeout + setup.config.lifecycle.disable_timeout,
               [this, r] { r.fail(err::timeout, "reset: a drive kept its fault", R"({"state":"error_stop","last_fault":)" + last_fault + "}"); });
    });
  });
  server->add_method("shutdown", Access::motion, [this](Call& c) {
    c.params().only({});
    on_cell(*this, c, [this](Responder& r) { begin_shutdown(r); });
  });
}

}  // namespace lindelta::cell
