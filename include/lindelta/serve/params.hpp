// A request's named parameters, read and checked in one call each. Every
// getter throws BadParams naming the parameter (the client gets -32602) when
// it is missing, of the wrong type, not finite or out of its range, so a
// handler that got its values has valid ones. Copyable and cheap (shared).
#pragma once
#include <array>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

namespace lindelta::serve {

struct Range {  // closed interval [min, max]
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
};

class Params {
 public:
  Params();  // no parameters: {}
  // `json` must be an object's text; throws BadParams("params", ...) otherwise.
  static Params parse(std::string_view json);

  bool has(std::string_view name) const;  // present and not null
  // Rejects any parameter not in `names` (a typo is an error, not a default).
  void only(std::initializer_list<std::string_view> names) const;

  double number(std::string_view name, Range range = {}) const;
  double number_or(std::string_view name, double fallback, Range range = {}) const;
  std::int64_t integer(std::string_view name, std::int64_t min, std::int64_t max) const;
  bool boolean(std::string_view name) const;
  bool boolean_or(std::string_view name, bool fallback) const;
  std::string string(std::string_view name) const;
  std::string string_or(std::string_view name, std::string fallback) const;
  std::array<double, 3> vec3(std::string_view name, Range range = {}) const;
  std::vector<double> numbers(std::string_view name, Range range = {}) const;  // any length
  std::vector<std::string> strings(std::string_view name) const;
  Params object(std::string_view name) const;  // a nested object; its errors say "name.key"

  std::string text() const;  // these parameters as JSON text

  struct Node;  // the parsed value (the implementation's JSON type)
  Params(std::shared_ptr<const Node> node, std::string path);

 private:
  std::shared_ptr<const Node> node_;
  std::string path_;  // "" at the top, "profile." inside `profile`
};

}  // namespace lindelta::serve
