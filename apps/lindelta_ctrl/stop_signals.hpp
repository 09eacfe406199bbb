// The operator's stop, for every subcommand: SIGINT (Ctrl-C), SIGTERM (kill,
// systemd), SIGHUP (the terminal or SSH session went away) and SIGQUIT
// (Ctrl-\) are caught from main()'s first line on, so even a signal in the
// first milliseconds ends the program the controlled way, with status 7: a
// run stops its drives, plan and identify leave nothing partial, check-rt and
// plot end the program they started. The handler only touches lock-free
// atomics (run::StopRequest).
#pragma once
#include "lindelta/run/stop_request.hpp"

namespace lindelta_ctrl {

// Installs the handlers, unblocks the four signals (a parent may have
// blocked them; they would then wait unseen) and ignores SIGPIPE (a closed
// terminal makes a write fail instead of killing the process mid-stop).
void install_stop_handlers() noexcept;

lindelta::run::StopRequest& stop_request() noexcept;

// Once a stop is requested, throws run::StatusError(OperatorStop) with
// "WHAT: stopped by SIGTERM; LEFT" ("plan: stopped by SIGTERM; nothing was written").
void stop_point(const char* what, const char* left = "nothing was written");

}  // namespace lindelta_ctrl
