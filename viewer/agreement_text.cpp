#include "agreement_text.h"

#include <cmath>
#include <cstdio>

#include "parameter_error.h"

namespace sss {

std::string agreement_text(const std::string& name, const std::vector<double>& x,
                           const std::vector<double>& model, const std::vector<double>& exact,
                           const std::vector<double>& error, const char* symbol, const char* unit,
                           double cost_ms) {
  std::string text = name + ":";
  const char* sep = "";
  for (double f : {0.01, 0.05, 0.10}) {
    // The last position before the first row (exact resolved, both finite) beyond f.
    double last = NAN, first = NAN;
    bool broke = false, any = false;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (!(exact[i] > error[i]) || !std::isfinite(model[i]) || !std::isfinite(exact[i])) continue;
      if (!any) first = x[i];
      any = true;
      if (std::fabs(model[i] / exact[i] - 1) > f) {
        broke = true;
        break;
      }
      last = x[i];
    }
    const std::string pct = format_number(100 * f) + " %";
    char at[32];
    std::snprintf(at, sizeof at, "%.4g", std::isnan(last) ? first : last);
    text += sep;
    sep = ",";
    if (!any) text += " " + pct + " unresolved";
    else if (std::isnan(last)) text += " not within " + pct + " even at " + symbol + " = " + at + unit;
    else text += " within " + pct + (broke ? " to " : " over all, to ") + symbol + " = " + at + unit;
  }
  if (cost_ms >= 0) text += "; cost " + format_number(std::round(cost_ms * 1000) / 1000) + " ms";
  return text;
}

}  // namespace sss
