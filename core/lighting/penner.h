// Penner's pre-integrated skin shading (Penner & Borshukov, "Pre-Integrated Skin Shading",
// GPU Pro 2, 2011): the light falling on a ring of radius r, in the plane that holds the
// normal and the light, spread along the ring by a planar diffusion profile.
//
//   D(θ, r) = ∫_{−π}^{π} q(cos(θ + x)) R(2r sin(|x|/2)) dx / ∫_{−π}^{π} R(2r sin(|x|/2)) dx
//
// θ = acos(N·L), x the angle along the ring, 2r sin(|x|/2) the chord between the two ring
// points, q the clamped incident light and R a planar profile. Penner's q is max(μ, 0) and
// his R a sum of Gaussians; here q(μ) = μ Ft(η, μ) for μ > 0, else 0
// (entering_power_density, the entering power of PHYSICS.md §7), and R the planar dipole
// (eq. 5 of arXiv 1010.2623, sss::planar_dipole). D is then a weighted mean of q; times
// Jensen's total diffuse reflectance of the half-space, α'·½(e^{−k z0} + e^{−k (z0+2zb)}),
// it is an exitance per unit irradiance, the quantity `lit` prints (B/E0), and its flat
// limit r → ∞ is lit's `local` column, q(cos γ) times that reflectance, exactly.
#pragma once

#include <functional>
#include <vector>

#include "medium.h"

namespace sss {

struct PennerValue {
  double value = 0, error = 0;  // error: the quadrature's estimate (QUADPACK qk15 panels)
};

// D(θ, r) for any planar profile R(ρ) ≥ 0 (ρ in mm) peaked at ρ = 0 on the length scale
// width_mm: the weighted mean of q, dimensionless, in [0, Ft(η, 1)]. `tolerance` is the
// absolute target relative to Ft(η, 1). Finite radius only; θ in [0, π].
PennerValue penner_ring(const std::function<double(double rho_mm)>& profile, double eta,
                        double radius_mm, double theta_rad, double width_mm,
                        double tolerance = 1e-10);

// The normalising integral ∫_{−π}^{π} R(2r sin(|x|/2)) dx of the same profile (mm^-2).
PennerValue penner_ring_weight(const std::function<double(double rho_mm)>& profile,
                               double radius_mm, double width_mm, double tolerance = 1e-10);

// Penner's model with the planar dipole, normalised as above: D(γ, r) × α'·½(e^{−k z0} +
// e^{−k (z0+2zb)}) at each γ (degrees, in [0, 180]), B/E0, dimensionless. `tolerance`:
// the absolute target relative to the flat surface's peak Ft(η, 1)·α'·½(...), times 1e-3
// as lit's (so values above 1e-3 of the peak meet it relatively). radius_mm as for
// `profile` (+inf: the half-space, where it is lit's `local` to the bit).
struct PennerProfile {
  std::vector<double> value, error;
};
PennerProfile penner_profile(const Medium& medium, double radius_mm,
                             const std::vector<double>& angles_deg, double tolerance = 1e-7);

}  // namespace sss
