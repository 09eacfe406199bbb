// The one exception the config loaders throw (set-up path only).
#pragma once
#include <stdexcept>
#include <string>

#include "lindelta/error.hpp"

namespace lindelta {

// what() reads "FILE[:LINE]: WHERE: WHAT", e.g.
//   config/lindelta.yaml:14: axes[2].pulley_radius: must be > 0 (got -0.031)
//   config/lindelta.urdf:57: link 'slider_2': mass must be > 0 (got -0.8)
// line() is 1-based, 0 when unknown; where() names the key or URDF element.
class ConfigError : public Error {
 public:
  ConfigError(std::string file, int line, std::string where, std::string what);

  const std::string& file() const noexcept { return file_; }
  int line() const noexcept { return line_; }
  const std::string& where() const noexcept { return where_; }
  const std::string& problem() const noexcept { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string where_;
  std::string problem_;
};

}  // namespace lindelta
