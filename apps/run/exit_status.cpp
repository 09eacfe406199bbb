#include "lindelta/run/exit_status.hpp"

#include <fmt/format.h>

namespace lindelta::run {

const char* describe(ExitStatus s) noexcept {
  switch (s) {
    case ExitStatus::Ok: return "done (plan written, motion completed, plot drawn, check run)";
    case ExitStatus::Error: return "an error not listed below; the message says what";
    case ExitStatus::Usage: return "the command line: unknown subcommand or flag, missing or bad value, --out not empty";
    case ExitStatus::Config: return "the config or URDF file (file:line: key: what), or a value the drives cannot honour";
    case ExitStatus::Bus: return "the CAN interface or the drives' bring-up (SDO abort, no heartbeat, no TPDO)";
    case ExitStatus::Refused: return "refused before moving: a drive in fault, outside travel, the motion fails a check";
    case ExitStatus::FaultStop: return "stopped during the motion by a fault (drive fault, EMCY, heartbeat, following error)";
    case ExitStatus::OperatorStop: return "stopped by the operator (SIGINT, SIGTERM, SIGHUP, SIGQUIT), during the motion or before";
    case ExitStatus::WriteError: return "a file could not be written (disk full, I/O error); the message names it";
    case ExitStatus::Missing: return "something needed is missing (run.csv for plot, python3-matplotlib, cyclictest)";
  }
  return "?";
}

ExitStatus status_of(ErrorKind k) noexcept {
  switch (k) {
    case ErrorKind::Config: return ExitStatus::Config;
    case ErrorKind::Usage: return ExitStatus::Usage;
    case ErrorKind::Bus: return ExitStatus::Bus;
    case ErrorKind::Motion: return ExitStatus::Refused;
    case ErrorKind::Cancelled: return ExitStatus::OperatorStop;
    case ErrorKind::Write: return ExitStatus::WriteError;
    case ErrorKind::Input: return ExitStatus::Config;
    case ErrorKind::Missing: return ExitStatus::Missing;
  }
  return ExitStatus::Error;
}

std::string exit_status_table() {
  std::string s = "Exit status:\n";
  for (int i = code(ExitStatus::Ok); i <= code(ExitStatus::Missing); ++i)
    s += fmt::format("  {}  {}\n", i, describe(static_cast<ExitStatus>(i)));
  return s;
}

}  // namespace lindelta::run
