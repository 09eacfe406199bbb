// Every exception lindelta throws derives from lindelta::Error: one catch
// for all of them, and kind() tells which kind of failure it is without
// reading what(). Each derived type keeps its own fields (the file and line
// of a ConfigError, the node and object of a BringUpError, the move and
// point of a MoveError, ...). Set-up paths only: the cycle never throws.
// (serve::AppError and serve::BadParams are not failures of lindelta but a
// method handler's reply to its client: the server catches them.)
#pragma once
#include <cstdint>
#include <stdexcept>
#include <string>

namespace lindelta {

enum class ErrorKind : std::uint8_t {
  Config,    // a config, URDF, moves or fault-script file (ConfigError: file, line, key)
  Usage,     // a bad argument or option
  Bus,       // the CAN interface or the drives' bring-up (BringUpError: node, object; SdoError)
  Motion,    // a motion that cannot be planned or breaks a limit (MoveError, MotionError, PathError, ...)
  Cancelled, // planning or bring-up given up on request (PlanCancelled)
  Write,     // a file that could not be written (io::WriteError: file, errno)
  Input,     // a log or measurement file that cannot be used (identify::IdentifyError)
  Missing,   // something needed is missing (rt::CyclictestMissing)
};
const char* to_string(ErrorKind k) noexcept;

class Error : public std::runtime_error {
 public:
  Error(ErrorKind kind, const std::string& what) : std::runtime_error(what), kind_(kind) {}
  ErrorKind kind() const noexcept { return kind_; }

 private:
  ErrorKind kind_;
};

inline const char* to_string(ErrorKind k) noexcept {
  switch (k) {
    case ErrorKind::Config: return "config";
    case ErrorKind::Usage: return "usage";
    case ErrorKind::Bus: return "bus";
    case ErrorKind::Motion: return "motion";
    case ErrorKind::Cancelled: return "cancelled";
    case ErrorKind::Write: return "write";
    case ErrorKind::Input: return "input";
    case ErrorKind::Missing: return "missing";
  }
  return "?";
}

}  // namespace lindelta
