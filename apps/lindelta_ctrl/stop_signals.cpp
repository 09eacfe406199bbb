#include "stop_signals.hpp"

#include <fmt/format.h>
#include <signal.h>

#include "lindelta/run/exit_status.hpp"

namespace lindelta_ctrl {

namespace {
lindelta::run::StopRequest g_stop;
extern "C" void on_stop_signal(int s) { g_stop.request(s); }
}  // namespace

void install_stop_handlers() noexcept {
  struct sigaction sa {};
  sa.sa_handler = on_stop_signal;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = 0;  // no SA_RESTART: a blocking call returns early, so the stop is seen at once
  sigset_t set;
  sigemptyset(&set);
  for (int s : {SIGINT, SIGTERM, SIGHUP, SIGQUIT}) {
    sigaction(s, &sa, nullptr);
    sigaddset(&set, s);
  }
  sigprocmask(SIG_UNBLOCK, &set, nullptr);
  struct sigaction ignore {};
  ignore.sa_handler = SIG_IGN;
  sigaction(SIGPIPE, &ignore, nullptr);
}

lindelta::run::StopRequest& stop_request() noexcept { return g_stop; }

void stop_point(const char* what, const char* left) {
  if (!g_stop.requested()) return;
  throw lindelta::run::StatusError(lindelta::run::ExitStatus::OperatorStop,
                                   fmt::format("{}: stopped by {}; {}", what,
                                               lindelta::run::signal_name(g_stop.signal.load()), left));
}

}  // namespace lindelta_ctrl
