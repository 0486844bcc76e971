// Quadrature rules on [−1, 1]: Gauss–Legendre of any order, and the 7/15-point
// Gauss–Kronrod pair (Piessens et al. 1983, QUADPACK qk15) whose difference estimates the
// error of a panel.
#pragma once

#include <cstddef>
#include <vector>

namespace sss {

struct QuadratureRule {
  std::vector<double> node, weight;  // on [−1, 1], nodes increasing
};

// n-point Gauss–Legendre, nodes by Newton's method on P_n from Tricomi's initial guesses;
// exact for polynomials of degree 2n − 1. Results for each n are computed once and kept.
const QuadratureRule& gauss_legendre(std::size_t n);

// The Kronrod extension of the 7-point Gauss rule: 15 nodes, exact to degree 22; the
// Gauss weights of the 7 nodes it shares (zero at the others) give the embedded estimate.
struct KronrodRule {
  double node[15], kronrod_weight[15], gauss_weight[15];
};
const KronrodRule& gauss_kronrod_15();

// One 15-point Kronrod panel: its value and QUADPACK's error estimate (qk15): the
// Kronrod–Gauss difference, scaled by (200·difference/variation)^1.5 when that is smaller
// than 1 (the difference bounds the Gauss rule's error; the Kronrod rule's is far
// smaller on smooth integrands), and never below 50 ε of the integral of |f|.
struct PanelEstimate {
  double value = 0, error = 0;
};
// f[i] at the rule's nodes mapped to a panel of half-width `half`.
PanelEstimate kronrod_panel(const double* f, double half);

}  // namespace sss
