// lindelta_ctrl serve: the resident controller (apps/cell, docs/serve.md).
#include <fmt/format.h>

#include <csignal>
#include <cstdio>
#include <memory>

#include "command.hpp"
#include "data_path.hpp"
#include "lindelta/canopen/bring_up_error.hpp"
#include "lindelta/cell/cell.hpp"
#include "lindelta/run/exit_status.hpp"
#include "lindelta/run/stop_request.hpp"
#include "options.hpp"

namespace lindelta_ctrl {
namespace {

using namespace lindelta;

// SIGINT, SIGTERM, SIGHUP (and SIGQUIT): stop on the path, power off, leave
// the bus, exit; a second one quick-stops. Lock-free atomics only.
run::StopRequest g_serve_stop;
extern "C" void on_serve_signal(int s) { g_serve_stop.request(s); }

struct ServeArgs {
  std::string bus = "sim", listen = "127.0.0.1:7470", out = "out/serve", token_file, static_dir;
  bool no_pace = false, no_rt = false;
};

int serve_cmd(const Globals& g, const ServeArgs& a) {
  if (a.no_pace && a.bus != "sim") throw run::StatusError(run::ExitStatus::Usage, "--no-pace is only for --bus sim");
  struct sigaction sa {};
  sa.sa_handler = on_serve_signal;
  sigemptyset(&sa.sa_mask);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) sigaction(s, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
  const Setup setup = load_setup(g.config_path);
  cell::CellOptions o;
  o.bus = a.bus;
  o.out_dir = a.out;
  o.pace = !a.no_pace;
  o.realtime = !a.no_rt;
  o.server.listen = a.listen;
  o.server.token_file = a.token_file;
  // The operator page (apps/cell/www, installed in DATADIR/lindelta/www) unless --static names another folder.
  o.server.static_dir = a.static_dir.empty() ? data_path("apps/cell/www", "www").string() : a.static_dir;
  std::unique_ptr<cell::Cell> c;
  try {
    c = std::make_unique<cell::Cell>(setup, o);
    c->start();
  } catch (const serve::ConfigError& e) {
    throw run::StatusError(run::ExitStatus::Usage, e.what());
  } catch (const canopen::BringUpError& e) {
    throw run::StatusError(run::ExitStatus::Bus, e.what());
  }
  fmt::print("listening {} on ws://{}/rpc\n", c->port(), a.listen);
  std::fflush(stdout);
  return c->run(&g_serve_stop.signal, &g_serve_stop.count);
}

}  // namespace

void add_serve_command(CLI::App& app, Globals& g, Action& action) {
  auto* sub = app.add_subcommand("serve", "the resident controller: JSON-RPC over WebSocket (docs/serve.md)");
  auto a = std::make_shared<ServeArgs>();
  sub->add_option("--config", g.config_path, "controller config (YAML)");
  sub->add_option("--bus", a->bus, "sim, or a SocketCAN interface (vcan0, can0)")->capture_default_str();
  sub->add_option("--listen", a->listen, "HOST:PORT (port 0: any free one); beyond loopback needs --token-file")
      ->capture_default_str();
  sub->add_option("--out", a->out, "folder of the record (run.csv, rotated) and events.log")->capture_default_str();
  sub->add_option("--token-file", a->token_file, "the clients' token (one line, mode 600)")->type_name("FILE");
  sub->add_option("--static", a->static_dir, "serve the operator page from DIR (default: the installed page)")->type_name("DIR");
  sub->add_flag("--no-pace", a->no_pace, "sim only: run cycles back to back instead of at the cycle rate");
  sub->add_flag("--no-realtime", a->no_rt, "skip mlockall and SCHED_FIFO");
  sub->callback([&g, &action, a] { action = [&g, a] { return serve_cmd(g, *a); }; });
}

}  // namespace lindelta_ctrl
