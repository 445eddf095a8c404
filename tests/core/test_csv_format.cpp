#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "geoflight/io/csv_log.hpp"

namespace {
std::string fmt(double v) {
  char buf[64];
  char* e = geoflight::io::format_number(buf, v);
  return std::string(buf, e);
}
}  // namespace

TEST(CsvFormat, SimpleValuesReadAsWritten) {
  EXPECT_EQ(fmt(0.0), "0");
  EXPECT_EQ(fmt(1.0), "1");
  EXPECT_EQ(fmt(-2.5), "-2.5");
  EXPECT_EQ(fmt(0.01), "0.01");
  EXPECT_EQ(fmt(9.81), "9.81");
  EXPECT_EQ(fmt(838.0), "838");
  EXPECT_EQ(fmt(123456.789), "123456.789");
  EXPECT_EQ(fmt(1e-5), "1e-05");
  EXPECT_EQ(fmt(3.5653099925602916e-09), "3.565309993e-09");
  EXPECT_EQ(fmt(std::nan("")), "nan");
  EXPECT_EQ(fmt(-INFINITY), "-inf");
}

TEST(CsvFormat, TenSignificantDigitsOverTheWholeRange) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> exponent(-300, 300);
  for (int i = 0; i < 200000; ++i) {
    const double v = (i % 2 ? 1 : -1) * std::pow(10.0, exponent(rng));
    const std::string s = fmt(v);
    char* end = nullptr;
    const double back = std::strtod(s.c_str(), &end);
    ASSERT_EQ(end, s.c_str() + s.size()) << s;
    ASSERT_LE(std::abs(back - v), 5.000001e-10 * std::abs(v)) << s << " for " << v;
  }
}

// Numbers with 1 to 10 significant digits, in fixed and in exponent notation, print with
// exactly those digits: the trailing zeros of the 10-digit mantissa are dropped, no more and
// no fewer (as printf's %.10g, which agrees wherever a number is this far from a rounding tie).
TEST(CsvFormat, TrailingZerosAreDroppedAndNoMore) {
  std::mt19937_64 rng(5);
  int checked = 0;
  for (int digits = 1; digits <= 10; ++digits) {
    std::uniform_int_distribution<long long> mantissa(1, 9);
    for (int i = 0; i < 2000; ++i) {
      long long m = mantissa(rng);  // leading digit, then digits - 1 more, the last not 0
      for (int k = 1; k < digits; ++k) m = 10 * m + (k + 1 < digits ? static_cast<long long>(rng() % 10) : mantissa(rng));
      const int e = static_cast<int>(rng() % 30) - 12;  // decimal exponent of the leading digit
      const double v = (i % 2 ? -1.0 : 1.0) * static_cast<double>(m) * std::pow(10.0, e - digits + 1);
      char expected[64];
      std::snprintf(expected, sizeof expected, "%.10g", v);
      ASSERT_EQ(fmt(v), expected) << digits << " digits, m = " << m << ", e = " << e;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 20000);
}
