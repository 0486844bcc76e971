#include "reference_table.h"

#include "csv_rows.h"
#include "tolerances.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sss::test {

long double ReferenceCase::peak() const {
  long double peak = 0;
  for (long double v : exact)
    if (!std::isnan(v)) peak = std::max(peak, v);
  return peak;
}

std::string default_reference_path() {
  return std::string(SSS_TEST_DATA_DIR) + "/sphere_reference.csv";
}

std::vector<ReferenceCase> load_reference(const std::string& path) {
  std::vector<ReferenceCase> cases;
  std::map<std::string, std::size_t> index;
  for (const auto& f : csv_rows(path,
                                "case,sigma_s,sigma_a,eta,radius_mm,distance_mm,exact,"
                                "dipole_sphere,dipole_planar,terms",
                                10)) {
    auto [it, inserted] = index.emplace(f[0], cases.size());
    if (inserted) {
      ReferenceCase c;
      c.name = f[0];
      c.medium = {std::strtod(f[1].c_str(), nullptr), std::strtod(f[2].c_str(), nullptr),
                  std::strtod(f[3].c_str(), nullptr)};
      c.radius_mm = std::strtod(f[4].c_str(), nullptr);
      c.reference_terms = std::strtol(f[9].c_str(), nullptr, 10);
      cases.push_back(c);
    }
    ReferenceCase& c = cases[it->second];
    c.distance_mm.push_back(std::strtod(f[5].c_str(), nullptr));
    c.exact.push_back(std::strtold(f[6].c_str(), nullptr));
    c.dipole_sphere.push_back(std::strtold(f[7].c_str(), nullptr));
    c.dipole_planar.push_back(std::strtold(f[8].c_str(), nullptr));
  }
  if (cases.empty()) throw std::runtime_error("no rows in " + path);
  return cases;
}

ReferenceScore score_profile(const ReferenceCase& c, const Profile& p) {
  const long double kSignificantFraction = kSignificantFractionOfPeak;
  ReferenceScore score;
  const long double peak = c.peak();
  for (std::size_t i = 0; i < c.exact.size(); ++i) {
    const bool unresolved = std::isnan(c.exact[i]);
    score.unresolved_reference += unresolved;
    // Unresolved rows: the true value lies in [0, kUnresolvedReferenceBound].
    const long double error = unresolved
                                  ? std::fabs((long double)p.exact[i]) + kUnresolvedReferenceBound
                                  : std::fabs((long double)p.exact[i] - c.exact[i]);
    if (!unresolved && c.exact[i] > kSignificantFraction * peak) {
      const double relative = static_cast<double>(error / c.exact[i]);
      if (relative > score.max_relative) {
        score.max_relative = relative;
        score.worst_row = i;
      }
    } else {
      score.max_absolute_of_peak =
          std::max(score.max_absolute_of_peak, static_cast<double>(error / peak));
    }
    score.worst_error_over_estimate = std::max(
        score.worst_error_over_estimate, static_cast<double>(error / p.exact_error[i]));
    score.resolved += p.significant(i);
  }
  return score;
}

}  // namespace sss::test
