// Spherical-harmonic band factors for engines (issue #22, `lut --sh L`): an engine lights a
// surface by an environment's SH coefficients L_lm through per-band weights, RH01's Â_l for
// a Lambertian surface. A curved translucent surface has the exact sphere's β_l(R0)
// (environment_response.h) instead; the table gives β_l(R0)/β_l(∞), the factor by which
// each band of the flat surface's response changes with curvature, per channel and order
// l ≤ L, on the pre-integrated table's curvature rows (preintegrated_lut.h), with the flat
// β_l(∞), Lambert's Â_l and energy-conserving wrap shading's β_l (w = ½) beside it.
#pragma once

#include <cstddef>
#include <vector>

#include "lighting/distant_light.h"
#include "lighting/preintegrated_lut.h"

namespace sss {

struct BandFactorSpec {
  LutModel model = LutModel::exact;  // exact, best or dipole (penner is not zonal: refused)
  int order = 8;                     // L, in [0, 64]
  std::size_t height = 64;
  double min_radius_mm = 2, max_radius_mm = 200;
  double tolerance = 1e-7;
  const std::atomic<bool>* cancel = nullptr;
};

struct BandFactors {
  BandFactorSpec spec;
  std::vector<Medium> channels;
  std::vector<double> curvature_per_mm, radius_mm;  // rows, as preintegrated_lut's
  std::vector<double> factor;  // β_l(R0)/β_l(∞) at [(row·(L+1) + l)·channels + c]
  std::vector<double> error;   // estimate of each factor's error
  std::vector<double> flat_beta;  // β_l(∞) at [l·channels + c]
  // Orders where |β_l(∞)| < 1e-3 β_0(∞) (odd l ≥ 3, near the zeros of Lambert's Â_l): the
  // ratio is ill-conditioned there and written as 0; flagged per [l·channels + c].
  std::vector<char> ill_conditioned;
  std::vector<double> lambert_beta, wrap_beta;  // [l]: Â_l (RH01 eq. 8) and wrap's, w = ½

  double at(std::size_t row, int l, std::size_t c) const {
    return factor[(row * (spec.order + 1) + l) * channels.size() + c];
  }
};

// Throws ParameterError naming the bad option (as validate_lut, and order in [0, 64],
// model not penner).
BandFactors band_factors(const std::vector<Medium>& channels, const BandFactorSpec& spec);

// One radius for the window's band plot: β_l(R0)/β_l(∞), l ≤ order, per channel, of the
// exact column (options.model) and of the paper's dipole (both over the flat surface of
// the same column, lit at R0 = ∞); NaN where |β_l(∞)| < 1e-3 β_0(∞) (the plot leaves those
// orders out).
struct BandRatios {
  std::vector<std::vector<double>> exact, dipole;  // [channel][l]
};
BandRatios band_ratios(const std::vector<Medium>& channels, double radius_mm,
                       const LitOptions& options, int order);

// Lambert's Â_l in closed form: π, 2π/3, then 0 for odd l and
// 2π (−1)^{l/2−1} l! / ((l + 2)(l − 1) 2^l ((l/2)!)²) for even l.
double lambert_band(int l);

}  // namespace sss
