// The half-space limits (R0 → ∞) of the exact sphere models (issue #12), at surface
// distance ρ from the entry point, in the units of `profile` (mm^-2 per unit source
// strength). With f(z) = z (k + 1/r) e^{−kr}/r², r = √(ρ² + z²), the flux of a source at
// depth z through the surface when mirrored (the dipole's terms):
//   point/extrapolated  the dipole (5): [f(z0) + f(z0 + 2zb)]/(4π)
//   point/robin         image source and image line e^{−u/zb}/zb, J = Φ/(2A); integrated by
//                       parts, J = (1/2π) ∫₀^∞ e^{−v} f(z0 + zb v) dv (no cancellation)
//   beam/extrapolated   ∫ σt' e^{−σt' t} [f(t) + f(t + 2zb)]/(4π) dt
//   beam/robin          (1/2π) ∫₀^∞ f(z) K(z) dz, K(z) = ∫₀^z σt' e^{−σt' t} e^{−(z−t)/zb}/zb dt
//                       = (σt'/zb) z e^{−z/zb} (1 − e^{−(σt'−1/zb) z})/((σt'−1/zb) z)
// by adaptive Gauss–Kronrod. The beams diverge at ρ = 0 (refused by callers).
#pragma once

#include "medium.h"
#include "sphere/model_series.h"
#include "sphere/sphere_model.h"

namespace sss {

// ∫Φ dA over the plane of a unit source at depth z and its image at −(z + 2zb) (the
// extrapolated boundary's fluence), over e^{−kz}: (1 − e^{−2k zb})/(2Dk), zb/D at k = 0.
// The flux-and-fluence exitance's total on the flat surface (issue #21).
double planar_image_pair_fluence(const MediumQuantities& q);

FreeTermValue planar_model(const MediumQuantities& q, const SphereModel& model, double rho_mm,
                           double rel_tol);

}  // namespace sss
