#include "lindelta/serve/params.hpp"

#include <cmath>

#include <fmt/format.h>

#include "lindelta/serve/errors.hpp"
#include "params_node.hpp"

namespace lindelta::serve {

namespace {

const Json empty_object = Json::object();

std::string type_name(const Json& v) {
  if (v.is_number()) return "a number";
  if (v.is_string()) return "a string";
  if (v.is_boolean()) return "a boolean";
  if (v.is_array()) return "an array";
  if (v.is_object()) return "an object";
  return "null";
}

double checked(const Json& v, const std::string& where, Range range) {
  if (!v.is_number()) throw BadParams(where, "must be a number, got " + type_name(v));
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw BadParams(where, "must be finite");
  if (x < range.min || x > range.max)
    throw BadParams(where, fmt::format("must be in [{}, {}], got {}", range.min, range.max, x));
  return x;
}

}  // namespace

Params::Params() : Params(std::make_shared<const Node>(Node{nullptr, &empty_object}), "") {}

Params::Params(std::shared_ptr<const Node> node, std::string path) : node_(std::move(node)), path_(std::move(path)) {}

Params Params::parse(std::string_view json) {
  auto root = std::make_shared<const Json>(Json::parse(json, nullptr, false));
  if (!root->is_object()) throw BadParams("params", "must be an object (parameters by name)");
  const Json* value = root.get();
  return Params(std::make_shared<const Node>(Node{std::move(root), value}), "");
}

bool Params::has(std::string_view name) const {
  const auto it = node_->value->find(name);
  return it != node_->value->end() && !it->is_null();
}

void Params::only(std::initializer_list<std::string_view> names) const {
  for (const auto& [key, value] : node_->value->items()) {
    bool known = false;
    for (std::string_view n : names) known = known || key == n;
    if (!known) throw BadParams(path_ + key, "is not a parameter of this method");
  }
}

namespace {

const Json& required(const Json& obj, std::string_view name, const std::string& where) {
  const auto it = obj.find(name);
  if (it == obj.end() || it->is_null()) throw BadParams(where, "is missing");
  return *it;
}

}  // namespace

double Params::number(std::string_view name, Range range) const {
  const std::string where = path_ + std::string(name);
  return checked(required(*node_->value, name, where), where, range);
}

double Params::number_or(std::string_view name, double fallback, Range range) const {
  return has(name) ? number(name, range) : fallback;
}

std::int64_t Params::integer(std::string_view name, std::int64_t min, std::int64_t max) const {
  const std::string where = path_ + std::string(name);
  const Json& v = required(*node_->value, name, where);
  const double x = checked(v, where, {static_cast<double>(min), static_cast<double>(max)});
  if (!v.is_number_integer() && std::trunc(x) != x) throw BadParams(where, fmt::format("must be a whole number, got {}", x));
  return v.is_number_integer() ? v.get<std::int64_t>() : static_cast<std::int64_t>(x);
}

bool Params::boolean(std::string_view name) const {
  const std::string where = path_ + std::string(name);
  const Json& v = required(*node_->value, name, where);
  if (!v.is_boolean()) throw BadParams(where, "must be true or false, got " + type_name(v));
  return v.get<bool>();
}

bool Params::boolean_or(std::string_view name, bool fallback) const { return has(name) ? boolean(name) : fallback; }

std::string Params::string(std::string_view name) const {
  const std::string where = path_ + std::string(name);
  const Json& v = required(*node_->value, name, where);
  if (!v.is_string()) throw BadParams(where, "must be a string, got " + type_name(v));
  return v.get<std::string>();
}

std::string Params::string_or(std::string_view name, std::string fallback) const {
  return has(name) ? string(name) : std::move(fallback);
}

std::vector<double> Params::numbers(std::string_view name, Range range) const {
  const std::string where = path_ + std::string(name);
  const Json& v = required(*node_->value, name, where);
  if (!v.is_array()) throw BadParams(where, "must be an array of numbers, got " + type_name(v));
  std::vector<double> out;
  out.reserve(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out.push_back(checked(v[i], fmt::format("{}[{}]", where, i), range));
  return out;
}

std::array<double, 3> Params::vec3(std::string_view name, Range range) const {
  const std::string where = path_ + std::string(name);
  const Json& v = required(*node_->value, name, where);
  if (!v.is_array() || v.size() != 3) {
    const std::string got = v.is_array() ? fmt::format("{} elements", v.size()) : type_name(v);
    throw BadParams(where, "must be an array of 3 numbers [x, y, z], got " + got);
  }
  return {checked(v[0], where + "[0]", range), checked(v[1], where + "[1]", range), checked(v[2], where + "[2]", range)};
}

std::vector<std::string> Params::strings(std::string_view name) const {
  const std::string where = path_ + std::string(name);
  const Json& v = required(*node_->value, name, where);
  if (!v.is_array()) throw BadParams(where, "must be an array of strings, got " + type_name(v));
  std::vector<std::string> out;
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (!v[i].is_string()) throw BadParams(fmt::format("{}[{}]", where, i), "must be a string, got " + type_name(v[i]));
    out.push_back(v[i].get<std::string>());
  }
  return out;
}

Params Params::object(std::string_view name) const {
  const std::string where = path_ + std::string(name);
  const Json& v = required(*node_->value, name, where);
  if (!v.is_object()) throw BadParams(where, "must be an object, got " + type_name(v));
  return Params(std::make_shared<const Node>(Node{node_->root, &v}), where + ".");
}

std::string Params::text() const { return node_->value->dump(-1, ' ', false, Json::error_handler_t::replace); }

}  // namespace lindelta::serve
