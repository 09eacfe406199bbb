// The errors a JSON-RPC reply can carry, and the exceptions a method handler
// throws to send one. Codes below zero are JSON-RPC's (-32700..-32600) and the
// server's own (-32000..-32099, the range JSON-RPC leaves to an
// implementation); codes above zero belong to the application (docs/serve.md).
#pragma once
#include <stdexcept>
#include <string>

#include "lindelta/error.hpp"

namespace lindelta::serve {

namespace code {
inline constexpr int parse_error = -32700;       // the message is not JSON
inline constexpr int invalid_request = -32600;   // JSON, but not a JSON-RPC 2.0 request object
inline constexpr int method_not_found = -32601;
inline constexpr int invalid_params = -32602;    // data.param names the parameter
inline constexpr int internal_error = -32603;    // a handler threw something else, or never replied
inline constexpr int read_only = -32001;         // connected without the token: only read methods
inline constexpr int control_held = -32002;      // another client holds control (data.holder)
inline constexpr int too_many_calls = -32003;    // this client's unanswered calls reached the limit
}  // namespace code

// Thrown by a handler: the reply is {code, message[, data]}. `code` must be
// > 0 (std::invalid_argument otherwise); `data_json` is JSON text or empty.
class AppError : public std::runtime_error {
 public:
  AppError(int code, const std::string& message, std::string data_json = {});
  int code() const noexcept { return code_; }
  const std::string& data() const noexcept { return data_; }

 private:
  int code_;
  std::string data_;
};

// Thrown by Params (or a handler): -32602, message "PARAM: PROBLEM",
// data {"param": PARAM}. PARAM is a path: "to", "to[2]", "profile.vmax".
class BadParams : public std::runtime_error {
 public:
  BadParams(const std::string& param, const std::string& problem);
  const std::string& param() const noexcept { return param_; }

 private:
  std::string param_;
};

// A server that cannot be set up as asked (address, token file, options).
class ConfigError : public lindelta::Error {
 public:
  explicit ConfigError(const std::string& what) : Error(ErrorKind::Usage, what) {}
};

}  // namespace lindelta::serve
