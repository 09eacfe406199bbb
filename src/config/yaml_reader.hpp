// Strict reading of YAML mappings: every key known, none twice, each value of
// the right kind and in its physical range; errors carry file, key path and line.
#pragma once
#include <yaml-cpp/yaml.h>

#include <initializer_list>
#include <string>
#include <vector>

#include "lindelta/model/types.hpp"

namespace lindelta::config_detail {

// Accepted values: lo <(=) v <(=) hi, shown in messages as text like "> 0".
struct Range {
  double lo, hi;
  bool lo_open = false, hi_open = false;
  bool contains(double v) const;
  std::string describe() const;
};
Range positive(double hi = 1e300);       // (0, hi]
Range non_negative(double hi = 1e300);   // [0, hi]
Range any_finite();

[[noreturn]] void fail_at(const std::string& file, const YAML::Mark& mark, const std::string& where,
                          const std::string& what);

class Map {
 public:
  // `node` must be a mapping with only `allowed` keys (each at most once).
  Map(const std::string& file, const YAML::Node& node, std::string path,
      std::initializer_list<const char*> allowed);

  bool has(const char* key) const;
  const std::string& file_name() const noexcept { return file_; }
  bool is_list(const char* key) const;  // present and a YAML sequence
  int line(const char* key) const;  // 1-based line of the key, the map's own if absent
  std::string where(const char* key) const;  // "axes[1].pulley_radius"
  [[noreturn]] void fail(const char* key, const std::string& what) const;

  double number(const char* key, const Range& r) const;
  double number_or(const char* key, const Range& r, double fallback) const;
  long long integer(const char* key, long long lo, long long hi) const;
  long long integer_or(const char* key, long long lo, long long hi, long long fallback) const;
  bool boolean_or(const char* key, bool fallback) const;
  std::string string(const char* key) const;
  // Three numbers [a, b, c], or one number for all three.
  Vec3 vec3(const char* key, const Range& r) const;
  // A list of exactly n numbers.
  std::vector<double> numbers(const char* key, std::size_t n, const Range& r) const;
  Map map(const char* key, std::initializer_list<const char*> allowed) const;
  // A list of exactly n mappings.
  std::vector<Map> maps(const char* key, std::size_t n, std::initializer_list<const char*> allowed) const;
  // A list of lo..hi mappings.
  std::vector<Map> maps(const char* key, std::size_t lo, std::size_t hi,
                        std::initializer_list<const char*> allowed) const;
  // A mapping, or the i-th mapping of a list, read before (its keys already
  // checked), for the rules that relate keys of several sections by line.
  Map again(const char* key) const;
  Map again(const char* key, std::size_t i) const;

 private:
  struct Item {
    std::string key;
    YAML::Node key_node, value;
  };
  const Item& item(const char* key) const;  // required
  const Item* find(const char* key) const;
  Map(const std::string& file, const YAML::Node& node, std::string path);  // no key check
  double to_number(const YAML::Node& v, const std::string& where, const Range& r) const;

  std::string file_;
  std::string path_;
  YAML::Mark mark_;
  std::vector<Item> items_;
};

}  // namespace lindelta::config_detail
