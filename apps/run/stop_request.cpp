#include "lindelta/run/stop_request.hpp"

#include <csignal>

namespace lindelta::run {

const char* signal_name(int s) noexcept {
  switch (s) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
    case -1: return "stop request";
    default: return "a signal";
  }
}

}  // namespace lindelta::run
