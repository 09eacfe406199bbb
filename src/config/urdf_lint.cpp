#include "urdf_lint.hpp"

#include <tinyxml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "lindelta/config/error.hpp"

namespace lindelta::config_detail {
namespace {

constexpr int kMaxXmlDepth = 256;

// Element nesting depth of XML text, skipping comments, CDATA, PIs and
// declarations; stops counting once past `limit`.
int xml_depth(std::string_view t, int limit) {
  int depth = 0, max_depth = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    if (t[i] != '<') continue;
    const bool comment = t.compare(i, 4, "<!--") == 0, cdata = t.compare(i, 9, "<![CDATA[") == 0;
    if (comment || cdata) {
      const std::size_t e = t.find(comment ? "-->" : "]]>", i + 4);
      if (e == std::string_view::npos) break;
      i = e + 2;
    } else if (i + 1 < t.size() && (t[i + 1] == '?' || t[i + 1] == '!')) {
      continue;
    } else if (i + 1 < t.size() && t[i + 1] == '/') {
      --depth;
    } else {
      const std::size_t e = t.find('>', i);
      if (e == std::string_view::npos) break;
      if (t[e - 1] != '/') ++depth;
      max_depth = std::max(max_depth, depth);
      if (max_depth > limit) break;
      i = e;
    }
  }
  return max_depth;
}

// Offset of the first byte that breaks UTF-8 (RFC 3629 structure), or npos.
// TinyXML 2.6 steps over a multi-byte character by its lead byte alone, past
// the end of the text if the character is cut short: only valid UTF-8 reaches it.
std::size_t invalid_utf8(std::string_view t) {
  for (std::size_t i = 0; i < t.size();) {
    const auto c = static_cast<unsigned char>(t[i]);
    const std::size_t n = c < 0x80 ? 1 : c >= 0xc2 && c <= 0xdf ? 2 : c >= 0xe0 && c <= 0xef ? 3
                                     : c >= 0xf0 && c <= 0xf4 ? 4 : 0;
    if (n == 0 || i + n > t.size()) return i;
    for (std::size_t k = 1; k < n; ++k)
      if ((static_cast<unsigned char>(t[i + k]) & 0xc0) != 0x80) return i;
    i += n;
  }
  return std::string_view::npos;
}

bool space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

class Linter {
 public:
  explicit Linter(const std::string& path) : path_(path) {}

  [[noreturn]] void fail(int line, const std::string& where, const std::string& what) const {
    throw ConfigError(path_, line, where, what);
  }

  // Numeric attributes must be finite numbers; an <inertial> needs its <mass>
  // and <inertia>.
  void element(const TiXmlElement& e, const std::string& owner, int depth) const {
    static const std::map<std::string, std::vector<std::string>> numeric = {
        {"origin", {"xyz", "rpy"}},
        {"axis", {"xyz"}},
        {"mass", {"value"}},
        {"inertia", {"ixx", "ixy", "ixz", "iyy", "iyz", "izz"}},
        {"limit", {"lower", "upper", "effort", "velocity"}},
        {"dynamics", {"damping", "friction"}},
    };
    if (depth > kMaxXmlDepth) return;
    const std::string tag = e.ValueStr();
    if (tag == "inertial") {
      for (const std::string child : {"mass", "inertia"})
        if (!e.FirstChildElement(child.c_str()))
          fail(e.Row(), owner, "<inertial> has no <" + child + ">" + (child == "mass" ? " (missing mass)" : ""));
    }
    if (const auto it = numeric.find(tag); it != numeric.end())
      for (const std::string& attr : it->second)
        if (const char* value = e.Attribute(attr.c_str()))
          numbers(e, owner, tag, attr, value, attr == "xyz" || attr == "rpy" ? 3 : 1);
    for (const TiXmlElement* c = e.FirstChildElement(); c; c = c->NextSiblingElement())
      element(*c, owner, depth + 1);
  }

