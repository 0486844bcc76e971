// The paper's "approximate solution for slightly curved surfaces" (issue #23, rule (c)): the
// diffusion solution under a general convex surface z = −(κ1 x² + κ2 y²)/2 to first order in
// curvature, for the paper's model (a point source at z0 under the entry, fluence 0 on the
// surface offset by zb along the normal, exitance −D ∂Φ/∂n). With H = (κ1 + κ2)/2 and
// Δ = (κ1 − κ2)/2 (φ measured from κ1's principal direction):
//
//   J(s, φ) = J0(s) + H A(s) + Δ cos 2φ B(s) + O(κ²),
//   A, B = D [(s²/2) ∂²_z Φ0 − s ∂_ρ Φ0](s, 0) − D ∂_z u_m(s, 0),  m = 0 (A), 2 (B)
//
// where Φ0 is the planar dipole's fluence and u_m the modified-Helmholtz field that carries
// the boundary's displacement: u_m = (ρ²/2) ∂_z Φ0 cos mφ on the extrapolated plane z = zb,
// by the half-space's Poisson kernel P = (d/2π)(1 + kr)e^{−kr}/r³ (docs/first_order_curvature.md).
// On a sphere (κ1 = κ2 = 1/R0) J = J0 + A/R0: A is the exact series' first term in 1/R0,
// which the tests check. The directional rule is exact to first order where B = A.
#pragma once

#include <vector>

#include "medium.h"

namespace sss {

struct FirstOrderCurvature {
  std::vector<double> distance_mm;
  std::vector<double> plane;  // J0, mm^-2 per unit source (the planar dipole)
  std::vector<double> mean;   // A, mm^-1: the response to the mean curvature H
  std::vector<double> deviator;  // B, mm^-1: to Δ cos 2φ
};

// Throws ParameterError for an invalid medium or a distance ≤ 0.
FirstOrderCurvature first_order_curvature(const Medium& medium, const std::vector<double>& distances_mm);

}  // namespace sss
