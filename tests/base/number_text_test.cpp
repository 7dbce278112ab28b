#include "base/number_text.hpp"

#include <gtest/gtest.h>

namespace scara {
namespace {

TEST(NumberText, FixedDecimalsAndNoNegativeZero) {
  EXPECT_EQ(format_fixed(1.5, 3), "1.500");
  EXPECT_EQ(format_fixed(-0.0000001, 6), "0.000000");
  EXPECT_EQ(format_fixed(-2.25, 1), "-2.2");  // round half to even, as to_chars does
  EXPECT_EQ(format_fixed(123.4567891, 7), "123.4567891");
}

TEST(NumberText, HugeValuesAreWrittenWholeNotAsBufferBytes) {
  const std::string big = format_fixed(1e300, 3);
  EXPECT_EQ(big.size(), 301u + 4u);
  EXPECT_EQ(big.substr(0, 2), "10");
  EXPECT_EQ(big.substr(big.size() - 4), ".000");
  EXPECT_EQ(format_fixed(-1.7976931348623157e308, 4).size(), 1u + 309u + 5u);
  // More digits than the buffer holds: the exact value in exponent form instead.
  EXPECT_EQ(format_fixed(1e308, 200), "1e+308");
}

TEST(NumberText, ShortestTextReadsBackExactly) {
  EXPECT_EQ(format_shortest(0.1), "0.1");
  EXPECT_EQ(format_shortest(-0.0), "0");
  EXPECT_EQ(format_shortest(1e300), "1e+300");
  EXPECT_EQ(format_shortest(-277.7601), "-277.7601");
  for (double v : {0.1 + 0.2, 1.0 / 3.0, -1.7976931348623157e308, 4.9406564584124654e-324})
    EXPECT_EQ(parse_number(format_shortest(v)), v) << format_shortest(v);
}

TEST(NumberText, AlignedPadsNarrowTextOnly) {
  EXPECT_EQ(right_aligned("1.50", 7), "   1.50");
  EXPECT_EQ(right_aligned("12345678", 3), "12345678");
  EXPECT_EQ(left_aligned("lift", 8), "lift    ");
  EXPECT_EQ(left_aligned("12345678", 3), "12345678");
}

TEST(NumberText, ParseNumberTakesAnyFiniteDecimal) {
  EXPECT_EQ(parse_number("20"), 20.0);
  EXPECT_EQ(parse_number("+1.5"), 1.5);
  EXPECT_EQ(parse_number("1e-3"), 1e-3);
  for (const char* bad : {"", "1e400", "nan", "inf", "1.5 ", "x", "1,5"})
    EXPECT_FALSE(parse_number(bad).has_value()) << bad;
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
}  // namespace scara