 private:
  void numbers(const TiXmlElement& e, const std::string& owner, const std::string& tag,
               const std::string& attr, std::string_view v, int want) const {
    const std::string shown = "<" + tag + " " + attr + "=\"" + std::string(v) + "\">";
    int count = 0;
    for (std::size_t i = 0; i < v.size();) {
      if (space(v[i])) {
        ++i;
        continue;
      }
      std::size_t j = i;
      while (j < v.size() && !space(v[j])) ++j;
      double x = 0;
      const auto r = std::from_chars(v.data() + i, v.data() + j, x);
      if (r.ec != std::errc() || r.ptr != v.data() + j || !std::isfinite(x))
        fail(e.Row(), owner, shown + ": '" + std::string(v.substr(i, j - i)) + "' is not a finite number");
      ++count;
      i = j;
    }
    if (count != want)
      fail(e.Row(), owner, shown + ": needs " + std::to_string(want) + (want == 1 ? " number" : " numbers"));
  }

  std::string path_;
};

}  // namespace

UrdfLines lint_urdf(std::string_view text, const std::string& path) {
  const Linter lint(path);
  if (text.find('\0') != std::string_view::npos) lint.fail(0, "", "contains a NUL byte: not an XML text file");
  if (const std::size_t bad = invalid_utf8(text); bad != std::string_view::npos) {
    char byte[8];
    std::snprintf(byte, sizeof byte, "0x%02x", static_cast<unsigned char>(text[bad]));
    const auto line = static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(bad), '\n')) + 1;
    lint.fail(line, "XML", std::string("not UTF-8 text: byte ") + byte + " at offset " + std::to_string(bad));
  }
  if (xml_depth(text, kMaxXmlDepth) > kMaxXmlDepth)
    lint.fail(0, "XML", "elements nested deeper than " + std::to_string(kMaxXmlDepth) + " levels");
  TiXmlDocument doc;
  doc.Parse(std::string(text).c_str());
  if (doc.Error()) lint.fail(doc.ErrorRow(), "XML", std::string("malformed: ") + doc.ErrorDesc());
  const TiXmlElement* robot = doc.FirstChildElement("robot");
  if (!robot) lint.fail(0, "XML", "no <robot> root element: not a URDF");
  UrdfLines lines;
  lines.robot = robot->Row();
  std::map<std::string, std::pair<std::string, std::string>> parent_of;  // child → (parent, joint)
  for (const TiXmlElement* e = robot->FirstChildElement(); e; e = e->NextSiblingElement()) {
    const char* name = e->Attribute("name");
    if (!name) continue;
    const bool is_link = e->ValueStr() == "link", is_joint = e->ValueStr() == "joint";
    if (is_link) lines.link.emplace(name, e->Row());
    if (is_joint) lines.joint.emplace(name, e->Row());
    if (is_link || is_joint) lint.element(*e, std::string(is_link ? "link '" : "joint '") + name + "'", 0);
    if (!is_joint) continue;
    // urdfdom reads the first <parent> and <child>; it does not reject a
    // loop of joints, and its shared_ptr tree then leaks: stop loops here.
    const TiXmlElement* p = e->FirstChildElement("parent");
    const TiXmlElement* c = e->FirstChildElement("child");
    const char* pl = p ? p->Attribute("link") : nullptr;
    const char* cl = c ? c->Attribute("link") : nullptr;
    if (!pl || !cl) continue;  // urdfdom names what is missing
    const std::string where = std::string("joint '") + name + "'";
    if (std::string(pl) == cl) lint.fail(e->Row(), where, std::string("link '") + cl + "' is its own parent");
    const auto [it, fresh] = parent_of.emplace(cl, std::make_pair(std::string(pl), std::string(name)));
    if (!fresh)
      lint.fail(e->Row(), where, std::string("link '") + cl + "' is already the child of joint '" +
                                     it->second.second + "': a URDF is a tree");
  }
  for (const auto& [start, unused] : parent_of) {
    std::string path = start, at = start;
    for (std::size_t step = 0; step <= parent_of.size(); ++step) {
      const auto up = parent_of.find(at);
      if (up == parent_of.end()) break;
      at = up->second.first;
      path += " -> " + at;
      if (at == start)
        lint.fail(lines.joint.at(up->second.second), "joint '" + up->second.second + "'",
                  "the joints form a loop (" + path + "): a URDF is a tree; cut closed loops "
                  "at loop-closure frames");
    }
  }
  return lines;
}

}  // namespace lindelta::config_detail
