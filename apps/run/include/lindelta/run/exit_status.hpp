// lindelta_ctrl's exit statuses: one number per kind of outcome, so that a
// script (or CI) can tell "the command line was wrong" from "the drives
// faulted" without parsing messages. The same table is in `--help` and the
// README; the numbers never change meaning.
#pragma once
#include <string>

#include "lindelta/error.hpp"

namespace lindelta::run {

enum class ExitStatus : int {
  Ok = 0,            // done: plan written, motion completed, plot drawn, check run
  Error = 1,         // anything not below (a bug, the system): the message says what
  Usage = 2,         // the command line: unknown subcommand or flag, missing or bad value
  Config = 3,        // the config or URDF: `file:line: key: what`, or what the drives cannot honour
  Bus = 4,           // the CAN interface or the drives' bring-up (SDO abort, no heartbeat, no TPDO)
  Refused = 5,       // nothing moved: a drive in fault, outside travel, the motion fails a check
  FaultStop = 6,     // stopped during the motion by a fault (drive fault, EMCY, heartbeat, following error)
  OperatorStop = 7,  // stopped by the operator (SIGINT, SIGTERM, SIGHUP, SIGQUIT)
  WriteError = 8,    // a file could not be written (disk full, I/O error): the message names it
  Missing = 9,       // something the command needs is missing (run.csv for plot, python3, cyclictest)
};

constexpr int code(ExitStatus s) noexcept { return static_cast<int>(s); }
// One line per status: "  0  done: ...".
std::string exit_status_table();
const char* describe(ExitStatus s) noexcept;

// The status a library error ends the program with (main() prints what() on
// one line and exits with it).
ExitStatus status_of(ErrorKind k) noexcept;

// An error that knows which status it ends the program with (set-up path;
// main() prints what() on one line and exits with status()).
class StatusError : public Error {
 public:
  StatusError(ExitStatus s, const std::string& what) : Error(kind_of(s), what), status_(s) {}
  ExitStatus status() const noexcept { return status_; }

 private:
  static ErrorKind kind_of(ExitStatus s) noexcept {
    switch (s) {
      case ExitStatus::Config: return ErrorKind::Config;
      case ExitStatus::Bus: return ErrorKind::Bus;
      case ExitStatus::Refused: return ErrorKind::Motion;
      case ExitStatus::WriteError: return ErrorKind::Write;
      case ExitStatus::Missing: return ErrorKind::Missing;
      default: return ErrorKind::Usage;
    }
  }
  ExitStatus status_;
};

}  // namespace lindelta::run
