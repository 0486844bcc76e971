// CSV numbers are std::to_chars' shortest round-trip form: they must read back as the same
// double, bit for bit, and be no longer than printf's %.17g.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <string>

#include "cli/command_support.h"

namespace {

std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

std::string printf17(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

TEST_CASE("csv numbers read back bit for bit and are never longer than %.17g", "[cli][csv]") {
  using limits = std::numeric_limits<double>;
  std::vector<double> values = {0.0,          -0.0,          0.1,          1.0 / 3.0,
                                1e-5,         123456789.0,   M_PI,         limits::min(),
                                limits::max(), limits::lowest(), limits::denorm_min(),
                                limits::epsilon(), 5e-324,    2.2250738585072009e-308};
  std::mt19937_64 random(14);  // random bit patterns: every exponent, every mantissa
  for (int i = 0; i < 200000; ++i) {
    const std::uint64_t b = random();
    double v;
    std::memcpy(&v, &b, sizeof v);
    if (std::isfinite(v)) values.push_back(v);
  }
  std::size_t longer = 0;
  for (double v : values) {
    const std::string text = sss::cli::csv_number(v);
    const double back = std::strtod(text.c_str(), nullptr);
    if (bits(back) != bits(v)) FAIL_CHECK(text << " reads back as " << printf17(back));
    longer += text.size() > printf17(v).size();
  }
  CHECK(longer == 0);
  CHECK(sss::cli::csv_number(0.1) == "0.1");  // shortest, where %.17g gives 0.10000000000000001
  CHECK(sss::cli::csv_number(1e-5) == "1e-05");
}

TEST_CASE("csv numbers spell infinities and NaN as strtod and Python's float() read them",
          "[cli][csv]") {
  const double inf = std::numeric_limits<double>::infinity();
  CHECK(sss::cli::csv_number(inf) == "inf");  // burley's 1/r at s = 0
  CHECK(sss::cli::csv_number(-inf) == "-inf");
  CHECK(std::isnan(std::strtod(sss::cli::csv_number(std::nan("")).c_str(), nullptr)));
  char row[1 + sss::cli::kCsvNumberMax] = "x";
  CHECK(std::string(row, sss::cli::put_csv_number(row + 1, -2.2250738585072014e-308)) ==
        "x-2.2250738585072014e-308");  // the longest shortest form fits
}
