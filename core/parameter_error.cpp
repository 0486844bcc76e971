#include "parameter_error.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>

namespace sss {
namespace {

std::string with_unit(const std::string& number, const std::string& unit) {
  return unit.empty() ? number : number + " " + unit;
}

std::string describe(const std::string& name, double value, const std::string& range,
                     const std::string& unit) {
  if (std::isnan(value)) {
    return name + " is not a number; valid range " + range;
  }
  return name + " = " + with_unit(format_number(value), unit) +
         " is outside the valid range " + range;
}

}  // namespace

std::string format_number(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buffer[32];
  for (int digits = 6; digits <= 17; ++digits) {
    std::snprintf(buffer, sizeof buffer, "%.*g", digits, value);
    if (std::strtod(buffer, nullptr) == value) break;
  }
  return buffer;
}

ParameterError::ParameterError(std::string name, double value, std::string valid_range,
                               std::string unit)
    : std::invalid_argument(describe(name, value, valid_range, unit)),
      name_(std::move(name)),
      value_(value),
      valid_range_(std::move(valid_range)) {}

void require_in_range(const char* name, double value, double lo, double hi,
                      const char* unit) {
  if (value >= lo && value <= hi) return;  // false for NaN
  const std::string range = "[" + format_number(lo) + ", " +
                            with_unit(format_number(hi), unit) + "]";
  throw ParameterError(name, value, range, unit);
}

}  // namespace sss
