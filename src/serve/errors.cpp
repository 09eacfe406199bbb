#include "lindelta/serve/errors.hpp"

namespace lindelta::serve {
namespace {

int positive(int code) {
  if (code <= 0) throw std::invalid_argument("serve::AppError: code " + std::to_string(code) + " is not > 0 (codes <= 0 are JSON-RPC's and the server's)");
  return code;
}

}  // namespace

AppError::AppError(int code, const std::string& message, std::string data_json)
    : std::runtime_error(message), code_(positive(code)), data_(std::move(data_json)) {}

BadParams::BadParams(const std::string& param, const std::string& problem)
    : std::runtime_error(param + ": " + problem), param_(param) {}

}  // namespace lindelta::serve
