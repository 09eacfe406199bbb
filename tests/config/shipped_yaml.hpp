// The shipped config/lindelta.yaml as text, and small edits of it, for the
// config tests that feed the loader one changed key at a time.
#pragma once
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <sstream>
#include <string>

namespace lindelta::test {

inline const std::string kShippedYaml = std::string(LINDELTA_SOURCE_DIR) + "/config/lindelta.yaml";

inline std::string shipped() {
  std::ifstream in(kShippedYaml);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// The YAML with the first `from` after `anchor` replaced.
inline std::string with(const std::string& anchor, const std::string& from, const std::string& to,
                        std::string y = shipped()) {
  const std::size_t f = y.find(from, y.find(anchor));
  EXPECT_NE(f, std::string::npos) << from;
  return y.replace(f, from.size(), to);
}

// 1-based line of the first `text` after `anchor`.
inline int line_of(const std::string& y, const std::string& anchor, const std::string& text) {
  const std::size_t f = y.find(text, y.find(anchor));
  return 1 + static_cast<int>(std::count(y.begin(), y.begin() + static_cast<long>(f), '\n'));
}

}  // namespace lindelta::test
