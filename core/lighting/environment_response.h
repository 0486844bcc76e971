// The sphere under an environment (issue #22): every model's response to a distant light
// is zonal, B(γ) with γ the angle between the normal and the light (`lit`), so under an
// environment of radiance L(ω) = Σ L_lm Y_lm(ω) plus suns of irradiance E_s from ω_s,
//
//   B(n) = Σ_l β_l Σ_m L_lm Y_lm(n) + Σ_s E_s B(acos(n·ω_s)),   β_l = 2π ∫₋₁¹ B(t) P_l(t) dt
//
// (Funk–Hecke; lighting/spherical_harmonics.h). A Lambertian surface has β = (π, 2π/3, π/4,
// 0, −π/24, ...) [RH01]; the suns are `lit`'s own values at their angles, not a series.
#pragma once

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "lighting/environment.h"

namespace sss {

// B(γ) of named columns at the angles asked for (increasing, degrees), with an error
// estimate per column and angle (0 where none).
struct ZonalColumns {
  std::vector<std::string> names;
  std::vector<std::vector<double>> values, errors;  // [column][angle]
};
using ZonalColumnsFn = std::function<ZonalColumns(const std::vector<double>& angles_deg)>;

struct ZonalCoefficients {
  std::vector<std::string> names;
  std::vector<std::vector<double>> beta;   // [column][l], l ≤ lmax
  std::vector<std::vector<double>> error;  // estimate of |β_l − true|
};

// β_l for l ≤ lmax by Gauss–Legendre with `nodes` points on each panel between the
// breaks in t = cos γ (`local` has the terminator's kink at t = 0, wrap shading with w = ½
// at t = −½), the error estimated as the difference from half as many nodes plus the
// columns' own errors integrated; two calls of `columns`.
constexpr double kZonalBreaks[] = {-1.0, -0.5, 0.0, 0.5, 1.0};
ZonalCoefficients zonal_coefficients(const ZonalColumnsFn& columns, int lmax,
                                     std::size_t nodes = 48);

struct EnvironmentMap {
  std::size_t width = 0, height = 0;
  std::vector<double> theta_deg, phi_deg;  // per pixel, row-major from (θ, φ) ≈ (0, −180)
  std::vector<std::string> names;
  std::vector<std::vector<double>> values;  // [column][pixel]
  std::vector<std::vector<double>> errors;  // [column][pixel]: β's and the suns' errors
                                            // plus the environment's truncation estimate
};

// Pixel centres θ = (j + ½) 180°/H, φ = −180° + (i + ½) 360°/W (environment.h); `channel`
// selects the environment's colour (0, 1, 2). The smooth part needs β to env.lmax + 2 (the
// two orders above estimate its truncation); the suns one call of `columns` each.
EnvironmentMap environment_map(const Environment& env, std::size_t channel,
                               const ZonalColumnsFn& columns, std::size_t width,
                               std::size_t height);

}  // namespace sss
