// Domain errors that name the offending parameter, its value and the valid range.
#pragma once

#include <stdexcept>
#include <string>

namespace sss {

class ParameterError : public std::invalid_argument {
 public:
  ParameterError(std::string name, double value, std::string valid_range,
                 std::string unit);
  const std::string& parameter() const { return name_; }
  double value() const { return value_; }
  const std::string& valid_range() const { return valid_range_; }

 private:
  std::string name_;
  double value_;
  std::string valid_range_;
};

// Formats a double the way messages and CSV metadata show it (shortest round-trip form).
std::string format_number(double value);

// Throws ParameterError unless lo <= value <= hi (NaN and infinities are refused too).
void require_in_range(const char* name, double value, double lo, double hi,
                      const char* unit);

}  // namespace sss
