// The dipole model of [JMLH01], eq. (5) of arXiv 1010.2623, flat and on a sphere.
// All return reflectance per unit source power, R = −D ∂Ψ/∂n (mm^-2); Jensen's R_d is
// α' times this.
#pragma once

#include "geometry.h"
#include "medium.h"

namespace sss {

// Half-space, surface distance ρ (eq. 5): the exact diffusion solution of the flat
// problem with the extrapolated boundary.
double planar_dipole(const MediumQuantities& q, double rho_mm);

// The paper's dipole on a sphere: real source z0 under the entry point along the inward
// normal, image z0 + 2zb above it along the outward normal, r1 and r2 the 3-D distances.
// Finite radius only (the half-space is planar_dipole).
double sphere_dipole(const MediumQuantities& q, double radius_mm, const SurfacePoint& p);

// The renderer variant: the planar dipole evaluated at the chord |x_o − x_i|.
double chord_dipole(const MediumQuantities& q, double radius_mm, const SurfacePoint& p);

}  // namespace sss
