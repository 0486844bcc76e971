#include "series_summer.h"

#include <cfloat>
#include <cmath>

#include "legendre_sum.h"

namespace sss {

double rounding_model(const std::vector<double>& c, double unit, std::size_t first,
                      std::size_t last) {
  double weighted = 0;
  for (std::size_t m = first; m < last && m < c.size(); ++m)
    weighted += (kRoundingsPerTerm + kRoundingsPerOrder * static_cast<double>(m)) * std::fabs(c[m]);
  return unit * weighted;
}

std::string CpuSeriesSummer::describe() const {
  return std::string("cpu (double, ") + legendre_series_isa() + ")";
}

SeriesSumResult CpuSeriesSummer::sum(const SeriesSumRequest& request) {
  SeriesSumResult result;
  for (const SeriesCoefficients* series : request.channels) {
    const std::vector<double>& c = series->c;
    result.near.emplace_back(request.u_near.size());
    result.far.emplace_back(request.u_far.size());
    legendre_series(c.data(), c.size(), request.u_near.data(), result.near.back().data(),
                    request.u_near.size());
    legendre_series(c.data(), c.size(), request.u_far.data(), result.far.back().data(),
                    request.u_far.size(), /*alternate=*/true);
    result.rounding_bound.push_back(rounding_model(c, DBL_EPSILON, 0, c.size()));
  }
  return result;
}

}  // namespace sss
