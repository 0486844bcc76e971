// Fresnel transmission at the medium's boundary (unpolarised, exact Fresnel equations),
// both ways, and the internal reflectance's moments that the diffusion boundary
// conditions use. η = n_inside/n_outside.
#pragma once

namespace sss {

// 1 − unpolarised Fresnel reflectance from index 1 into index η at incidence cosine μ in
// [0, 1] (exact Fresnel equations, not Schlick); 0 at μ = 0.
double fresnel_transmittance_in(double eta, double mu);

// Ft(η, 1) = 4η/(1 + η)², the transmittance at normal incidence (either way).
double normal_transmittance(double eta);

// 1 − Fresnel reflectance for light inside meeting the boundary at cosine mu_inside > 0 to
// the outward normal; 0 beyond the critical angle (total internal reflection).
double exit_transmittance(double eta, double mu_inside);

// C_i = ∫₀¹ R(μ) μ^i dμ, R = 1 − exit_transmittance the internal reflectance (1 beyond the
// critical angle), i = 1 or 2: the moments of the partial-current boundary [HCJ13, after
// Groenhuis et al. 1983], A = (1 + 3C2)/(1 − 2C1), and the flux-and-fluence exitance
// (1 − 2C1)/4 Φ + (1 − 3C2)/2 J. Adaptive Gauss–Kronrod split at the critical angle,
// to ~1e-15; pbrt-v4's FresnelMoment1/2 are polynomial fits of the same integrals.
double internal_fresnel_moment(double eta, int i);

}  // namespace sss
