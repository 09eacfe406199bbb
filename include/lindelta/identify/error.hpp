// Everything identification refuses (a bad log, a run that does not excite,
// an estimate that is not physical) is one of these: one line naming why.
#pragma once
#include <stdexcept>
#include <string>

namespace lindelta::identify {

class IdentifyError : public std::runtime_error {
 public:
  explicit IdentifyError(const std::string& what) : std::runtime_error(what) {}
};

}  // namespace lindelta::identify
