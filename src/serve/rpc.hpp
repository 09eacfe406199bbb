// JSON-RPC 2.0 messages: one request parsed and checked against the spec,
// and the reply and notification texts the server sends.
#pragma once
#include <memory>
#include <string>
#include <string_view>
#include <variant>

#include <nlohmann/json.hpp>

namespace lindelta::serve::detail {

using Json = nlohmann::json;

struct Request {
  std::string method;
  std::string id;  // the id's JSON text, sent back as it came; empty: a notification
  std::shared_ptr<const Json> params;  // an object or an array; null when absent
};

// A request, or the error reply to send (parse error, invalid request).
std::variant<Request, std::string> parse_request(std::string_view text);

std::string result_frame(std::string_view id, std::string_view result_json);
std::string error_frame(std::string_view id, int code, std::string_view message, std::string_view data_json = {});
std::string notification_frame(std::string_view method, std::string_view params_json);
std::string quoted(std::string_view text);  // a JSON string; invalid UTF-8 replaced
bool is_json(std::string_view text) noexcept;

}  // namespace lindelta::serve::detail
