// An independent reference for σa = 0: there the correction series is the Kelvin image
// field, Σ m r'^m R0^{m−1}/R^{2m+1} P_m(x) = (1/(R0 R)) q (x − q)/(1 − 2qx + q²)^{3/2} with
// q = r'R0/R² (the Legendre generating function, differentiated). Evaluated at 50 digits
// (Boost.Multiprecision) from the exact double inputs; shares nothing with the series code.
#pragma once

#include "medium.h"

namespace sss {

// R(θ) in mm^-2 per unit source power, θ = distance/radius; medium.sigma_a_per_mm is
// ignored (taken as 0). Rounded once to long double.
long double kelvin_reference_reflectance(const Medium& medium, double radius_mm,
                                         double distance_mm);

}  // namespace sss
