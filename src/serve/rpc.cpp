#include "rpc.hpp"

#include <stdexcept>

#include "lindelta/serve/errors.hpp"

namespace lindelta::serve::detail {
namespace {

bool valid_id(const Json& id) { return id.is_string() || id.is_number() || id.is_null(); }

std::string invalid(const Json& msg, const std::string& why) {
  std::string id = "null";
  if (msg.is_object() && msg.contains("id") && valid_id(msg["id"])) id = msg["id"].dump();
  return error_frame(id, code::invalid_request, "Invalid Request: " + why);
}

}  // namespace

// Deeper nesting is refused while parsing: dump() recurses, and no method
// of ours takes more than a few levels.
constexpr int max_depth = 32;

std::variant<Request, std::string> parse_request(std::string_view text) {
  Json msg;
  try {
    msg = Json::parse(text, [](int depth, Json::parse_event_t, Json&) {
      if (depth > max_depth) throw std::length_error("nested deeper than " + std::to_string(max_depth) + " levels");
      return true;
    });
  } catch (const std::length_error& e) {
    return error_frame("null", code::parse_error, "Parse error", Json{{"detail", e.what()}}.dump());
  } catch (const Json::exception& e) {
    // nlohmann's text names the byte where parsing stopped.
    return error_frame("null", code::parse_error, "Parse error", Json{{"detail", e.what()}}.dump(-1, ' ', false, Json::error_handler_t::replace));
  }
  if (msg.is_array()) return invalid(msg, "batches are not accepted: send one request per message");
  if (!msg.is_object()) return invalid(msg, "a message must be a JSON object");
  const auto version = msg.find("jsonrpc");
  if (version == msg.end() || *version != "2.0") return invalid(msg, "\"jsonrpc\" must be \"2.0\"");
  const auto id = msg.find("id");
  if (id != msg.end() && !valid_id(*id)) return invalid(msg, "\"id\" must be a string, a number or null");
  const auto method = msg.find("method");
  if (method == msg.end() || !method->is_string()) return invalid(msg, "\"method\" must be a string");
  const auto params = msg.find("params");
  if (params != msg.end() && !params->is_object() && !params->is_array())
    return invalid(msg, "\"params\" must be an object or an array");
  Request r;
  r.method = method->get<std::string>();
  if (id != msg.end()) r.id = id->dump();
  if (params != msg.end()) r.params = std::make_shared<const Json>(std::move(*params));
  return r;
}

std::string quoted(std::string_view text) {
  return Json(std::string(text)).dump(-1, ' ', false, Json::error_handler_t::replace);
}

bool is_json(std::string_view text) noexcept {
  try {
    return Json::accept(text);
  } catch (...) {
    return false;
  }
}

std::string result_frame(std::string_view id, std::string_view result_json) {
  std::string f;
  f.reserve(40 + id.size() + result_json.size());
  f.append(R"({"jsonrpc":"2.0","id":)").append(id).append(R"(,"result":)").append(result_json).append("}");
  return f;
}

std::string error_frame(std::string_view id, int code, std::string_view message, std::string_view data_json) {
  std::string f = R"({"jsonrpc":"2.0","id":)";
  f.append(id).append(R"(,"error":{"code":)").append(std::to_string(code));
  f.append(R"(,"message":)").append(quoted(message));
  if (!data_json.empty()) f.append(R"(,"data":)").append(data_json);
  f.append("}}");
  return f;
}

std::string notification_frame(std::string_view method, std::string_view params_json) {
  std::string f = R"({"jsonrpc":"2.0","method":)";
  f.append(quoted(method)).append(R"(,"params":)").append(params_json).append("}");
  return f;
}

}  // namespace lindelta::serve::detail
