#include "lindelta/io/json_escape.hpp"

#include <gtest/gtest.h>

namespace {

using lindelta::io::json_escape;

TEST(JsonEscape, PlainTextUnchanged) { EXPECT_EQ(json_escape("node 2: EMCY 0x8611 (following error)"), "node 2: EMCY 0x8611 (following error)"); }

TEST(JsonEscape, QuotesBackslashesAndControlCharacters) {
  EXPECT_EQ(json_escape("a \"b\" c\\d"), "a \\\"b\\\" c\\\\d");
  EXPECT_EQ(json_escape("line\nnext\ttab\r"), "line\\nnext\\ttab\\r");
  EXPECT_EQ(json_escape(std::string_view("\x01\x1f", 2)), "\\u0001\\u001f");
  EXPECT_EQ(json_escape(std::string_view("nul\0end", 7)), "nul\\u0000end");
}

TEST(JsonEscape, Utf8PassesThrough) { EXPECT_EQ(json_escape("τ = 0.3 N·m"), "τ = 0.3 N·m"); }

}  // namespace
