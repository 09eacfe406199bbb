#include "yaml_reader.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "lindelta/config/error.hpp"
#include "read_text.hpp"

namespace lindelta::config_detail {

bool Range::contains(double v) const {
  const bool above = lo_open ? v > lo : v >= lo;
  const bool below = hi_open ? v < hi : v <= hi;
  return above && below;
}

std::string Range::describe() const {
  const bool no_lo = lo <= -1e299, no_hi = hi >= 1e299;
  if (no_lo && no_hi) return "must be a finite number";
  if (no_hi) return std::string("must be ") + (lo_open ? "> " : ">= ") + num(lo);
  if (no_lo) return std::string("must be ") + (hi_open ? "< " : "<= ") + num(hi);
  return std::string("must be in ") + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) +
         (hi_open ? ")" : "]");
}

Range positive(double hi) { return Range{0, hi, true, false}; }
Range non_negative(double hi) { return Range{0, hi, false, false}; }
Range any_finite() { return Range{-1e300, 1e300}; }

void fail_at(const std::string& file, const YAML::Mark& mark, const std::string& where,
             const std::string& what) {
  throw ConfigError(file, mark.is_null() || mark.line < 0 ? 0 : mark.line + 1, where, what);
}

namespace {

std::string kind(const YAML::Node& n) {
  switch (n.Type()) {
    case YAML::NodeType::Null: return "nothing";
    case YAML::NodeType::Scalar: return "'" + n.Scalar() + "'";
    case YAML::NodeType::Sequence: return "a list";
    case YAML::NodeType::Map: return "a mapping";
    default: return "nothing";
  }
}

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

Map::Map(const std::string& file, const YAML::Node& node, std::string path,
         std::initializer_list<const char*> allowed)
    : file_(file), path_(std::move(path)), mark_(node.Mark()) {
  const std::string self = path_.empty() ? "(top level)" : path_;
  if (!node.IsMap())
    fail_at(file_, mark_, self, "must be a mapping of keys to values (got " + kind(node) + ")");
  for (const auto& kv : node) {  // yaml-cpp's it->first is a temporary: copy the handles
    const YAML::Node k = kv.first;
    if (!k.IsScalar()) fail_at(file_, k.Mark(), self, "keys must be plain names (got " + kind(k) + ")");
    const std::string key = k.Scalar();
    const std::string at = path_.empty() ? key : path_ + "." + key;
    if (std::none_of(allowed.begin(), allowed.end(), [&](const char* a) { return key == a; })) {
      std::string best, list;
      std::size_t best_d = std::numeric_limits<std::size_t>::max();
      for (const char* a : allowed) {
        list += (list.empty() ? "" : ", ") + std::string(a);
        const std::size_t d = edit_distance(key, a);
        if (d < best_d) best_d = d, best = a;
      }
      std::string what = "unknown key '" + key + "'";
      if (best_d <= std::max<std::size_t>(2, key.size() / 3)) what += " (did you mean '" + best + "'?)";
      fail_at(file_, k.Mark(), at, what + "; allowed here: " + list);
    }
    for (const Item& seen : items_)
      if (seen.key == key)
        fail_at(file_, k.Mark(), at,
                "duplicate key (first given on line " + std::to_string(seen.key_node.Mark().line + 1) + ")");
    items_.push_back(Item{key, k, kv.second});
  }
}

Map::Map(const std::string& file, const YAML::Node& node, std::string path)
    : file_(file), path_(std::move(path)), mark_(node.Mark()) {
  if (!node.IsMap()) return;
  for (const auto& kv : node) {
    const YAML::Node k = kv.first;
    if (k.IsScalar()) items_.push_back(Item{k.Scalar(), k, kv.second});
  }
}

Map Map::again(const char* key) const { return Map(file_, item(key).value, where(key)); }

Map Map::again(const char* key, std::size_t i) const {
  return Map(file_, item(key).value[i], where(key) + "[" + std::to_string(i) + "]");
}

const Map::Item* Map::find(const char* key) const {
  for (const Item& i : items_)
    if (i.key == key) return &i;
  return nullptr;
}

const Map::Item& Map::item(const char* key) const {
  const Item* i = find(key);
  if (!i) fail_at(file_, mark_, where(key), "missing (required)");
  return *i;
}

bool Map::has(const char* key) const { return find(key) != nullptr; }

bool Map::is_list(const char* key) const {
  const Item* i = find(key);
  return i && i->value.IsSequence();
}

int Map::line(const char* key) const {
  const Item* i = find(key);
  const YAML::Mark m = i ? i->key_node.Mark() : mark_;
  return m.is_null() || m.line < 0 ? 0 : m.line + 1;
}

std::string Map::where(const char* key) const { return path_.empty() ? key : path_ + "." + key; }

void Map::fail(const char* key, const std::string& what) const {
  throw ConfigError(file_, line(key), where(key), what);
}

double Map::to_number(const YAML::Node& v, const std::string& at, const Range& r) const {
  double x = 0;
  if (!v.IsScalar() || !YAML::convert<double>::decode(v, x))
    fail_at(file_, v.Mark(), at, "must be a number (got " + kind(v) + ")");
  if (!std::isfinite(x)) fail_at(file_, v.Mark(), at, "must be a finite number (got " + v.Scalar() + ")");
  if (!r.contains(x)) fail_at(file_, v.Mark(), at, r.describe() + " (got " + v.Scalar() + ")");
  return x;
}

double Map::number(const char* key, const Range& r) const {
  return to_number(item(key).value, where(key), r);
}

double Map::number_or(const char* key, const Range& r, double fallback) const {
  return has(key) ? number(key, r) : fallback;
}

long long Map::integer(const char* key, long long lo, long long hi) const {
  const YAML::Node& v = item(key).value;
  long long x = 0;
  if (!v.IsScalar() || !YAML::convert<long long>::decode(v, x))
    fail_at(file_, v.Mark(), where(key), "must be an integer (got " + kind(v) + ")");
  if (x < lo || x > hi)
    fail_at(file_, v.Mark(), where(key),
            "must be in [" + std::to_string(lo) + ", " + std::to_string(hi) + "] (got " + v.Scalar() + ")");
  return x;
}

long long Map::integer_or(const char* key, long long lo, long long hi, long long fallback) const {
  return has(key) ? integer(key, lo, hi) : fallback;
}

bool Map::boolean_or(const char* key, bool fallback) const {
  if (!has(key)) return fallback;
  const YAML::Node& v = item(key).value;
  bool b = false;
  if (!v.IsScalar() || !YAML::convert<bool>::decode(v, b))
    fail_at(file_, v.Mark(), where(key), "must be true or false (got " + kind(v) + ")");
  return b;
}

std::string Map::string(const char* key) const {
  const YAML::Node& v = item(key).value;
  if (!v.IsScalar()) fail_at(file_, v.Mark(), where(key), "must be a text value (got " + kind(v) + ")");
  return v.Scalar();
}

std::vector<double> Map::numbers(const char* key, std::size_t n, const Range& r) const {
  const YAML::Node& v = item(key).value;
  if (!v.IsSequence() || v.size() != n)
    fail_at(file_, v.Mark(), where(key),
            "must be a list of " + std::to_string(n) + " numbers (got " +
                (v.IsSequence() ? std::to_string(v.size()) + " entries" : kind(v)) + ")");
  std::vector<double> out;
  for (std::size_t i = 0; i < n; ++i)
    out.push_back(to_number(v[i], where(key) + "[" + std::to_string(i) + "]", r));
  return out;
}

Vec3 Map::vec3(const char* key, const Range& r) const {
  const YAML::Node& v = item(key).value;
  if (v.IsScalar()) return Vec3::Constant(to_number(v, where(key), r));
  const std::vector<double> x = numbers(key, 3, r);
  return Vec3(x[0], x[1], x[2]);
}

Map Map::map(const char* key, std::initializer_list<const char*> allowed) const {
  return Map(file_, item(key).value, where(key), allowed);
}

std::vector<Map> Map::maps(const char* key, std::size_t n,
                           std::initializer_list<const char*> allowed) const {
  const YAML::Node& v = item(key).value;
  if (!v.IsSequence() || v.size() != n)
    fail_at(file_, v.Mark(), where(key),
            "must be a list of " + std::to_string(n) + " entries (got " +
                (v.IsSequence() ? std::to_string(v.size()) : kind(v)) + ")");
  std::vector<Map> out;
  for (std::size_t i = 0; i < n; ++i)
    out.emplace_back(file_, v[i], where(key) + "[" + std::to_string(i) + "]", allowed);
  return out;
}

std::vector<Map> Map::maps(const char* key, std::size_t lo, std::size_t hi,
                           std::initializer_list<const char*> allowed) const {
  const YAML::Node& v = item(key).value;
  if (!v.IsSequence() || v.size() < lo || v.size() > hi)
    fail_at(file_, v.Mark(), where(key),
            "must be a list of " + std::to_string(lo) + " to " + std::to_string(hi) + " entries (got " +
                (v.IsSequence() ? std::to_string(v.size()) : kind(v)) + ")");
  std::vector<Map> out;
  for (std::size_t i = 0; i < v.size(); ++i)
    out.emplace_back(file_, v[i], where(key) + "[" + std::to_string(i) + "]", allowed);
  return out;
}

}  // namespace lindelta::config_detail
