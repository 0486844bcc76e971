#include "app/figure_support.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "parameter_error.h"

namespace sss {

const char* const kChannelNames[3] = {"red", "green", "blue"};

std::string num(double v, const char* format) {
  char b[48];
  std::snprintf(b, sizeof b, format, v);
  return b;
}

std::string percent(double ratio_minus_one) { return num(100 * ratio_minus_one, "%.3g") + "%"; }

std::string medium_json(const Medium& m) {
  return "{\"sigma_s_per_mm\": " + num(m.sigma_s_per_mm, "%.17g") +
         ", \"sigma_a_per_mm\": " + num(m.sigma_a_per_mm, "%.17g") +
         ", \"eta\": " + num(m.eta, "%.17g") + "}";
}

std::string medium_text(const Medium& m) {
  return "σs' = " + format_number(m.sigma_s_per_mm) + ", σa = " +
         format_number(m.sigma_a_per_mm) + " mm⁻¹, η = " + format_number(m.eta);
}

float srgb_encode(double linear) {
  linear = std::max(0.0, linear);
  return float(linear <= 0.0031308 ? 12.92 * linear : 1.055 * std::pow(linear, 1 / 2.4) - 0.055);
}

std::vector<double> linspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i) v[i] = i == n - 1 ? b : a + (b - a) * i / (n - 1);
  return v;
}

std::vector<double> logspace(double a, double b, int n) {
  std::vector<double> v(n);
  for (int i = 0; i < n; ++i)
    v[i] = i == n - 1 ? b : a * std::pow(b / a, double(i) / (n - 1));
  return v;
}

}  // namespace sss
