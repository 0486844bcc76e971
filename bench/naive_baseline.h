// What a straightforward implementation of the sphere series does, as the baseline the
// benchmark compares against: every c_m from Boost.Math's cyl_bessel_i/k (and the
// derivative) called per order, the series summed term by term with the forward Legendre
// recurrence in cos θ, stopped when terms fall below ε of the running sum. It reports
// where it fails (Boost throws on overflow, I_ν underflows to 0, or a NaN appears).
#pragma once

#include <string>
#include <vector>

#include "medium.h"

namespace sss::bench {

struct NaiveProfile {
  std::vector<double> exact;     // mm^-2; NaN where the evaluation failed
  std::size_t terms = 0;         // orders summed before stopping or failing
  std::string failure;           // empty, or what stopped it and at which order
};

NaiveProfile naive_sphere_profile(const Medium& medium, double radius_mm,
                                  const std::vector<double>& distances_mm);

}  // namespace sss::bench
