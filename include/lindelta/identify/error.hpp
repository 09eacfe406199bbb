// Everything identification refuses (a bad log, a run that does not excite,
// an estimate that is not physical) is one of these: one line naming why.
#pragma once
#include <stdexcept>
#include <string>

#include "lindelta/error.hpp"

namespace lindelta::identify {

class IdentifyError : public Error {
 public:
  explicit IdentifyError(const std::string& what) : Error(ErrorKind::Input, what) {}
};

}  // namespace lindelta::identify
