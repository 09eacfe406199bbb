// Numbers a person types: every kind of bad text gets its own words, and no
// message prints more than a short number or a short piece of the input.
#include <gtest/gtest.h>

#include <string>

#include "lindelta/config/number_text.hpp"

using lindelta::NumberRange;
using lindelta::parse_number;

namespace {

constexpr NumberRange kSeconds{0, 3600, true, false, "s"};

std::string why(const std::string& text, const NumberRange& r = kSeconds) {
  std::string w;
  EXPECT_FALSE(parse_number(text, r, w).has_value()) << text;
  return w;
}

TEST(NumberText, AcceptsNumbersInRange) {
  std::string w;
  EXPECT_DOUBLE_EQ(*parse_number("2.5", kSeconds, w), 2.5);
  EXPECT_DOUBLE_EQ(*parse_number(" 1e3 ", kSeconds, w), 1000.0);
  EXPECT_DOUBLE_EQ(*parse_number("+7", kSeconds, w), 7.0);
  EXPECT_DOUBLE_EQ(*parse_number("3600", kSeconds, w), 3600.0);
}

TEST(NumberText, NamesEachKindOfBadText) {
  EXPECT_EQ(why("abc"), "'abc' is not a number");
  EXPECT_EQ(why("1.5x"), "'1.5x' is not a number");
  EXPECT_EQ(why("0x10"), "'0x10' is not a number");
  EXPECT_EQ(why(""), "empty: expected a number in (0, 3600] s");
  EXPECT_EQ(why("nan"), "'nan' is not a finite number; must be in (0, 3600] s");
  EXPECT_EQ(why("-inf"), "'-inf' is not a finite number; must be in (0, 3600] s");
  EXPECT_EQ(why("0"), "must be in (0, 3600] s (got 0)");
  EXPECT_EQ(why("-2"), "must be in (0, 3600] s (got -2)");
  EXPECT_EQ(why("1e18"), "must be in (0, 3600] s (got 1e+18)");
  EXPECT_NE(why("1e400").find("too large or too small"), std::string::npos);
  EXPECT_EQ(why("2.5", NumberRange{1, 10, false, false, "", true}), "must be a whole number (got 2.5)");
}

TEST(NumberText, MessagesStayShort) {
  const std::string digits(309, '9');
  EXPECT_LT(why(digits).size(), 160u);
  EXPECT_EQ(why(digits).find(std::string(25, '9')), std::string::npos);
  EXPECT_LT(why(std::string(10000, 'x')).size(), 160u);
  EXPECT_EQ(why(std::string("a\nb")), "'a?b' is not a number");  // one line, always
  EXPECT_EQ(lindelta::short_number(1.7976931348623157e308), "1.79769e+308");
}

TEST(NumberText, DescribesOpenAndUnboundedRanges) {
  EXPECT_EQ((NumberRange{0, 1e300, true}).describe(), "> 0");
  EXPECT_EQ((NumberRange{-1e300, 5, false, true, "Hz"}).describe(), "< 5 Hz");
  EXPECT_EQ((NumberRange{1, 8, false, false, "", true}).describe(), "in [1, 8] (a whole number)");
}

}  // namespace
