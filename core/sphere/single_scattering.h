// The single-scattering term of the sphere model (issue #21; docs/single_scattering.md):
// light that enters, scatters once with the Henyey–Greenstein phase function and leaves
// without a second interaction, in the sphere's exact geometry (the ray inside, the
// straight path to the exit, the exit's Fresnel transmittance and total internal
// reflection). Unreduced coefficients σs = σs'/(1 − g), σt = σs + σa (medium.h).
//
// Values are exitance per unit area and per unit power entering the medium (mm^-2), as
// the Monte Carlo tallies them; a sphere model's column, being per unit α', adds value/α'.
#pragma once

#include "medium.h"
#include "optics/fresnel.h"  // exit_transmittance

namespace sss {

// p(μ) = (1 − g²)/(4π (1 + g² − 2gμ)^{3/2}), μ the cosine between the directions before
// and after scattering; normalised over the sphere of directions (sr^-1).
double henyey_greenstein(double g, double mu);

struct SingleScatteringValue {
  double value = 0, error = 0;  // mm^-2, and a bound-style estimate of |value − true|
};

// The pencil beam entering normally at the pole: the ray runs along the diameter, and the
// exit lies at geodesic distance s (0 < s < πR0; radius_mm = +inf: the half-space, s > 0):
//   E(s) = ∫₀^{2R0} σs e^{−σt t} p(μs) e^{−σt d} T(μo) μo / d² dt,
// d the path from the scattering point to the exit, μs = cos(ray, path), μo = cos(path,
// outward normal at the exit). Adaptive Gauss–Kronrod on panels split at the critical
// angle's depths and graded about the ray's closest approach to the exit; relative
// target rel_tol. s → 0 diverges like 1/s (refused: ParameterError "distance").
SingleScatteringValue pencil_single_scattering(const Medium& medium, double radius_mm,
                                               double s_mm, double rel_tol = 1e-10);

}  // namespace sss
