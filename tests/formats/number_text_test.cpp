#include "formats/number_text.hpp"

#include <gtest/gtest.h>

namespace scara::formats {
namespace {

TEST(NumberText, FixedDecimalsAndNoNegativeZero) {
  EXPECT_EQ(format_fixed(1.5, 3), "1.500");
  EXPECT_EQ(format_fixed(-0.0000001, 6), "0.000000");
  EXPECT_EQ(format_fixed(-2.25, 1), "-2.2");  // round half to even, as to_chars does
  EXPECT_EQ(format_fixed(123.4567891, 7), "123.4567891");
}

TEST(NumberText, ParseFixedIsExactAboutSyntax) {
  EXPECT_EQ(parse_fixed("1.500", 3), 1.5);
  EXPECT_EQ(parse_fixed("-12.250", 3), -12.25);
  for (const char* bad : {"1.50", "1.5000", "+1.500", "01.500", "1e3", "1.500 ", " 1.500", "-0.000", "1,500",
                          "", ".500", "1.", "123456789.000", "nan", "inf"})
    EXPECT_FALSE(parse_fixed(bad, 3).has_value()) << bad;
}

TEST(NumberText, ParseIntRangeAndSyntax) {
  EXPECT_EQ(parse_int("-28672", -30000, 30000), -28672);
  EXPECT_EQ(parse_int("0", 0, 1), 0);
  for (const char* bad : {"-0", "007", "+1", "1.0", "", "2", "99999999999999999999"})
    EXPECT_FALSE(parse_int(bad, -5, 1).has_value()) << bad;
}

TEST(NumberText, FormatThenParseIsIdentityOnCanonicalText) {
  for (double v : {0.0, 1e-7, -3.1415926, 12345678.1234567, -99999999.9999999}) {
    const auto text = format_fixed(v, 7);
    const auto back = parse_fixed(text, 7);
    ASSERT_TRUE(back.has_value()) << text;
    EXPECT_EQ(format_fixed(*back, 7), text);
  }
}

}  // namespace
}  // namespace scara::formats
